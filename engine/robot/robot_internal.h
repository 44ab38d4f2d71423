#pragma once
// Internal: where a plant link lives in its Simbody system, for modules that apply forces to
// the robot's bodies (contact). Not for controllers: they see the RigidModel only.
#include "robot/robot.h"
#include "robot/simbody_builder.h"

namespace clampsim::robot::internal {

const LinkFrame& GetLinkFrame(const Robot& robot, int link);

}  // namespace clampsim::robot::internal
