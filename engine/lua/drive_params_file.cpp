#include "lua/drive_params_file.h"

#include <cmath>
#include <fstream>
#include <map>

#include "common/json_file.h"
#include "lua/data_chunk.h"
#include "lua/lua_util.h"

namespace clampsim::lua {
namespace {

struct Field {
  const char* name;
  double robot::JointDriveParams::*member;
  bool positive;  // true: > 0, false: >= 0
  const char* unit;
};

const Field kFields[] = {
    {"K", &robot::JointDriveParams::K, true, "stiffness in Nm/rad"},
    {"B", &robot::JointDriveParams::B, true, "rotor inertia in kg m^2"},
    {"D", &robot::JointDriveParams::D, false, "spring damping in Nm s/rad"},
    {"K_T", &robot::JointDriveParams::K_T, false, "torque-loop gain"},
    {"K_S", &robot::JointDriveParams::K_S, false, "torque-loop derivative gain in s"},
    {"friction_A", &robot::JointDriveParams::friction_A, false, "friction level in Nm"},
    {"friction_phi", &robot::JointDriveParams::friction_phi, false, "friction offset in rad/s"},
    {"friction_alpha", &robot::JointDriveParams::friction_alpha, true, "friction slope in s/rad"},
};

// Reads the fields of the table on top of the stack into p, checking each value.
void ReadJointTable(lua_State* L, const std::string& where, robot::JointDriveParams* p) {
  std::vector<std::string> names;
  for (const Field& f : kFields) names.push_back(f.name);
  CheckKeys(L, -1, names, where);
  for (const Field& f : kFields) {
    if (lua_getfield(L, -1, f.name) == LUA_TNIL) {
      lua_pop(L, 1);
      continue;
    }
    const bool is_number = lua_isnumber(L, -1);
    const double v = lua_tonumber(L, -1);
    lua_pop(L, 1);
    // friction_phi may be negative; everything else is a magnitude.
    const bool sign_free = std::string(f.name) == "friction_phi";
    const bool ok = is_number && std::isfinite(v) &&
                    (sign_free || (f.positive ? v > 0 : v >= 0));
    if (!ok) {
      throw Error(where + "." + f.name + " = " + (is_number ? FormatExact(v) : "(not a number)") +
                  " is invalid: expected a " + (sign_free ? "finite" : f.positive ? "positive finite" : "finite non-negative") +
                  " " + f.unit);
    }
    p->*(f.member) = v;
  }
}

// The fastest motor-side mode a fixed-period run can integrate: the stiffness of the spring,
// raised (1 + K_T)-fold by the torque loop (thesis 2.12), against the rotor inertia. Beyond this
// the error-controlled integrator would need millions of steps per control period; the bound
// is 300 times the Panda's fastest drive mode (about 390 rad/s with the shipped parameters).
constexpr double kMaxDriveFrequency = 1e5;  // rad/s

void CheckDriveDynamics(const std::string& where, const robot::JointDriveParams& p) {
  const double omega = std::sqrt((1 + p.K_T) * p.K / p.B);
  const double damping_rate = (p.D + p.K_S * p.K) / p.B;  // 1/s, the spring damper's pole
  if (!(omega <= kMaxDriveFrequency)) {
    throw Error(where + ": K = " + FormatExact(p.K) + ", B = " + FormatExact(p.B) +
                ", K_T = " + FormatExact(p.K_T) + " give a drive mode sqrt((1 + K_T) K / B) = " +
                FormatExact(omega) + " rad/s, above the " + FormatExact(kMaxDriveFrequency) +
                " rad/s the integrator resolves");
  }
  if (!(damping_rate <= kMaxDriveFrequency)) {
    throw Error(where + ": D = " + FormatExact(p.D) + ", K_S = " + FormatExact(p.K_S) +
                " give a damping rate (D + K_S K) / B = " + FormatExact(damping_rate) +
                " 1/s, above " + FormatExact(kMaxDriveFrequency) + " 1/s");
  }
}

}  // namespace

robot::DriveParams LoadDriveParams(const std::string& path, const robot::RobotDescription& robot) {
  CheckReadableFile(path, "drive parameter file");
  std::unique_ptr<lua_State, void (*)(lua_State*)> state(luaL_newstate(), lua_close);
  lua_State* L = state.get();
  luaL_openlibs(L);
  RunDataChunk(L, path, "drive parameter file");
  if (!lua_istable(L, -1)) throw Error(path + ": must return a table");
  CheckKeys(L, -1, {"defaults", "joints", "tau_rate_max", "limit_stiffness", "limit_dissipation"},
            path);

  robot::DriveParams params;
  params.source = path;
  robot::JointDriveParams defaults;
  if (lua_getfield(L, -1, "defaults") == LUA_TTABLE) ReadJointTable(L, path + ": defaults", &defaults);
  lua_pop(L, 1);

  params.joints.assign(robot.num_dofs(), defaults);
  for (int i = 0; i < robot.num_dofs(); ++i)
    params.joints[i].friction_A = robot.movable_joint(i).friction;

  const int joints_type = lua_getfield(L, -1, "joints");
  if (joints_type == LUA_TTABLE) {
    lua_pushnil(L);
    while (lua_next(L, -2) != 0) {
      const std::string name = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : "?";
      int index = -1;
      for (int i = 0; i < robot.num_dofs(); ++i)
        if (robot.movable_joint(i).name == name) index = i;
      if (index < 0 || !lua_istable(L, -1)) {
        throw Error(path + ": joints." + name + ": robot '" + robot.name +
                    "' has no movable joint of that name");
      }
      ReadJointTable(L, path + ": joints." + name, &params.joints[index]);
      lua_pop(L, 1);
    }
  } else if (joints_type != LUA_TNIL) {
    throw Error(path + ": joints must be a table keyed by joint name");
  }
  lua_pop(L, 1);

  for (int i = 0; i < robot.num_dofs(); ++i)
    CheckDriveDynamics(path + ": joint '" + robot.movable_joint(i).name + "'", params.joints[i]);

  const std::string ctx = path;
  params.tau_rate_max = OptNumberField(L, -1, "tau_rate_max", params.tau_rate_max, ctx);
  params.limit_stiffness = OptNumberField(L, -1, "limit_stiffness", params.limit_stiffness, ctx);
  params.limit_dissipation =
      OptNumberField(L, -1, "limit_dissipation", params.limit_dissipation, ctx);
  if (!(params.tau_rate_max >= 0) || !(params.limit_stiffness > 0) ||
      !(params.limit_dissipation >= 0)) {
    throw Error(path + ": tau_rate_max = " + FormatExact(params.tau_rate_max) +
                ", limit_stiffness = " + FormatExact(params.limit_stiffness) +
                ", limit_dissipation = " + FormatExact(params.limit_dissipation) +
                ": tau_rate_max and limit_dissipation must be >= 0, limit_stiffness > 0");
  }
  return params;
}

}  // namespace clampsim::lua
