// Lua bindings of engine/robot and engine/control: the Robot (state, model queries) and its
// joint controllers.
#include <cmath>
#include <limits>
#include <optional>

#include "common/format.h"
#include "lua/bindings.h"
#include "lua/scene_files.h"
#include "robot/inverse_kinematics.h"
#include "lua/lua_util.h"

namespace clampsim::lua {
namespace {

struct ControllerRef {
  SimPtr sim;           // first member: see CheckController
  uint64_t generation;  // the simulation's controller_generation() when this one was set
};

const sim::Simulation& RobotSim(lua_State* L) {
  return **static_cast<SimPtr*>(luaL_checkudata(L, 1, kRobotType));
}
sim::Simulation& UpdRobotSim(lua_State* L) {
  return **static_cast<SimPtr*>(luaL_checkudata(L, 1, kRobotType));
}

int NumDofs(lua_State* L) { return RobotSim(L).robot().num_dofs(); }

// The robot's q now, once its state was set.
Eigen::VectorXd CurrentQ(lua_State* L, const std::string& what) {
  CheckConfigured(L, RobotSim(L), what);
  return RobotSim(L).q();
}

// Optional configuration argument: the robot's current q when absent.
Eigen::VectorXd OptQ(lua_State* L, int index, const char* what) {
  if (lua_isnoneornil(L, index)) return CurrentQ(L, what);
  return ToVector(L, index, NumDofs(L), what);
}

// Joint values a script sets: finite (ToVector), and within the URDF limits widened by one
// radian (or metre) for limited joints, within +-100 elsewhere, so that the limit springs or a
// wrapped angle cannot start a run with an arbitrary energy.
void CheckJointValues(lua_State* L, const Eigen::VectorXd& q, const std::string& what) {
  const robot::RobotDescription& d = RobotSim(L).robot().description();
  for (int i = 0; i < d.num_dofs(); ++i) {
    const robot::JointDescription& j = d.movable_joint(i);
    const bool limited = j.q_min > -1e29 && j.q_max < 1e29;
    const double lo = limited ? j.q_min - 1 : -100, hi = limited ? j.q_max + 1 : 100;
    if (q(i) < lo || q(i) > hi) {
      throw Error(what + ": joint " + std::to_string(i + 1) + " ('" + j.name + "') = " +
                  FormatExact(q(i)) + " is outside [" + FormatExact(lo) + ", " +
                  FormatExact(hi) + "]");
    }
  }
}

int LinkIndex(lua_State* L, int index, const char* what) {
  const robot::RobotDescription& d = RobotSim(L).robot().description();
  return d.GetLinkIndex(luaL_checkstring(L, index), what);
}

Eigen::Vector3d OptPoint(lua_State* L, int index, const char* what) {
  if (lua_isnoneornil(L, index)) return Eigen::Vector3d::Zero();
  return ToVector(L, index, 3, what);
}

template <Eigen::VectorXd (sim::Simulation::*Getter)() const>
int l_vector(lua_State* L) {
  return Guard(L, [L] {
    CheckConfigured(L, RobotSim(L), "robot state query");
    PushVector(L, (RobotSim(L).*Getter)());
    return 1;
  });
}

int l_set_q(lua_State* L) {
  return Guard(L, [L] {
    const int n = NumDofs(L);
    CheckNotInsideStep(L, "robot:set_q");
    const Eigen::VectorXd q = ToVector(L, 2, n, "robot:set_q");
    CheckJointValues(L, q, "robot:set_q");
    Eigen::VectorXd qdot = Eigen::VectorXd::Zero(n);
    bool preload = true;
    if (lua_istable(L, 3)) {
      CheckKeys(L, 3, {"qdot", "preload"}, "robot:set_q");
      qdot = OptVectorField(L, 3, "qdot", n, qdot, "robot:set_q");
      preload = OptBoolField(L, 3, "preload", true, "robot:set_q");
    }
    CheckRange(qdot.cwiseAbs().maxCoeff(), 0, RobotSim(L).options().max_speed, false,
               "robot:set_q: max |qdot| (rad/s, the divergence bound max_speed)");
    UpdRobotSim(L).SetConfiguration(q, qdot, preload);
    MarkConfigured(L, RobotSim(L));
    return 0;
  });
}

int l_set_theta(lua_State* L) {
  return Guard(L, [L] {
    const int n = NumDofs(L);
    CheckNotInsideStep(L, "robot:set_theta");
    const Eigen::VectorXd theta = ToVector(L, 2, n, "robot:set_theta");
    CheckJointValues(L, theta, "robot:set_theta");
    const Eigen::VectorXd thetadot = lua_isnoneornil(L, 3)
                                         ? Eigen::VectorXd::Zero(n)
                                         : ToVector(L, 3, n, "robot:set_theta (thetadot)");
    UpdRobotSim(L).SetMotorState(theta, thetadot);
    MarkConfigured(L, RobotSim(L));
    return 0;
  });
}

int l_num_joints(lua_State* L) {
  return Guard(L, [L] {
    lua_pushinteger(L, NumDofs(L));
    return 1;
  });
}

int l_joint_names(lua_State* L) {
  return Guard(L, [L] {
    const robot::RobotDescription& d = RobotSim(L).robot().description();
    lua_createtable(L, d.num_dofs(), 0);
    for (int i = 0; i < d.num_dofs(); ++i) {
      lua_pushstring(L, d.movable_joint(i).name.c_str());
      lua_rawseti(L, -2, i + 1);
    }
    return 1;
  });
}

int l_link_names(lua_State* L) {
  return Guard(L, [L] {
    const robot::RobotDescription& d = RobotSim(L).robot().description();
    lua_createtable(L, static_cast<int>(d.links.size()), 0);
    for (size_t i = 0; i < d.links.size(); ++i) {
      lua_pushstring(L, d.links[i].name.c_str());
      lua_rawseti(L, -2, static_cast<int>(i) + 1);
    }
    return 1;
  });
}

int l_limits(lua_State* L) {
  return Guard(L, [L] {
    const robot::RobotDescription& d = RobotSim(L).robot().description();
    Eigen::VectorXd lo(d.num_dofs()), hi(d.num_dofs()), v(d.num_dofs()), tau(d.num_dofs());
    for (int i = 0; i < d.num_dofs(); ++i) {
      lo(i) = d.movable_joint(i).q_min;
      hi(i) = d.movable_joint(i).q_max;
      v(i) = d.movable_joint(i).qdot_max;
      tau(i) = d.movable_joint(i).tau_max;
    }
    lua_createtable(L, 0, 4);
    PushVector(L, lo);
    lua_setfield(L, -2, "q_min");
    PushVector(L, hi);
    lua_setfield(L, -2, "q_max");
    PushVector(L, v);
    lua_setfield(L, -2, "qdot_max");
    PushVector(L, tau);
    lua_setfield(L, -2, "tau_max");
    return 1;
  });
}

int l_fk(lua_State* L) {
  return Guard(L, [L] {
    const int link = LinkIndex(L, 2, "robot:fk");
    const Eigen::Isometry3d X_WL = RobotSim(L).model().CalcLinkPose(link, OptQ(L, 3, "robot:fk"));
    lua_createtable(L, 0, 2);
    PushVector(L, X_WL.translation());
    lua_setfield(L, -2, "xyz");
    Eigen::VectorXd R(9);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(3 * r + c) = X_WL.linear()(r, c);
    PushVector(L, R);
    lua_setfield(L, -2, "rotation");
    return 1;
  });
}

// The orientation of an IK target: `rpy` (URDF roll-pitch-yaw) or `R` (9 numbers, row by row,
// as robot:fk gives it), not both; nullopt when neither is given.
std::optional<Eigen::Matrix3d> TargetRotation(lua_State* L, int table, const std::string& ctx) {
  if (HasField(L, table, "rpy") && HasField(L, table, "R"))
    throw Error(ctx + ": give rpy or R, not both");
  if (HasField(L, table, "rpy"))
    return RotationFromRpy(OptVectorField(L, table, "rpy", 3, Eigen::Vector3d::Zero(), ctx));
  if (!HasField(L, table, "R")) return std::nullopt;
  const Eigen::VectorXd r = OptVectorField(L, table, "R", 9, Eigen::VectorXd::Zero(9), ctx);
  Eigen::Matrix3d R;
  R << r(0), r(1), r(2), r(3), r(4), r(5), r(6), r(7), r(8);
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0)
    throw Error(ctx + ": R is not a rotation matrix (9 numbers, row by row)");
  return R;
}

// The target of robot:ik and ctl:set_cartesian_target in table 2: the point `p_L` (link frame,
// default origin) of `link` (default the last link, named in *link) at `xyz` (required), and
// the link's orientation if rpy or R is given.
robot::IkTarget ReadIkTarget(lua_State* L, const robot::RobotDescription& d,
                             const std::string& ctx, std::string* link) {
  robot::IkTarget target;
  *link = OptStringField(L, 2, "link", d.links.back().name, ctx);
  target.link = d.GetLinkIndex(*link, ctx);
  if (!HasField(L, 2, "xyz")) throw Error(ctx + ": xyz (the point's position in W, m) is required");
  target.p_W = OptVectorField(L, 2, "xyz", 3, Eigen::Vector3d::Zero(), ctx);
  target.p_L = OptVectorField(L, 2, "p_L", 3, Eigen::Vector3d::Zero(), ctx);
  target.R_WL = TargetRotation(L, 2, ctx);
  return target;
}

// robot:ik{xyz, rpy | R, link = the last link, p_L = origin, q0 = q now | home}: damped least
// squares within the joint limits (robot/inverse_kinematics.h). Returns q and {position_error,
// rotation_error, iterations}, or nil and a message with the residual.
int l_ik(lua_State* L) {
  return Guard(L, [L] {
    luaL_checktype(L, 2, LUA_TTABLE);
    const std::string ctx = "robot:ik";
    CheckKeys(L, 2, {"xyz", "rpy", "R", "link", "p_L", "q0"}, ctx);
    const sim::Simulation& sim = RobotSim(L);
    std::string link;
    const robot::IkTarget target = ReadIkTarget(L, sim.robot().description(), ctx, &link);
    const Eigen::VectorXd q0 = HasField(L, 2, "q0")
                                   ? OptVectorField(L, 2, "q0", NumDofs(L), Eigen::VectorXd(), ctx)
                                   : CurrentQ(L, ctx + " (give q0, or)");
    const robot::IkResult r = robot::SolveIk(sim.model(), target, q0);
    if (!r.ok) {
      lua_pushnil(L);
      lua_pushstring(L, (ctx + ": no configuration within the joint limits reaches the target "
                         "of '" + link + "': best residual " + FormatExact(r.position_error) +
                         " m, " + FormatExact(r.rotation_error) + " rad after " +
                         std::to_string(r.starts) + " starts")
                            .c_str());
      return 2;
    }
    PushVector(L, r.q);
    lua_createtable(L, 0, 3);
    lua_pushnumber(L, r.position_error);
    lua_setfield(L, -2, "position_error");
    lua_pushnumber(L, r.rotation_error);
    lua_setfield(L, -2, "rotation_error");
    lua_pushinteger(L, r.iterations);
    lua_setfield(L, -2, "iterations");
    return 2;
  });
}

int l_jacobian(lua_State* L) {
  return Guard(L, [L] {
    const int link = LinkIndex(L, 2, "robot:jacobian");
    PushMatrix(L, RobotSim(L).model().CalcJacobian(link, OptPoint(L, 3, "robot:jacobian p_L"),
                                                   OptQ(L, 4, "robot:jacobian q")));
    return 1;
  });
}

int l_mass_matrix(lua_State* L) {
  return Guard(L, [L] {
    PushMatrix(L, RobotSim(L).model().CalcMassMatrix(OptQ(L, 2, "robot:mass_matrix")));
    return 1;
  });
}

int l_mbar(lua_State* L) {
  return Guard(L, [L] {
    PushMatrix(L, RobotSim(L).model().CalcMbar(OptQ(L, 2, "robot:mbar")));
    return 1;
  });
}

int l_gravity_torques(lua_State* L) {
  return Guard(L, [L] {
    PushVector(L, RobotSim(L).model().CalcGravityTorques(OptQ(L, 2, "robot:gravity_torques")));
    return 1;
  });
}

int l_coriolis(lua_State* L) {
  return Guard(L, [L] {
    const Eigen::VectorXd q = OptQ(L, 2, "robot:coriolis q");
    const Eigen::VectorXd qdot = lua_isnoneornil(L, 3)
                                     ? (CheckConfigured(L, RobotSim(L), "robot:coriolis"), RobotSim(L).qdot())
                                     : ToVector(L, 3, NumDofs(L), "robot:coriolis qdot");
    PushVector(L, RobotSim(L).model().CalcCoriolisTorques(q, qdot));
    return 1;
  });
}

int l_lambda(lua_State* L) {
  return Guard(L, [L] {
    const int link = LinkIndex(L, 2, "robot:lambda");
    PushMatrix(L, RobotSim(L).model().CalcLambda(link, OptPoint(L, 3, "robot:lambda p_L"),
                                                 OptQ(L, 4, "robot:lambda q")));
    return 1;
  });
}

// A controller's default target: the configuration now, which needs a set state.
Eigen::VectorXd DefaultTarget(lua_State* L, const std::string& ctx) {
  if (!HasField(L, 3, "q_d")) return CurrentQ(L, ctx + " (give q_d, or)");
  return Eigen::VectorXd::Zero(NumDofs(L));
}

// Gains must be finite (ToVector) and >= 0: a negative gain would turn a controller unstable.
Eigen::VectorXd NonNegativeGains(const Eigen::VectorXd& k, const std::string& what) {
  for (int i = 0; i < k.size(); ++i)
    CheckRange(k(i), 0, std::numeric_limits<double>::max(), false,
               what + "[" + std::to_string(i + 1) + "]");
  return k;
}

// Pushes the sensor table a Lua controller function receives.
void PushSensors(lua_State* L, const control::JointSensors& s) {
  lua_createtable(L, 0, 6);
  lua_pushnumber(L, s.t);
  lua_setfield(L, -2, "t");
  PushVector(L, s.q);
  lua_setfield(L, -2, "q");
  PushVector(L, s.qdot);
  lua_setfield(L, -2, "qdot");
  PushVector(L, s.theta);
  lua_setfield(L, -2, "theta");
  PushVector(L, s.thetadot);
  lua_setfield(L, -2, "thetadot");
  PushVector(L, s.tau_J);
  lua_setfield(L, -2, "tau_J");
}

int l_controller(lua_State* L) {
  return Guard(L, [L] {
    sim::Simulation& sim = UpdRobotSim(L);
    const int n = NumDofs(L);
    const std::string name = luaL_checkstring(L, 2);
    // The running controller would be destroyed under its own call.
    CheckNotInsideStep(L, "robot:controller");
    if (lua_isnoneornil(L, 3)) {
      lua_settop(L, 2);
      lua_newtable(L);
    }
    luaL_checktype(L, 3, LUA_TTABLE);
    const std::string ctx = "robot:controller('" + name + "')";
    const control::JointGains gains = control::DefaultJointGains(n);
    const Eigen::VectorXd& k_default = gains.stiffness;
    const Eigen::VectorXd& d_default = gains.damping;
    std::unique_ptr<control::JointController> controller;
    if (name == "pd_gravity") {
      CheckKeys(L, 3, {"kp", "kd", "q_d"}, ctx);
      controller = std::make_unique<control::PdGravityController>(
          OptVectorField(L, 3, "q_d", n, DefaultTarget(L, ctx), ctx),
          NonNegativeGains(OptVectorField(L, 3, "kp", n, k_default, ctx), ctx + " kp"),
          NonNegativeGains(OptVectorField(L, 3, "kd", n, d_default, ctx), ctx + " kd"));
    } else if (name == "joint_impedance") {
      CheckKeys(L, 3, {"stiffness", "damping_ratio", "q_d"}, ctx);
      controller = std::make_unique<control::JointImpedanceController>(
          OptVectorField(L, 3, "q_d", n, DefaultTarget(L, ctx), ctx),
          NonNegativeGains(OptVectorField(L, 3, "stiffness", n, k_default, ctx), ctx + " stiffness"),
          NonNegativeGains(OptVectorField(L, 3, "damping_ratio", n, Eigen::VectorXd::Constant(n, 1.0), ctx),
                           ctx + " damping_ratio"));
    } else if (name == "lua") {
      CheckKeys(L, 3, {"fn"}, ctx);
      if (lua_getfield(L, 3, "fn") != LUA_TFUNCTION)
        throw Error(ctx + ": field 'fn' must be a function(sensors, robot) returning tau_d");
      const int fn_ref = luaL_ref(L, LUA_REGISTRYINDEX);
      lua_pushvalue(L, 1);
      const int robot_ref = luaL_ref(L, LUA_REGISTRYINDEX);
      controller = std::make_unique<control::FunctionController>(
          "lua", [L, fn_ref, robot_ref, n](const control::JointSensors& s) {
            DepthScope scope(&GetContext(L).controller_depth);
            lua_rawgeti(L, LUA_REGISTRYINDEX, fn_ref);
            PushSensors(L, s);
            lua_rawgeti(L, LUA_REGISTRYINDEX, robot_ref);
            ProtectedCall(L, 2, 1);
            Eigen::VectorXd tau;
            try {
              tau = ToVector(L, -1, n, "lua controller result");
            } catch (...) {
              lua_pop(L, 1);
              throw;
            }
            lua_pop(L, 1);
            return tau;
          });
    } else if (name == "ccic" || name == "comparative" || name == "cartesian_impedance") {
      controller = MakeCartesianController(L, sim, name);
    } else {
      throw Error("robot:controller: unknown controller '" + name +
                  "' (known: pd_gravity, joint_impedance, lua, ccic, comparative, "
                  "cartesian_impedance)");
    }
    if (HasField(L, 3, "q_d"))
      robot::CheckWithinJointLimits(sim.robot().description(), controller->target(sim.time()),
                                    ctx + " q_d");
    sim.SetController(std::move(controller));
    NewUserdata<ControllerRef>(L, kControllerType,
                               ControllerRef{*static_cast<SimPtr*>(lua_touserdata(L, 1)),
                                             sim.controller_generation()});
    return 1;
  });
}

control::JointTargetController& CheckTargetController(lua_State* L, const char* what) {
  auto* c = dynamic_cast<control::JointTargetController*>(&CheckController(L, what));
  if (!c) throw Error(std::string(what) + ": this controller has no joint target");
  return *c;
}

int l_ctl_set_target(lua_State* L) {
  return Guard(L, [L] {
    control::JointTargetController& c = CheckTargetController(L, "controller:set_target");
    auto* ref = static_cast<ControllerRef*>(lua_touserdata(L, 1));
    const Eigen::VectorXd q = ToVector(L, 2, ref->sim->robot().num_dofs(), "controller:set_target");
    robot::CheckWithinJointLimits(ref->sim->robot().description(), q, "controller:set_target");
    const double duration = lua_isnoneornil(L, 3) ? 0.0 : CheckFiniteArg(L, 3, "controller:set_target duration");
    CheckRange(duration, 0, std::numeric_limits<double>::max(), false, "controller:set_target duration (s)");
    c.SetTarget(q, ref->sim->time(), duration);
    return 0;
  });
}

// ctl:set_cartesian_target{xyz, rpy | R, link, p_L, duration, waypoints = 50}: the link point
// moves on the straight line from where the target puts it now to xyz (its orientation from
// the current one to rpy/R by slerp, kept when neither is given), through joint waypoints from
// inverse kinematics, each started from the one before.
int l_ctl_set_cartesian_target(lua_State* L) {
  return Guard(L, [L] {
    const std::string ctx = "controller:set_cartesian_target";
    control::JointTargetController& c = CheckTargetController(L, ctx.c_str());
    auto* ref = static_cast<ControllerRef*>(lua_touserdata(L, 1));
    const sim::Simulation& sim = *ref->sim;
    luaL_checktype(L, 2, LUA_TTABLE);
    CheckKeys(L, 2, {"xyz", "rpy", "R", "link", "p_L", "duration", "waypoints"}, ctx);
    std::string link;
    robot::IkTarget target = ReadIkTarget(L, sim.robot().description(), ctx, &link);
    const Eigen::Vector3d goal = target.p_W;
    const std::optional<Eigen::Matrix3d> R_given = target.R_WL;
    const double duration = OptRangeField(L, 2, "duration", 0, 0, 1e6, false, ctx + " duration (s)");
    const double n_raw = OptRangeField(L, 2, "waypoints", 50, 1, 10000, false, ctx + " waypoints");
    if (n_raw != std::floor(n_raw)) throw Error(ctx + ": waypoints must be an integer");
    const int n = static_cast<int>(n_raw);
    const Eigen::VectorXd q_now = c.target(sim.time());
    const Eigen::Isometry3d X_start = sim.model().CalcLinkPose(target.link, q_now);
    const Eigen::Vector3d start = X_start * target.p_L;
    const Eigen::Matrix3d R_goal = R_given ? *R_given : Eigen::Matrix3d(X_start.linear());
    const Eigen::Quaterniond r0(X_start.linear()), r1(R_goal);
    robot::IkOptions options;
    options.restarts = 0;  // each waypoint from the one before: one continuous branch
    std::vector<Eigen::VectorXd> waypoints;
    Eigen::VectorXd q = q_now;
    for (int k = 1; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      target.p_W = start + s * (goal - start);
      target.R_WL = r0.slerp(s, r1).toRotationMatrix();
      const robot::IkResult r = robot::SolveIk(sim.model(), target, q, options);
      if (!r.ok)
        throw Error(ctx + ": the line to (" + FormatExact(goal.x()) + ", " + FormatExact(goal.y()) +
                    ", " + FormatExact(goal.z()) + ") leaves what '" + link +
                    "' reaches within the joint limits at " + FormatExact(s) +
                    " of the way (residual " + FormatExact(r.position_error) + " m, " +
                    FormatExact(r.rotation_error) + " rad)");
      // A jump between neighbours is a branch change (a singularity or a limit), not a line.
      if ((r.q - q).cwiseAbs().maxCoeff() > 0.5)
        throw Error(ctx + ": the line passes a singularity or a joint limit at " +
                    FormatExact(s) + " of the way (a joint jumps by " +
                    FormatExact((r.q - q).cwiseAbs().maxCoeff()) +
                    " rad between waypoints): choose another goal, or more waypoints");
      q = r.q;
      waypoints.push_back(q);
    }
    c.SetPath(waypoints, sim.time(), duration);
    return 0;
  });
}

int l_ctl_target(lua_State* L) {
  return Guard(L, [L] {
    control::JointTargetController& c = CheckTargetController(L, "controller:target");
    auto* ref = static_cast<ControllerRef*>(lua_touserdata(L, 1));
    PushVector(L, c.target(ref->sim->time()));
    return 1;
  });
}

int l_ctl_name(lua_State* L) {
  return Guard(L, [L] {
    lua_pushstring(L, CheckController(L, "controller:name").name().c_str());
    return 1;
  });
}

int l_robot_gc(lua_State* L) { return GcUserdata<SimPtr>(L, kRobotType); }
int l_ctl_gc(lua_State* L) { return GcUserdata<ControllerRef>(L, kControllerType); }

}  // namespace

void PushRobot(lua_State* L, const SimPtr& sim) { NewUserdata<SimPtr>(L, kRobotType, sim); }

control::JointController& CheckController(lua_State* L, const std::string& what) {
  auto* ref = static_cast<ControllerRef*>(luaL_checkudata(L, 1, kControllerType));
  control::JointController* c = ref->sim->controller();
  if (!c || ref->sim->controller_generation() != ref->generation)
    throw Error(what + ": this controller was replaced by a later robot:controller(...) call; "
                "use the object that call returned");
  return *c;
}

void RegisterRobot(lua_State* L) {
  static const luaL_Reg robot_methods[] = {
      {"q", l_vector<&sim::Simulation::q>},
      {"qdot", l_vector<&sim::Simulation::qdot>},
      {"theta", l_vector<&sim::Simulation::theta>},
      {"thetadot", l_vector<&sim::Simulation::thetadot>},
      {"tau_J", l_vector<&sim::Simulation::tau_J>},
      {"tau_d", l_vector<&sim::Simulation::tau_d>},
      {"set_q", l_set_q},
      {"set_theta", l_set_theta},
      {"num_joints", l_num_joints},
      {"joint_names", l_joint_names},
      {"link_names", l_link_names},
      {"limits", l_limits},
      {"fk", l_fk},
      {"ik", l_ik},
      {"jacobian", l_jacobian},
      {"mass_matrix", l_mass_matrix},
      {"mbar", l_mbar},
      {"gravity_torques", l_gravity_torques},
      {"coriolis", l_coriolis},
      {"lambda", l_lambda},
      {"controller", l_controller},
      {nullptr, nullptr}};
  luaL_newmetatable(L, kRobotType);
  luaL_newlib(L, robot_methods);
  lua_setfield(L, -2, "__index");
  lua_pushcfunction(L, l_robot_gc);
  lua_setfield(L, -2, "__gc");
  lua_pop(L, 1);

  static const luaL_Reg controller_methods[] = {{"set_target", l_ctl_set_target},
                                                {"set_cartesian_target", l_ctl_set_cartesian_target},
                                                {"target", l_ctl_target},
                                                {"name", l_ctl_name},
                                                {nullptr, nullptr}};
  luaL_newmetatable(L, kControllerType);
  luaL_newlib(L, controller_methods);
  lua_setfield(L, -2, "__index");
  lua_pushcfunction(L, l_ctl_gc);
  lua_setfield(L, -2, "__gc");
  lua_pop(L, 1);
}

}  // namespace clampsim::lua
