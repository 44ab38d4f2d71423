// Lua bindings of engine/human: the anthropometric human in the scene (sim:human), its
// Human type, and zones built around its segments (sim:zones_from_human). Adds methods to the
// Simulation type.
#include <cstdlib>
#include <limits>

#include "lua/bindings.h"
#include "lua/human_file.h"
#include "lua/lua_util.h"
#include "lua/scene_files.h"

namespace clampsim::lua {
namespace {

constexpr const char* kHumanType = "clampsim.Human";
constexpr const char* kDefaultTable = "bodyparts/human.lua";
constexpr const char* kDefaultDatabase = "bodyparts/database.lua";

struct HumanRef {
  SimPtr sim;
  std::string name;
};

HumanRef& CheckHuman(lua_State* L, int index = 1) {
  return *static_cast<HumanRef*>(luaL_checkudata(L, index, kHumanType));
}

// The number at t[key] in (0, 1e4] (a dimension, fraction or parameter).
double Positive(lua_State* L, int t, const char* key, const std::string& where, bool zero_ok = false) {
  if (!HasField(L, t, key)) throw Error(where + ": '" + key + "' missing");
  return OptRangeField(L, t, key, 0, 0, 1e6, !zero_ok, where);
}

// Reads t[field] (a table) as name -> number for exactly the given names.
std::map<std::string, double> NamedNumbers(lua_State* L, int t, const char* field,
                                           const std::vector<std::string>& names,
                                           const std::string& where) {
  if (lua_getfield(L, t, field) != LUA_TTABLE) throw Error(where + ": '" + field + "' must be a table");
  const int i = lua_gettop(L);
  CheckKeys(L, i, names, where + " " + field);
  std::map<std::string, double> out;
  for (const std::string& n : names) out[n] = Positive(L, i, n.c_str(), where + " " + field);
  lua_pop(L, 1);
  return out;
}

// The names of a table's string keys, in sorted order (Lua's order is not deterministic).
std::vector<std::string> Keys(lua_State* L, int t) {
  std::vector<std::string> keys;
  lua_pushnil(L);
  while (lua_next(L, t) != 0) {
    if (lua_type(L, -2) == LUA_TSTRING) keys.push_back(lua_tostring(L, -2));
    lua_pop(L, 1);
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

std::vector<std::string> StringList(lua_State* L, int t, const char* field, const std::string& where) {
  std::vector<std::string> out;
  if (lua_getfield(L, t, field) != LUA_TTABLE) throw Error(where + ": '" + field + "' must be a list");
  for (int k = 1; k <= static_cast<int>(lua_rawlen(L, -1)); ++k) {
    lua_rawgeti(L, -1, k);
    if (lua_type(L, -1) != LUA_TSTRING) throw Error(where + ": '" + field + "' must hold names");
    out.push_back(lua_tostring(L, -1));
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  return out;
}

std::string MeshDir() {
  const char* dir = std::getenv("CLAMPSIM_CACHE_DIR");
  return (dir && *dir ? std::string(dir) : std::string(".cache/clampsim")) + "/human";
}

}  // namespace

human::Anthropometry LoadAnthropometry(lua_State* L, const std::string& path) {
  const int t = RunDataFile(L, path, "human table", "{dimensions, segments, joints, ...}");
  CheckKeys(L, t,
            {"source", "sexes", "percentiles", "dimensions_source", "dimensions", "bmi_source",
             "bmi", "segments_source", "segments", "proportions_source", "proportions",
             "assumptions", "joints", "base", "postures"},
            path);
  human::Anthropometry a;
  a.source = OptStringField(L, t, "source", path, path);
  a.sexes = StringList(L, t, "sexes", path);
  if (lua_getfield(L, t, "percentiles") != LUA_TTABLE) throw Error(path + ": 'percentiles' must be a list");
  for (int k = 1; k <= static_cast<int>(lua_rawlen(L, -1)); ++k) {
    lua_rawgeti(L, -1, k);
    if (!lua_isinteger(L, -1)) throw Error(path + ": 'percentiles' must hold integers");
    a.percentiles.push_back(static_cast<int>(lua_tointeger(L, -1)));
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  if (lua_getfield(L, t, "dimensions") != LUA_TTABLE) throw Error(path + ": 'dimensions' must be a table");
  const int dims = lua_gettop(L);
  CheckKeys(L, dims, a.sexes, path + " dimensions");
  for (const std::string& sex : a.sexes) {
    if (lua_getfield(L, dims, sex.c_str()) != LUA_TTABLE)
      throw Error(path + ": dimensions." + sex + " must be a table");
    for (int p : a.percentiles) {
      const std::string where = path + ": dimensions." + sex + "[" + std::to_string(p) + "]";
      if (lua_geti(L, -1, p) != LUA_TTABLE) throw Error(where + " missing");
      const int row = lua_gettop(L);
      CheckKeys(L, row, human::DimensionNames(), where);
      for (const std::string& n : human::DimensionNames())
        a.dimensions[sex][p][n] = Positive(L, row, n.c_str(), where);
      lua_pop(L, 1);
    }
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  a.bmi = NamedNumbers(L, t, "bmi", a.sexes, path);
  if (lua_getfield(L, t, "segments") != LUA_TTABLE) throw Error(path + ": 'segments' must be a table");
  CheckKeys(L, -1, human::SegmentNames(), path + " segments");
  for (const std::string& n : human::SegmentNames()) {
    const std::string where = path + ": segments." + n;
    if (lua_getfield(L, -1, n.c_str()) != LUA_TTABLE) throw Error(where + " missing");
    const int s = lua_gettop(L);
    CheckKeys(L, s, {"mass", "com", "gyration", "density"}, where);
    human::SegmentFractions f;
    f.mass = Positive(L, s, "mass", where);
    f.com = Positive(L, s, "com", where);
    f.gyration = Positive(L, s, "gyration", where, true);
    f.density = Positive(L, s, "density", where);
    a.segments[n] = f;
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  a.proportions = NamedNumbers(L, t, "proportions", human::ProportionNames(), path);
  a.assumptions = NamedNumbers(L, t, "assumptions", human::AssumptionNames(), path);
  if (lua_getfield(L, t, "joints") != LUA_TTABLE) throw Error(path + ": 'joints' must be a table");
  CheckKeys(L, -1, human::JointNames(), path + " joints");
  for (const std::string& n : human::JointNames()) {
    const std::string where = path + ": joints." + n;
    if (lua_getfield(L, -1, n.c_str()) != LUA_TTABLE) throw Error(where + " missing");
    const int j = lua_gettop(L);
    CheckKeys(L, j, {"stiffness", "damping", "range"}, where);
    human::JointParams p;
    p.stiffness = Positive(L, j, "stiffness", where);
    p.damping = Positive(L, j, "damping", where, true);
    if (lua_getfield(L, j, "range") != LUA_TTABLE) throw Error(where + ".range must be a table");
    const int r = lua_gettop(L);
    for (const std::string& dof : Keys(L, r)) {
      lua_getfield(L, r, dof.c_str());
      const Eigen::VectorXd lim = ToVector(L, -1, 2, where + ".range." + dof);
      if (!(lim(0) < lim(1)) || std::abs(lim(0)) > 3.2 || std::abs(lim(1)) > 3.2)
        throw Error(where + ".range." + dof + " must be {lo, hi} with -3.2 <= lo < hi <= 3.2 rad");
      p.range[dof] = {lim(0), lim(1)};
      lua_pop(L, 1);
    }
    lua_pop(L, 2);
    a.joints[n] = p;
  }
  lua_pop(L, 1);
  {
    const auto base = NamedNumbers(L, t, "base",
                                   {"stiffness", "damping", "rotational_stiffness", "rotational_damping"},
                                   path);
    a.base_stiffness = base.at("stiffness");
    a.base_damping = base.at("damping");
    a.base_rot_stiffness = base.at("rotational_stiffness");
    a.base_rot_damping = base.at("rotational_damping");
  }
  if (lua_getfield(L, t, "postures") != LUA_TTABLE) throw Error(path + ": 'postures' must be a table");
  const int postures = lua_gettop(L);
  for (const std::string& name : Keys(L, postures)) {
    lua_getfield(L, postures, name.c_str());
    const int p = lua_gettop(L);
    if (!lua_istable(L, p)) throw Error(path + ": postures." + name + " must be a table");
    for (const std::string& c : Keys(L, p))
      a.postures[name][c] = OptRangeField(L, p, c.c_str(), 0, -3.2, 3.2, false,
                                          path + ": postures." + name);
    lua_pop(L, 1);
  }
  lua_pop(L, 2);
  return a;
}

human::Anthropometry LoadAnthropometryFile(const std::string& path) {
  std::unique_ptr<lua_State, void (*)(lua_State*)> L(luaL_newstate(), lua_close);
  luaL_openlibs(L.get());
  return LoadAnthropometry(L.get(), path);
}

namespace {

// sim:human{name, sex, percentile, posture, dominant, position, yaw, joints, fixed_joints, data,
//           database, dissipation, friction, overlap_tolerance, rest = {segment, on, joint}}
int l_human(lua_State* L) {
  return Guard(L, [L] {
    SimPtr& sim = CheckSim(L, 1);
    if (lua_isnoneornil(L, 2)) {
      lua_settop(L, 1);
      lua_newtable(L);
    }
    luaL_checktype(L, 2, LUA_TTABLE);
    const std::string ctx = "sim:human";
    CheckKeys(L, 2,
              {"name", "sex", "percentile", "posture", "dominant", "position", "yaw", "joints",
               "fixed_joints", "data", "database", "dissipation", "friction", "overlap_tolerance",
               "rest"},
              ctx);
    const human::Anthropometry table =
        LoadAnthropometry(L, ResolvePath(L, OptStringField(L, 2, "data", kDefaultTable, ctx)));
    const scene::BodyPartDatabase db =
        LoadBodyPartDatabase(L, ResolvePath(L, OptStringField(L, 2, "database", kDefaultDatabase, ctx)));
    human::HumanOptions o;
    o.sex = OptStringField(L, 2, "sex", o.sex, ctx);
    if (HasField(L, 2, "percentile")) {
      const double p = OptRangeField(L, 2, "percentile", 50, 0, 100, false, ctx);
      if (p != static_cast<int>(p)) throw Error(ctx + ": percentile = " + FormatExact(p) + " must be an integer");
      o.percentile = static_cast<int>(p);
    }
    o.posture = OptStringField(L, 2, "posture", o.posture, ctx);
    o.dominant = OptStringField(L, 2, "dominant", o.dominant, ctx);
    if (HasField(L, 2, "fixed_joints")) o.fixed_joints = StringList(L, 2, "fixed_joints", ctx);
    if (lua_getfield(L, 2, "joints") == LUA_TTABLE) {
      const int j = lua_gettop(L);
      // A list entry ({0.3}) names no coordinate: an error, never silently ignored.
      for (lua_pushnil(L); lua_next(L, j) != 0; lua_pop(L, 1)) {
        if (lua_type(L, -2) != LUA_TSTRING) {
          lua_pop(L, 2);
          throw Error(ctx + ": joints must be {coordinate = angle}, e.g. {elbow_r = 0.3}; an "
                            "entry without a coordinate name is not one");
        }
      }
      for (const std::string& c : Keys(L, j))
        o.joints[c] = OptNumberField(L, j, c.c_str(), 0, ctx + " joints");
    } else if (!lua_isnil(L, -1)) {
      throw Error(ctx + ": joints must be a table {coordinate = angle}");
    }
    lua_pop(L, 1);
    sim::HumanSpec spec;
    spec.name = OptStringField(L, 2, "name", spec.name, ctx);
    spec.model = human::BuildHuman(table, o);
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    if (HasField(L, 2, "position")) position = OptVectorField(L, 2, "position", 3, position, ctx);
    for (int k = 0; k < 3; ++k)
      CheckRange(position(k), -1000, 1000, false, ctx + " position[" + std::to_string(k + 1) + "] (m)");
    const double yaw = OptRangeField(L, 2, "yaw", 0, -10, 10, false, ctx + " yaw (rad)");
    spec.X_WH.translation() = position;
    spec.X_WH.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (const scene::IsoRegion& r : db.regions()) spec.regions[r.name] = r;
    for (const scene::IsoBodyArea& a : db.areas()) spec.areas[a.id] = a;
    const double kHuge = std::numeric_limits<double>::max();
    spec.dissipation = OptRangeField(L, 2, "dissipation", spec.dissipation, 0, kHuge, false, ctx);
    spec.friction = OptRangeField(L, 2, "friction", spec.friction, 0, kHuge, false, ctx);
    spec.overlap_tolerance =
        OptRangeField(L, 2, "overlap_tolerance", spec.overlap_tolerance, 0, 1, false, ctx);
    spec.mesh_dir = MeshDir();
    if (lua_getfield(L, 2, "rest") == LUA_TTABLE) {
      const int r = lua_gettop(L);
      const std::string rctx = ctx + " rest";
      CheckKeys(L, r, {"segment", "on", "joint"}, rctx);
      sim::RestRequest rest;
      for (const char* key : {"segment", "on"})
        if (!HasField(L, r, key))
          throw Error(rctx + ": '" + key + "' is required, e.g. rest = {segment = \"forearm_r\", on = \"table\"}");
      rest.segment = OptStringField(L, r, "segment", "", rctx);
      rest.on = OptStringField(L, r, "on", "", rctx);
      rest.joint = OptStringField(L, r, "joint", "", rctx);
      spec.rest = rest;
    } else if (!lua_isnil(L, -1)) {
      throw Error(ctx + ": rest must be a table {segment, on [, joint]}");
    }
    lua_pop(L, 1);
    sim->AddHuman(spec);
    NewUserdata<HumanRef>(L, kHumanType, HumanRef{sim, spec.name});
    return 1;
  });
}

void PushNames(lua_State* L, const std::vector<std::string>& names) {
  lua_createtable(L, static_cast<int>(names.size()), 0);
  for (size_t i = 0; i < names.size(); ++i) {
    lua_pushstring(L, names[i].c_str());
    lua_rawseti(L, -2, static_cast<int>(i) + 1);
  }
}

const sim::HumanSpec& Spec(const HumanRef& h) { return *h.sim->human(); }

int l_h_segments(lua_State* L) {
  return Guard(L, [L] {
    std::vector<std::string> names;
    for (const auto& s : Spec(CheckHuman(L)).model.segments) names.push_back(s.name);
    PushNames(L, names);
    return 1;
  });
}

int l_h_geometries(lua_State* L) {
  return Guard(L, [L] {
    std::vector<std::string> names;
    for (const auto& s : Spec(CheckHuman(L)).model.segments)
      for (const auto& g : s.geometries) names.push_back(g.name);
    PushNames(L, names);
    return 1;
  });
}

int l_h_joints(lua_State* L) {
  return Guard(L, [L] {
    PushNames(L, Spec(CheckHuman(L)).model.CoordinateNames());
    return 1;
  });
}

void PushPose(lua_State* L, const Eigen::Isometry3d& X) {
  lua_createtable(L, 0, 2);
  PushVector(L, X.translation());
  lua_setfield(L, -2, "xyz");
  Eigen::VectorXd r(9);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(3 * i + j) = X.linear()(i, j);
  PushVector(L, r);
  lua_setfield(L, -2, "rotation");
}

int l_h_segment_pose(lua_State* L) {
  return Guard(L, [L] {
    HumanRef& h = CheckHuman(L);
    const std::string name = luaL_checkstring(L, 2);
    const sim::HumanSpec& spec = Spec(h);
    if (spec.model.FindSegment(name) < 0) {
      PushPose(L, h.sim->HumanGeometryPose(name));  // a geometry name, or an error listing both
      return 1;
    }
    PushPose(L, h.sim->HumanSegmentPose(name));
    return 1;
  });
}

int l_h_joint_angle(lua_State* L) {
  return Guard(L, [L] {
    HumanRef& h = CheckHuman(L);
    lua_pushnumber(L, h.sim->HumanJointAngle(luaL_checkstring(L, 2)));
    return 1;
  });
}

int l_h_joint_rate(lua_State* L) {
  return Guard(L, [L] {
    HumanRef& h = CheckHuman(L);
    lua_pushnumber(L, h.sim->HumanJointRate(luaL_checkstring(L, 2)));
    return 1;
  });
}

int l_h_joint_reference(lua_State* L) {
  return Guard(L, [L] {
    HumanRef& h = CheckHuman(L);
    lua_pushnumber(L, h.sim->HumanJointReference(luaL_checkstring(L, 2)));
    return 1;
  });
}

int l_h_joint_angles(lua_State* L) {
  return Guard(L, [L] {
    HumanRef& h = CheckHuman(L);
    lua_newtable(L);
    for (const std::string& c : Spec(h).model.CoordinateNames()) {
      lua_pushnumber(L, h.sim->HumanJointAngle(c));
      lua_setfield(L, -2, c.c_str());
    }
    return 1;
  });
}

// human:set_joint_target(name, angle, duration)
int l_h_set_joint_target(lua_State* L) {
  return Guard(L, [L] {
    HumanRef& h = CheckHuman(L);
    const std::string name = luaL_checkstring(L, 2);
    const std::string what = "human:set_joint_target('" + name + "')";
    const double angle = CheckFiniteArg(L, 3, what + " angle");
    const double duration = CheckFiniteArg(L, 4, what + " duration");
    h.sim->AddHumanJointTarget(name, angle, duration);
    return 0;
  });
}

// human:joint_trajectory{ {joints = {name = angle, ...}, duration = s}, ... }: each waypoint
// moves its joints together, after the previous waypoint's moves.
int l_h_joint_trajectory(lua_State* L) {
  return Guard(L, [L] {
    HumanRef& h = CheckHuman(L);
    luaL_checktype(L, 2, LUA_TTABLE);
    const int n = static_cast<int>(lua_rawlen(L, 2));
    if (n == 0) throw Error("human:joint_trajectory: give a list of {joints = {...}, duration = s}");
    std::map<std::string, double> end_time;  // queued moves per coordinate, to keep waypoints in step
    double t = 0;
    for (int i = 1; i <= n; ++i) {
      const std::string ctx = "human:joint_trajectory[" + std::to_string(i) + "]";
      lua_rawgeti(L, 2, i);
      if (!lua_istable(L, -1)) throw Error(ctx + ": expected {joints = {...}, duration = s}");
      const int w = lua_gettop(L);
      CheckKeys(L, w, {"joints", "duration"}, ctx);
      const double duration = OptRangeField(L, w, "duration", 0, 0, 1e6, false, ctx);
      if (lua_getfield(L, w, "joints") != LUA_TTABLE) throw Error(ctx + ": joints must be a table");
      const int j = lua_gettop(L);
      for (const std::string& c : Keys(L, j)) {
        // A joint not in the previous waypoints holds still until this waypoint starts.
        if (end_time[c] < t) h.sim->AddHumanJointTarget(c, h.sim->HumanJointReference(c), t - end_time[c]);
        h.sim->AddHumanJointTarget(c, OptNumberField(L, j, c.c_str(), 0, ctx + " joints"), duration);
        end_time[c] = t + duration;
      }
      t += duration;
      lua_pop(L, 2);
    }
    return 0;
  });
}

// human:info() -> {sex, percentile, posture, dominant, stature, mass, lengths = {...},
//                 segment_masses = {...}}
int l_h_info(lua_State* L) {
  return Guard(L, [L] {
    const human::HumanModel& m = Spec(CheckHuman(L)).model;
    lua_newtable(L);
    SetStringField(L, "sex", m.sex);
    lua_pushinteger(L, m.percentile);
    lua_setfield(L, -2, "percentile");
    SetStringField(L, "posture", m.posture);
    SetStringField(L, "dominant", m.dominant);
    SetNumberField(L, "stature", m.stature);
    SetNumberField(L, "mass", m.body_mass);
    lua_newtable(L);
    for (const auto& [k, v] : m.lengths) SetNumberField(L, k.c_str(), v);
    lua_setfield(L, -2, "lengths");
    lua_newtable(L);
    for (const auto& s : m.segments) SetNumberField(L, s.name.c_str(), s.mass);
    lua_setfield(L, -2, "segment_masses");
    return 1;
  });
}

// human:placement() -> {position, moved, depth, touching, segment, on, joint, joints, posed} or nil
int l_h_placement(lua_State* L) {
  return Guard(L, [L] {
    const std::optional<sim::Placement>& p = Spec(CheckHuman(L)).placement;
    if (!p) {
      lua_pushnil(L);
      return 1;
    }
    lua_newtable(L);
    PushVector(L, p->position);
    lua_setfield(L, -2, "position");
    SetNumberField(L, "moved", p->moved);
    SetNumberField(L, "depth", p->depth);
    SetStringField(L, "touching", p->touching);
    SetStringField(L, "segment", p->request.segment);
    SetStringField(L, "on", p->request.on);
    if (!p->request.joint.empty()) SetStringField(L, "joint", p->request.joint);
    lua_newtable(L);
    for (const auto& [k, v] : p->joints) SetNumberField(L, k.c_str(), v);
    lua_setfield(L, -2, "joints");
    PushNames(L, p->posed);
    lua_setfield(L, -2, "posed");
    return 1;
  });
}

int l_h_name(lua_State* L) {
  return Guard(L, [L] {
    lua_pushstring(L, CheckHuman(L).name.c_str());
    return 1;
  });
}

int l_h_gc(lua_State* L) { return GcUserdata<HumanRef>(L, kHumanType); }

// The thesis' configuration item (Table 3.3) a segment stands for, by default.
std::vector<std::string> DefaultItems(const std::string& segment) {
  if (segment == "head") return {"m_head"};
  if (segment == "trunk") return {"m_abdominal_region", "m_above_legs"};
  if (segment.rfind("hand", 0) == 0) return {"m_hand"};
  if (segment.rfind("thigh", 0) == 0 || segment.rfind("shank", 0) == 0) return {"m_legs"};
  return {"m_above_legs"};  // upper arms and forearms: above the legs
}

// sim:zones_from_human(human, {segments = {...}, margin = m, items = {...}, database})
int l_zones_from_human(lua_State* L) {
  return Guard(L, [L] {
    SimPtr& sim = CheckSim(L, 1);
    HumanRef& h = CheckHuman(L, 2);
    if (lua_isnoneornil(L, 3)) {
      lua_settop(L, 2);
      lua_newtable(L);
    }
    luaL_checktype(L, 3, LUA_TTABLE);
    const std::string ctx = "sim:zones_from_human";
    CheckKeys(L, 3, {"segments", "margin", "items", "database"}, ctx);
    if (h.sim.get() != sim.get()) throw Error(ctx + ": the human belongs to another simulation");
    const sim::HumanSpec& spec = Spec(h);
    std::vector<std::string> segments;
    if (HasField(L, 3, "segments")) {
      segments = StringList(L, 3, "segments", ctx);
    } else {
      for (const auto& s : spec.model.segments) segments.push_back(s.name);
    }
    std::vector<std::string> items;
    if (HasField(L, 3, "items")) items = StringList(L, 3, "items", ctx);
    const double margin = OptRangeField(L, 3, "margin", 0.05, 0, 10, false, ctx + " margin (m)");
    const scene::BodyPartDatabase db = LoadBodyPartDatabase(
        L, ResolvePath(L, OptStringField(L, 3, "database", kDefaultDatabase, ctx)));
    // The segments where they are now (the start pose before the run).
    std::vector<std::string> names;
    for (const std::string& segment : segments) {
      const int i = spec.model.FindSegment(segment);
      if (i < 0) {
        std::string known;
        for (const auto& s : spec.model.segments) known += (known.empty() ? "" : ", ") + s.name;
        throw Error(ctx + ": no segment named '" + segment + "' (valid: " + known + ")");
      }
      const Eigen::Isometry3d X_WS = sim->HumanSegmentPose(segment);
      Eigen::AlignedBox3d box;  // in the segment frame
      for (const human::SegmentGeometry& g : spec.model.segments[i].geometries) {
        const Eigen::AlignedBox3d b = human::GeometryBounds(g);
        for (int c = 0; c < 8; ++c)
          box.extend(g.X_SG * b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
      }
      scene::Zone zone;
      zone.name = h.name + "." + segment;
      zone.X_WZ = X_WS;
      zone.X_WZ.translation() = X_WS * box.center();
      zone.size = box.sizes() + Eigen::Vector3d::Constant(2 * margin);
      zone.items = items.empty() ? DefaultItems(segment) : items;
      sim->AddZone(zone, db);
      names.push_back(zone.name);
    }
    PushNames(L, names);
    return 1;
  });
}

}  // namespace

void RegisterHuman(lua_State* L) {
  static const luaL_Reg methods[] = {{"segments", l_h_segments},
                                     {"geometries", l_h_geometries},
                                     {"joints", l_h_joints},
                                     {"segment_pose", l_h_segment_pose},
                                     {"joint_angle", l_h_joint_angle},
                                     {"joint_rate", l_h_joint_rate},
                                     {"joint_reference", l_h_joint_reference},
                                     {"joint_angles", l_h_joint_angles},
                                     {"set_joint_target", l_h_set_joint_target},
                                     {"joint_trajectory", l_h_joint_trajectory},
                                     {"info", l_h_info},
                                     {"placement", l_h_placement},
                                     {"name", l_h_name},
                                     {nullptr, nullptr}};
  luaL_newmetatable(L, kHumanType);
  luaL_newlib(L, methods);
  lua_setfield(L, -2, "__index");
  lua_pushcfunction(L, l_h_gc);
  lua_setfield(L, -2, "__gc");
  lua_pop(L, 1);
  luaL_getmetatable(L, kSimType);
  lua_getfield(L, -1, "__index");
  static const luaL_Reg sim_methods[] = {{"human", l_human},
                                         {"zones_from_human", l_zones_from_human},
                                         {nullptr, nullptr}};
  luaL_setfuncs(L, sim_methods, 0);
  lua_pop(L, 2);
}

}  // namespace clampsim::lua
