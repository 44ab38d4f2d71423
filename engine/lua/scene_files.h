#pragma once
// Internal: reading scene descriptions from Lua tables and files (environment parts, poses,
// materials, shapes, the body-part database).
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <lua.hpp>

#include "contact/contact_model.h"
#include "scene/body_parts.h"

namespace clampsim::lua {

// {xyz = {x, y, z}, rpy = {roll, pitch, yaw}} (fixed axes X, Y, Z, as URDF).
Eigen::Isometry3d ReadPose(lua_State* L, int index, const std::string& ctx);
Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy);
// {stiffness, exponent, dissipation, friction}, each absent field taken from `defaults`;
// `keys` are further fields the table may hold.
contact::Material ReadMaterial(lua_State* L, int index, const std::string& ctx,
                               std::vector<std::string> keys = {},
                               const contact::Material& defaults = {});
// Exactly one of box, sphere, cylinder, capsule, plane, mesh.
contact::Shape ReadShape(lua_State* L, int index, const std::string& where);
contact::EnvironmentPart ReadPart(lua_State* L, int index, const std::string& ctx);
// Runs a data file (a Lua chunk returning a table) and leaves the table on the stack; returns
// its index. Errors name the file (`what` when it is missing, `expected` when not a table).
int RunDataFile(lua_State* L, const std::string& path, const std::string& what,
                const std::string& expected);
scene::BodyPartDatabase LoadBodyPartDatabase(lua_State* L, const std::string& path);

}  // namespace clampsim::lua
