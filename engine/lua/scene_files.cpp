#include "lua/scene_files.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common/format.h"
#include "contact/shape_mesh.h"
#include "geometry/mesh.h"
#include "lua/bindings.h"
#include "lua/data_chunk.h"
#include "lua/lua_util.h"

namespace clampsim::lua {
namespace {

// The largest coordinate or shape size a scene may hold, m: far beyond a robot cell, and small
// enough that the collision world keeps its precision.
constexpr double kMaxExtent = 1000;

// A shape dimension: finite, > 0, at most kMaxExtent.
double Size(double v, const std::string& what) {
  CheckRange(v, 0, kMaxExtent, true, what + " (m)");
  return v;
}

}  // namespace

// {xyz = {x, y, z}, rpy = {roll, pitch, yaw}} (fixed-axis X-Y-Z, as URDF) on top of the stack.
Eigen::Isometry3d ReadPose(lua_State* L, int index, const std::string& ctx) {
  CheckKeys(L, index, {"xyz", "rpy"}, ctx);
  const Eigen::Vector3d xyz = OptVectorField(L, index, "xyz", 3, Eigen::Vector3d::Zero(), ctx);
  const Eigen::Vector3d rpy = OptVectorField(L, index, "rpy", 3, Eigen::Vector3d::Zero(), ctx);
  for (int k = 0; k < 3; ++k)  // ToVector checked finiteness; a scene spans metres, not more
    CheckRange(xyz(k), -kMaxExtent, kMaxExtent, false, ctx + ": xyz[" + std::to_string(k + 1) + "] (m)");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = xyz;
  X.linear() = RotationFromRpy(rpy);
  return X;
}

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

contact::Material ReadMaterial(lua_State* L, int index, const std::string& ctx,
                               std::vector<std::string> keys,
                               const contact::Material& defaults) {
  contact::Material m = defaults;
  keys.insert(keys.end(), {"stiffness", "exponent", "dissipation", "friction"});
  CheckKeys(L, index, keys, ctx);
  m.stiffness = OptNumberField(L, index, "stiffness", m.stiffness, ctx);
  m.exponent = OptNumberField(L, index, "exponent", m.exponent, ctx);
  m.dissipation = OptNumberField(L, index, "dissipation", m.dissipation, ctx);
  m.friction = OptNumberField(L, index, "friction", m.friction, ctx);
  m.Validate(ctx);
  return m;
}

contact::Shape ReadShape(lua_State* L, int index, const std::string& where) {
  index = lua_absindex(L, index);
  contact::Shape shape;
  int shapes = 0;
  if (HasField(L, index, "box")) {
    const Eigen::Vector3d v = OptVectorField(L, index, "box", 3, Eigen::Vector3d::Zero(), where);
    shape = contact::Shape::Box(Size(v.x(), where + ": box[1]"), Size(v.y(), where + ": box[2]"),
                                Size(v.z(), where + ": box[3]"));
    ++shapes;
  }
  if (HasField(L, index, "sphere")) {
    shape = contact::Shape::Sphere(Size(OptNumberField(L, index, "sphere", 0, where), where + ": sphere"));
    ++shapes;
  }
  if (HasField(L, index, "cylinder")) {
    const Eigen::VectorXd v = OptVectorField(L, index, "cylinder", 2, Eigen::Vector2d::Zero(), where);
    shape = contact::Shape::Cylinder(Size(v(0), where + ": cylinder radius"),
                                     Size(v(1), where + ": cylinder length"));
    ++shapes;
  }
  if (HasField(L, index, "capsule")) {
    const Eigen::VectorXd v = OptVectorField(L, index, "capsule", 2, Eigen::Vector2d::Zero(), where);
    shape = contact::Shape::Capsule(Size(v(0), where + ": capsule radius"),
                                    Size(v(1), where + ": capsule length"));
    ++shapes;
  }
  if (OptBoolField(L, index, "plane", false, where)) {
    shape = contact::Shape::Plane();
    ++shapes;
  }
  if (HasField(L, index, "mesh")) {
    const std::string path = ResolvePath(L, OptStringField(L, index, "mesh", "", where));
    // Checked here so the error names the script line that gave the file.
    if (!std::filesystem::exists(path)) throw Error("mesh file '" + path + "' not found");
    const double thickness =
        HasField(L, index, "thin_shell")
            ? OptRangeField(L, index, "thin_shell", 0, 0, 1, true, where + ": thin_shell (m)")
            : 0.0;
    shape = contact::Shape::Mesh(path, thickness);
    // Contact needs a solid: ODE's depths and the monitor's inside tests assume a watertight
    // surface. An open one is refused, unless given a thickness as a shell.
    const geometry::MeshCheck check = geometry::CheckMesh(contact::MakeShapeMesh(shape));
    if (!check.closed()) {
      throw Error(where + ": mesh '" + path + "'" +
                  (thickness > 0 ? " thickened to a " + FormatExact(thickness) + " m shell" : "") +
                  " is not a closed solid: " + std::to_string(check.boundary_edges) +
                  " open edges, " + std::to_string(check.nonmanifold_edges) +
                  " non-manifold edges, " + std::to_string(check.inconsistent_edges) +
                  " flipped edges, " + std::to_string(check.degenerate_triangles) +
                  " degenerate triangles; repair it" +
                  (thickness > 0 ? "" : ", or give thin_shell = THICKNESS (m) to use it as a shell"));
    }
    ++shapes;
  }
  if (shapes != 1)
    throw Error(where + ": give exactly one of box, sphere, cylinder, capsule, plane, mesh");
  return shape;
}

// One environment part table (see README: sim:environment).
contact::EnvironmentPart ReadPart(lua_State* L, int index, const std::string& ctx) {
  index = lua_absindex(L, index);
  if (!lua_istable(L, index)) throw Error(ctx + ": each part must be a table");
  CheckKeys(L, index,
            {"name", "box", "sphere", "cylinder", "capsule", "plane", "mesh", "thin_shell", "pose", "material"},
            ctx);
  contact::EnvironmentPart part;
  part.name = OptStringField(L, index, "name", "", ctx);
  if (part.name.empty()) throw Error(ctx + ": a part needs a name");
  const std::string where = ctx + " part '" + part.name + "'";
  part.shape = ReadShape(L, index, where);
  if (lua_getfield(L, index, "pose") == LUA_TTABLE) part.X_WP = ReadPose(L, -1, where + " pose");
  lua_pop(L, 1);
  if (lua_getfield(L, index, "material") == LUA_TTABLE)
    part.material = ReadMaterial(L, -1, where + " material");
  lua_pop(L, 1);
  return part;
}


int RunDataFile(lua_State* L, const std::string& path, const std::string& what,
                const std::string& expected) {
  RunDataChunk(L, path, what);
  const int t = lua_gettop(L);
  if (!lua_istable(L, t)) throw Error(path + ": must return a table " + expected);
  return t;
}

scene::BodyPartDatabase LoadBodyPartDatabase(lua_State* L, const std::string& path) {
  const int t = RunDataFile(L, path, "body-part database", "{regions, items}");
  CheckKeys(L, t, {"regions", "items", "areas", "source"}, path);
  std::vector<scene::IsoRegion> regions;
  std::vector<scene::BodyPartItem> items;
  if (lua_getfield(L, t, "regions") != LUA_TTABLE) throw Error(path + ": 'regions' must be a list");
  for (int i = 1; i <= static_cast<int>(lua_rawlen(L, -1)); ++i) {
    lua_rawgeti(L, -1, i);
    const std::string where = path + ": regions[" + std::to_string(i) + "]";
    CheckKeys(L, -1, {"name", "F_qs", "k_eff", "m_eff", "source"}, where);
    scene::IsoRegion r;
    r.name = OptStringField(L, -1, "name", "", where);
    const double kHuge = std::numeric_limits<double>::max();
    r.F_qs = OptRangeField(L, -1, "F_qs", 0, 0, kHuge, true, where);
    r.k_eff = OptRangeField(L, -1, "k_eff", 0, 0, kHuge, true, where);
    r.m_eff = OptRangeField(L, -1, "m_eff", 0, 0, kHuge, true, where);
    r.source = OptStringField(L, -1, "source", "", where);
    regions.push_back(r);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  if (lua_getfield(L, t, "items") != LUA_TTABLE) throw Error(path + ": 'items' must be a list");
  for (int i = 1; i <= static_cast<int>(lua_rawlen(L, -1)); ++i) {
    lua_rawgeti(L, -1, i);
    const std::string where = path + ": items[" + std::to_string(i) + "]";
    CheckKeys(L, -1,
              {"name", "size_min", "size_max", "f_max", "region", "source", "box", "sphere",
               "cylinder", "capsule", "mesh", "thin_shell", "area", "face_areas"},
              where);
    scene::BodyPartItem item;
    item.name = OptStringField(L, -1, "name", "", where);
    const double kHuge = std::numeric_limits<double>::max();
    item.size_min = OptRangeField(L, -1, "size_min", 0, 0, kHuge, false, where);
    item.size_max = OptRangeField(L, -1, "size_max", 0, 0, kHuge, false, where);
    item.f_max = OptRangeField(L, -1, "f_max", 0, 0, kHuge, false, where);
    item.region = OptStringField(L, -1, "region", "", where);
    item.source = OptStringField(L, -1, "source", "", where);
    item.shape = ReadShape(L, -1, where + " '" + item.name + "'");
    item.area = OptStringField(L, -1, "area", "", where);
    if (lua_getfield(L, -1, "face_areas") == LUA_TTABLE) {
      const std::vector<std::string> faces = {"+x", "-x", "+y", "-y", "+z", "-z"};
      CheckKeys(L, -1, faces, where + " face_areas");
      for (const std::string& face : faces)  // in a fixed order, not the table's
        if (HasField(L, -1, face.c_str()))
          item.face_areas.emplace_back(face, OptStringField(L, -1, face.c_str(), "", where + " face_areas"));
    } else if (!lua_isnil(L, -1)) {
      throw Error(where + ": face_areas must be a table {[\"+z\"] = area id, ...}");
    }
    lua_pop(L, 1);
    items.push_back(item);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  std::vector<scene::IsoBodyArea> areas;
  const int type = lua_getfield(L, t, "areas");
  if (type != LUA_TNIL && type != LUA_TTABLE) throw Error(path + ": 'areas' must be a list");
  for (int i = 1; type == LUA_TTABLE && i <= static_cast<int>(lua_rawlen(L, -1)); ++i) {
    lua_rawgeti(L, -1, i);
    const std::string where = path + ": areas[" + std::to_string(i) + "]";
    if (!lua_istable(L, -1)) throw Error(where + " must be a table");
    CheckKeys(L, -1,
              {"id", "number", "name", "region", "p_qs", "p_transient", "dominant_side_specific",
               "k_eff", "source", "table_a2", "note"},
              where);
    scene::IsoBodyArea a;
    a.id = OptStringField(L, -1, "id", "", where);
    const double kHuge = std::numeric_limits<double>::max();
    a.table_a2 = OptBoolField(L, -1, "table_a2", true, where);
    // An area of Table A.2 has its number; one outside the table (table_a2 = false) none.
    if (!a.table_a2 && HasField(L, -1, "number"))
      throw Error(where + ": an area not in Table A.2 (table_a2 = false) has no number");
    const double number = a.table_a2 ? OptRangeField(L, -1, "number", 0, 1, 29, false, where) : 0;
    if (number != std::floor(number)) throw Error(where + ": number must be an integer 1..29");
    a.number = static_cast<int>(number);
    a.note = OptStringField(L, -1, "note", "", where);
    a.name = OptStringField(L, -1, "name", "", where);
    a.region = OptStringField(L, -1, "region", "", where);
    a.p_qs = OptRangeField(L, -1, "p_qs", 0, 0, kHuge, true, where);
    a.p_transient = OptRangeField(L, -1, "p_transient", 0, 0, kHuge, false, where);
    a.dominant_side_specific = OptBoolField(L, -1, "dominant_side_specific", false, where);
    a.k_eff = OptRangeField(L, -1, "k_eff", 0, 0, kHuge, true, where);  // absent: the region's
    a.source = OptStringField(L, -1, "source", "", where);
    areas.push_back(a);
    lua_pop(L, 1);
  }
  lua_pop(L, 2);
  return scene::BodyPartDatabase(path, regions, items, areas);
}

}  // namespace clampsim::lua
