#pragma once
// Reads a robot's drive parameter file (e.g. robots/panda/flexible.lua): a Lua chunk returning
//   { defaults = {K=..., B=..., D=..., K_T=..., K_S=..., friction_phi=..., friction_alpha=...},
//     joints = { <joint name> = { same fields }, ... },
//     tau_rate_max = ..., limit_stiffness = ..., limit_dissipation = ... }
// Every movable joint of the robot gets the defaults overridden by its own entry. The friction
// level A comes from the URDF's <dynamics friction> unless the file gives friction_A.
#include <string>

#include "robot/drive_params.h"
#include "robot/robot_description.h"

namespace clampsim::lua {

robot::DriveParams LoadDriveParams(const std::string& path, const robot::RobotDescription& robot);

}  // namespace clampsim::lua
