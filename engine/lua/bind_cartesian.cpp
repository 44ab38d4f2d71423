// Lua bindings of engine/control's Cartesian controllers (cartesian_controller.h):
// robot:controller("ccic" | "comparative" | "cartesian_impedance", {...}) and the methods
// they add to the Controller type (targets, set_force_limit, state).
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "control/cartesian_controller.h"
#include "geometry/mesh.h"
#include "lua/bindings.h"
#include "lua/lua_util.h"
#include "lua/scene_files.h"
#include "sim/clamp_monitor.h"

namespace clampsim::lua {
namespace {

// The controller of the Controller userdata at index 1 (ControllerRef's first member is the
// SimPtr, see bind_robot.cpp), if it is a Cartesian one.
control::CartesianController& CheckCartesian(lua_State* L, const char* what) {
  auto* sim = static_cast<SimPtr*>(luaL_checkudata(L, 1, kControllerType));
  auto* c = dynamic_cast<control::CartesianController*>((*sim)->controller());
  if (!c) throw Error(std::string(what) + ": this controller is not a Cartesian controller");
  return *c;
}
sim::Simulation& ControllerSim(lua_State* L) {
  return **static_cast<SimPtr*>(luaL_checkudata(L, 1, kControllerType));
}

Eigen::Vector3d Vec3Field(lua_State* L, int t, const char* key, const Eigen::Vector3d& fallback,
                          const std::string& ctx) {
  return OptVectorField(L, t, key, 3, fallback, ctx);
}

// The point furthest in contact now: the touching pair with the largest normal force on a
// robot link, as a point on that link (ground truth from the contact module).
std::optional<control::ContactPoint> GroundTruthPoint(const sim::Simulation& sim) {
  const robot::RobotDescription& d = sim.robot().description();
  const contact::PairReport* best = nullptr;
  const std::vector<contact::PairReport> contacts = sim.Contacts();
  for (const contact::PairReport& r : contacts) {
    if (d.FindLink(r.link) < 0) continue;
    if (!best || r.normal_force > best->normal_force) best = &r;
  }
  if (!best) return std::nullopt;
  const int link = d.FindLink(best->link);
  const Eigen::Isometry3d X_WL = sim.model().CalcLinkPose(link, sim.q());
  return control::ContactPoint{link, X_WL.inverse() * best->p_WC};
}

}  // namespace

std::unique_ptr<control::JointController> MakeCartesianController(lua_State* L, sim::Simulation& sim,
                                                                   const std::string& name) {
  const std::string ctx = "robot:controller('" + name + "')";
  const control::CartesianLaw law = control::ParseCartesianLaw(name);
  CheckKeys(L, 3, {"link", "point", "K", "D", "lambda_d", "K_rot", "D_rot", "lambda_d_rot",
                   "nullspace", "K_null", "D_null", "ideal", "f_max_clamp", "zone_f_max", "f_max_free", "v_max",
                   "contact_threshold", "contact_release", "g_u", "filter_tau", "stability",
                   "v_max_dynamic", "v_quasi_static", "observer_gain", "lambda_damping",
                   "jc_damping", "contact_point", "model", "sensor_delay"}, ctx);
  control::CartesianParams p =
      law == control::CartesianLaw::kCcic ? control::CartesianParams{} : control::ComparativeDefaults();
  p.law = law;
  const robot::RobotDescription& d = sim.robot().description();
  const int n = d.num_dofs();
  p.link = d.GetLinkIndex(OptStringField(L, 3, "link", d.links.back().name, ctx), ctx + " link");
  p.p_LE = Vec3Field(L, 3, "point", p.p_LE, ctx);
  p.K = Vec3Field(L, 3, "K", p.K, ctx);
  p.D = Vec3Field(L, 3, "D", p.D, ctx);
  p.Lambda_d = Vec3Field(L, 3, "lambda_d", p.Lambda_d, ctx);
  p.K_rot = Vec3Field(L, 3, "K_rot", p.K_rot, ctx);
  p.D_rot = Vec3Field(L, 3, "D_rot", p.D_rot, ctx);
  p.Lambda_d_rot = Vec3Field(L, 3, "lambda_d_rot", p.Lambda_d_rot, ctx);
  p.nullspace = OptBoolField(L, 3, "nullspace", p.nullspace, ctx);
  const double kHuge = std::numeric_limits<double>::max();
  p.K_null = OptRangeField(L, 3, "K_null", p.K_null, 0, kHuge, false, ctx);
  p.D_null = OptRangeField(L, 3, "D_null", p.D_null, 0, kHuge, false, ctx);
  p.ideal = OptBoolField(L, 3, "ideal", p.ideal, ctx);
  p.f_max_clamp = OptRangeField(L, 3, "f_max_clamp", p.f_max_clamp, 0, kHuge, false, ctx);
  p.zone_f_max = OptBoolField(L, 3, "zone_f_max", p.zone_f_max, ctx);
  p.f_max_free = OptRangeField(L, 3, "f_max_free", p.f_max_free, 0, kHuge, false, ctx);
  p.v_max_free = OptRangeField(L, 3, "v_max", p.v_max_free, 0, kHuge, false, ctx);
  p.contact_threshold = OptRangeField(L, 3, "contact_threshold", p.contact_threshold, 0, kHuge, false, ctx);
  p.contact_release = OptRangeField(L, 3, "contact_release", p.contact_threshold / 2, 0, kHuge, false, ctx);
  p.g_u = OptRangeField(L, 3, "g_u", p.g_u, 0, kHuge, false, ctx);
  p.filter_tau = OptRangeField(L, 3, "filter_tau", p.filter_tau, 0, kHuge, false, ctx);
  p.stability = OptBoolField(L, 3, "stability", p.stability, ctx);
  p.v_max_dynamic = OptRangeField(L, 3, "v_max_dynamic", p.v_max_dynamic, 0, kHuge, false, ctx);
  p.v_quasi_static = OptRangeField(L, 3, "v_quasi_static", p.v_quasi_static, 0, kHuge, false, ctx);
  p.observer_gain = OptVectorField(L, 3, "observer_gain", n, Eigen::VectorXd::Constant(n, 100.0), ctx);
  for (int i = 0; i < n; ++i)
    CheckRange(p.observer_gain(i), 0, kHuge, true, ctx + ": observer_gain[" + std::to_string(i + 1) + "]");
  const std::pair<const char*, const Eigen::Vector3d*> gains[] = {
      {"K", &p.K}, {"D", &p.D}, {"lambda_d", &p.Lambda_d}, {"K_rot", &p.K_rot},
      {"D_rot", &p.D_rot}, {"lambda_d_rot", &p.Lambda_d_rot}};
  for (const auto& [key, g] : gains)
    for (int i = 0; i < 3; ++i)
      CheckRange((*g)(i), 0, kHuge, false, ctx + ": " + key + "[" + std::to_string(i + 1) + "]");
  p.lambda_damping = OptRangeField(L, 3, "lambda_damping", p.lambda_damping, 0, kHuge, false, ctx);
  p.jc_damping = OptRangeField(L, 3, "jc_damping", p.jc_damping, 0, kHuge, false, ctx);
  p.dt = sim.options().dt;
  CheckConfigured(L, sim, ctx);
  auto controller = std::make_unique<control::CartesianController>(p, sim.model(), sim.q());

  // Where the contact is: "flange" (the end-effector point), "ground_truth" (contact module),
  // or a fixed point {link = name, p_L = {x, y, z}}.
  const int type = lua_getfield(L, 3, "contact_point");
  if (type == LUA_TSTRING) {
    const std::string method = lua_tostring(L, -1);
    if (method == "ground_truth") {
      const sim::Simulation* s = &sim;
      controller->SetContactPointSource(
          [s](const control::JointSensors&, const Eigen::Vector3d&) { return GroundTruthPoint(*s); });
    } else if (method == "forward") {
      // Fig. 3.33: the end-effector's surface point furthest forward in the direction of motion.
      // Surface: the collision meshes' vertices of the end-effector link, or of the nearest
      // link above it that has collision meshes (the Panda's flange link has none).
      std::vector<control::LinkPoints> points;
      for (int link = p.link; link >= 0 && points.empty();) {
        control::LinkPoints set{link, {}};
        for (const robot::CollisionShapeDescription& c : d.links[link].collisions) {
          if (c.kind != robot::CollisionShapeDescription::Kind::kMesh) continue;
          for (const Eigen::Vector3d& v : geometry::LoadMesh(c.mesh_path).vertices) set.p_L.push_back(c.X_LG * v);
        }
        if (!set.p_L.empty()) points.push_back(set);
        int parent = -1;
        for (const robot::JointDescription& j : d.joints)
          if (j.child_link == link) parent = j.parent_link;
        link = parent;
      }
      if (points.empty()) throw Error(ctx + ": contact_point 'forward': the end-effector has no collision mesh");
      const robot::RigidModel* model = &sim.model();
      controller->SetContactPointSource(
          [points, model](const control::JointSensors& s, const Eigen::Vector3d& direction_W) {
            return control::FurthestForwardPoint(*model, points, s.q, direction_W);
          });
    } else if (method == "obb_centre") {
      // Fig. 3.30: the centre of the end-effector tree's OBB nearest the environment, taken as
      // the leaf of the clamp monitor's dangerous pair (this step's evaluation, measured q) of
      // the end-effector link or the nearest link above it with collision meshes. While that
      // link is not flagged (at rest the velocity early-outs clear it) the last such point is
      // held; before the first flag, or without a monitor: none (the end-effector point).
      int tree_link = p.link;
      auto has_mesh = [&](int link) {
        for (const robot::CollisionShapeDescription& c : d.links[link].collisions)
          if (c.kind == robot::CollisionShapeDescription::Kind::kMesh) return true;
        return false;
      };
      while (tree_link >= 0 && !has_mesh(tree_link)) {
        int parent = -1;
        for (const robot::JointDescription& j : d.joints)
          if (j.child_link == tree_link) parent = j.parent_link;
        tree_link = parent;
      }
      if (tree_link < 0) throw Error(ctx + ": contact_point 'obb_centre': the end-effector has no collision mesh");
      const sim::Simulation* s = &sim;
      const robot::RigidModel* model = &sim.model();
      const std::string tree_name = d.links[tree_link].name;
      auto last = std::make_shared<std::optional<control::ContactPoint>>();
      controller->SetContactPointSource(
          [s, model, tree_link, tree_name, last](const control::JointSensors& sensors,
                                                  const Eigen::Vector3d&) -> std::optional<control::ContactPoint> {
            const sim::ClampMonitor* monitor = s->clamp_monitor();
            if (!monitor) return std::nullopt;
            clamp::Obb leaf_W, partner_W;
            const int index = monitor->FindLink(tree_name, "contact_point 'obb_centre'");
            if (monitor->DangerousBoxes(index, &leaf_W, &partner_W)) {
              *last = control::ContactPoint{tree_link,
                                            model->CalcLinkPose(tree_link, sensors.q).inverse() * leaf_W.p_WBo};
            }
            return *last;
          });
    } else if (method != "flange") {
      throw Error(ctx + ": unknown contact_point method '" + method +
                  "' (known: flange, ground_truth, forward, obb_centre, or a table {link, p_L})");
    }
  } else if (type == LUA_TTABLE) {
    const std::string pctx = ctx + " contact_point";
    CheckKeys(L, -1, {"link", "p_L"}, pctx);
    control::ContactPoint point;
    point.link = d.GetLinkIndex(OptStringField(L, -1, "link", d.links.back().name, pctx), pctx);
    point.p_L = Vec3Field(L, -1, "p_L", Eigen::Vector3d::Zero(), pctx);
    controller->SetContactPointSource(
        [point](const control::JointSensors&, const Eigen::Vector3d&) { return point; });
  } else if (type != LUA_TNIL) {
    throw Error(ctx + ": contact_point must be a string or a table {link, p_L}");
  }
  lua_pop(L, 1);

  // The controller's own model, when it should differ from the plant.
  if (lua_getfield(L, 3, "model") == LUA_TTABLE) {
    const std::string mctx = ctx + " model";
    CheckKeys(L, -1, {"mass_scale"}, mctx);
    const double scale = OptNumberField(L, -1, "mass_scale", 1, mctx);
    if (!(scale > 0) || !std::isfinite(scale)) throw Error(mctx + ": mass_scale must be > 0");
    robot::RobotDescription scaled = d;
    for (robot::LinkDescription& link : scaled.links) {
      link.mass *= scale;
      link.I_Lcm_L *= scale;
    }
    controller->SetOwnModel(std::make_unique<robot::RigidModel>(
        scaled, sim.robot().drive(), sim.robot().options().X_WB, sim.options().gravity_W));
  } else if (!lua_isnil(L, -1)) {
    throw Error(ctx + ": model must be a table {mass_scale}");
  }
  lua_pop(L, 1);
  const double delay = OptNumberField(L, 3, "sensor_delay", 0, ctx);
  if (!(delay >= 0) || delay != std::floor(delay))
    throw Error(ctx + ": sensor_delay must be a whole number of control steps >= 0");
  controller->SetSensorDelay(static_cast<int>(delay));
  return controller;
}

namespace {

// ctl:targets({{xyz, rpy | rotation, duration}, ...}, {loop = false})
int l_ctl_targets(lua_State* L) {
  return Guard(L, [L] {
    control::CartesianController& c = CheckCartesian(L, "controller:targets");
    sim::Simulation& sim = ControllerSim(L);
    luaL_checktype(L, 2, LUA_TTABLE);
    const std::string ctx = "controller:targets";
    bool loop = false;
    if (lua_istable(L, 3)) {
      CheckKeys(L, 3, {"loop"}, ctx);
      loop = OptBoolField(L, 3, "loop", false, ctx);
    }
    CheckConfigured(L, sim, ctx);
    const Eigen::Isometry3d X_WL = sim.model().CalcLinkPose(c.params().link, sim.q());
    std::vector<control::CartesianTarget> targets;
    const int count = static_cast<int>(lua_rawlen(L, 2));
    for (int i = 1; i <= count; ++i) {
      const std::string tctx = ctx + "[" + std::to_string(i) + "]";
      lua_rawgeti(L, 2, i);
      if (!lua_istable(L, -1)) throw Error(tctx + ": expected a table {xyz, rpy | rotation, duration}");
      CheckKeys(L, -1, {"xyz", "rpy", "rotation", "duration"}, tctx);
      if (!HasField(L, -1, "xyz")) throw Error(tctx + ": field 'xyz' is required");
      control::CartesianTarget target;
      target.X_WE.translation() = OptVectorField(L, -1, "xyz", 3, Eigen::Vector3d::Zero(), tctx);
      target.X_WE.linear() = X_WL.linear();  // keep the current orientation unless given
      if (HasField(L, -1, "rpy"))
        target.X_WE.linear() = RotationFromRpy(OptVectorField(L, -1, "rpy", 3, Eigen::Vector3d::Zero(), tctx));
      if (HasField(L, -1, "rotation")) {
        const Eigen::VectorXd r = OptVectorField(L, -1, "rotation", 9, Eigen::VectorXd::Zero(9), tctx);
        Eigen::Matrix3d R;
        R << r(0), r(1), r(2), r(3), r(4), r(5), r(6), r(7), r(8);
        if (!((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-6) || !(R.determinant() > 0))
          throw Error(tctx + ": rotation must be a proper rotation matrix (row-major)");
        target.X_WE.linear() = R;
      }
      target.duration = OptNumberField(L, -1, "duration", std::numeric_limits<double>::infinity(), tctx);
      targets.push_back(target);
      lua_pop(L, 1);
    }
    c.SetTargets(targets, loop, sim.time());
    return 0;
  });
}

// ctl:set_force_limit(f_max, clamping)
int l_ctl_set_force_limit(lua_State* L) {
  return Guard(L, [L] {
    control::CartesianController& c = CheckCartesian(L, "controller:set_force_limit");
    const double f_max = CheckFiniteArg(L, 2, "controller:set_force_limit f_max");  // range: below
    const bool clamping = lua_isnoneornil(L, 3) ? true : lua_toboolean(L, 3);
    c.SetForceLimit(f_max, clamping);
    return 0;
  });
}

// ctl:state() -> {f_c = {...}, f_max = ..., contact = true, ...}: the published signals.
int l_ctl_state(lua_State* L) {
  return Guard(L, [L] {
    control::CartesianController& c = CheckCartesian(L, "controller:state");
    const auto signals = c.SignalList();
    lua_createtable(L, 0, static_cast<int>(signals.size()));
    for (const auto& [name, width] : signals) {
      const Eigen::VectorXd v = c.SignalValue(name);
      if (name == "contact" || name == "clamping" || name == "clamping_contact" ||
          name == "stab_active") {
        lua_pushboolean(L, v(0) != 0);
      } else if (width == 1) {
        lua_pushnumber(L, v(0));
      } else {
        PushVector(L, v);
      }
      lua_setfield(L, -2, name.c_str());
    }
    lua_pushnumber(L, c.reach());
    lua_setfield(L, -2, "reach");
    return 1;
  });
}

// robot:add_external_force(link, p_L, f_W): a constant push on the plant (see Simulation).
int l_robot_add_external_force(lua_State* L) {
  return Guard(L, [L] {
    sim::Simulation& sim = **static_cast<SimPtr*>(luaL_checkudata(L, 1, kRobotType));
    const std::string ctx = "robot:add_external_force";
    const int link = sim.robot().description().GetLinkIndex(luaL_checkstring(L, 2), ctx);
    sim.AddExternalForce(link, ToVector(L, 3, 3, ctx + " p_L"), ToVector(L, 4, 3, ctx + " f_W"));
    return 0;
  });
}

int l_robot_clear_external_forces(lua_State* L) {
  return Guard(L, [L] {
    (*static_cast<SimPtr*>(luaL_checkudata(L, 1, kRobotType)))->ClearExternalForces();
    return 0;
  });
}

}  // namespace

void RegisterCartesian(lua_State* L) {
  luaL_getmetatable(L, kRobotType);
  lua_getfield(L, -1, "__index");
  static const luaL_Reg robot_methods[] = {{"add_external_force", l_robot_add_external_force},
                                           {"clear_external_forces", l_robot_clear_external_forces},
                                           {nullptr, nullptr}};
  luaL_setfuncs(L, robot_methods, 0);
  lua_pop(L, 2);
  luaL_getmetatable(L, kControllerType);
  lua_getfield(L, -1, "__index");
  static const luaL_Reg methods[] = {{"targets", l_ctl_targets},
                                     {"set_force_limit", l_ctl_set_force_limit},
                                     {"state", l_ctl_state},
                                     {nullptr, nullptr}};
  luaL_setfuncs(L, methods, 0);
  lua_pop(L, 2);
}

}  // namespace clampsim::lua
