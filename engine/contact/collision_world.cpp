#include "contact/collision_world.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <set>

#include <ode/ode.h>

#include "clamp/obb_distance.h"
#include "common/error.h"
#include "common/format.h"
#include "contact/shape_mesh.h"
#include "geometry/mesh.h"

namespace clampsim::contact {
namespace {

// ODE stops at this many points and does not return the deepest first: a fine mesh pressed
// into a plane has hundreds below it, and a small cap would report a shallow depth.
constexpr int kMaxPointsPerPair = 1024;

void InitOde() {
  // ODE's global state is initialised once per process and kept (dCloseODE at exit would race
  // with worlds destroyed by static destructors).
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
}

void ToOdeRotation(const Eigen::Matrix3d& R, dMatrix3 out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[4 * r + c] = R(r, c);
    out[4 * r + 3] = 0;
  }
}

// Area of the convex hull of points projected on the plane normal to n (Andrew's monotone
// chain in 2-D), in caller-owned scratch buffers so that no call allocates once they have grown.
double HullArea(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& n,
                std::vector<Eigen::Vector2d>* scratch_p, std::vector<Eigen::Vector2d>* scratch_h) {
  if (points.size() < 3) return 0;
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  std::vector<Eigen::Vector2d>& p = *scratch_p;
  p.clear();
  for (const auto& x : points) p.emplace_back(x.dot(u), x.dot(v));
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d>& hull = *scratch_h;
  hull.resize(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
    hull[k++] = p[i - 1];
  }
  double area = 0;
  for (size_t i = 0; i + 1 < k; ++i)
    area += hull[i].x() * hull[i + 1].y() - hull[i + 1].x() * hull[i].y();
  return std::abs(area) / 2;
}

// The farthest point of a shape from its frame's origin (planes are never moved: 0).
double BoundingRadius(const Shape& shape, const geometry::TriangleMesh* mesh) {
  const Eigen::Vector3d& s = shape.size;
  switch (shape.type) {
    case ShapeType::kBox: return 0.5 * s.norm();
    case ShapeType::kSphere: return s.x();
    case ShapeType::kCapsule: return s.x() + 0.5 * s.y();
    case ShapeType::kCylinder: return std::hypot(s.x(), 0.5 * s.y());
    case ShapeType::kPlane: return 0;
    case ShapeType::kMesh: {
      double r = 0;
      for (const auto& v : mesh->vertices) r = std::max(r, v.norm());
      return r;
    }
  }
  return 0;
}

// A box in the geom's frame that holds the shape (planes have none): half extents `half` about
// `centre`. Grown by kShapeBoxGrowth so that round-off in ODE's colliders can never put a point
// of the shape outside it.
constexpr double kShapeBoxGrowth = 1e-6;  // m
struct LocalBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  bool bounded = false;
  // Spheres, capsules and cylinders also lie within `radius` of the segment from -axis_half to
  // +axis_half along the frame's z (a cylinder in the capsule of its own radius and length).
  bool round = false;
  double axis_half = 0, radius = 0;
};
LocalBox ShapeBox(const Shape& shape, const geometry::TriangleMesh* mesh) {
  constexpr double kGrow = kShapeBoxGrowth;
  const Eigen::Vector3d& s = shape.size;
  LocalBox b;
  b.bounded = true;
  switch (shape.type) {
    case ShapeType::kBox: b.half = s / 2; break;
    case ShapeType::kSphere:
      b.half.setConstant(s.x());
      b.round = true;
      b.radius = s.x() + kGrow;
      break;
    case ShapeType::kCapsule:
    case ShapeType::kCylinder:
      b.half << s.x(), s.x(), s.y() / 2 + (shape.type == ShapeType::kCapsule ? s.x() : 0);
      b.round = true;
      b.axis_half = s.y() / 2;
      b.radius = s.x() + kGrow;
      break;
    case ShapeType::kPlane: b.bounded = false; return b;
    case ShapeType::kMesh: {
      Eigen::AlignedBox3d box;
      for (const auto& v : mesh->vertices) box.extend(v);
      b.centre = box.center();
      b.half = box.sizes() / 2;
      break;
    }
  }
  b.half.array() += kGrow;
  return b;
}

// The distance between the segments p0 + s d0 and p1 + t d1, s, t in [-1, 1] (half-length
// vectors d). Clamped closest points: the unconstrained minimum of each parameter given the
// other, clamped, twice, which is exact for segments (Ericson, Real-Time Collision Detection,
// 5.1.9, solved here in the symmetric form).
double SegmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& d0,
                       const Eigen::Vector3d& p1, const Eigen::Vector3d& d1) {
  const Eigen::Vector3d r = p0 - p1;
  const double a = d0.squaredNorm(), e = d1.squaredNorm(), b = d0.dot(d1);
  const double c = d0.dot(r), f = d1.dot(r);
  auto clamp1 = [](double x) { return std::clamp(x, -1.0, 1.0); };
  double s = 0, t = 0;
  if (a <= 0 && e <= 0) return r.norm();
  if (a <= 0) {
    t = clamp1(f / e);
  } else if (e <= 0) {
    s = clamp1(-c / a);
  } else {
    const double denom = a * e - b * b;  // >= 0; 0 for parallel segments
    s = denom > 0 ? clamp1((b * f - c * e) / denom) : 0.0;
    t = (b * s + f) / e;
    if (t < -1 || t > 1) {
      t = clamp1(t);
      s = clamp1((b * t - c) / a);
    }
  }
  return (r + s * d0 - t * d1).norm();
}

bool BoxesOverlap(const double* a, const double* b) {
  return a[0] <= b[1] && b[0] <= a[1] && a[2] <= b[3] && b[2] <= a[3] && a[4] <= b[5] &&
         b[4] <= a[5];
}

// ODE 0.16 without libccd has no collider for these class pairs (dCollide returns no points).
bool NeedsMeshProxy(int class1, int class2) {
  auto round = [](int c) { return c == dCylinderClass || c == dCapsuleClass; };
  return round(class1) && round(class2) && (class1 == dCylinderClass || class2 == dCylinderClass);
}

}  // namespace

Shape Shape::Box(double lx, double ly, double lz, double edge_radius) {
  Shape s;
  s.type = ShapeType::kBox;
  s.size << lx, ly, lz;
  s.edge_radius = edge_radius;
  return s;
}
Shape Shape::Sphere(double r) {
  Shape s;
  s.type = ShapeType::kSphere;
  s.size << r, 0, 0;
  return s;
}
Shape Shape::Capsule(double r, double length) {
  Shape s;
  s.type = ShapeType::kCapsule;
  s.size << r, length, 0;
  return s;
}
Shape Shape::Cylinder(double r, double length, double edge_radius) {
  Shape s;
  s.type = ShapeType::kCylinder;
  s.size << r, length, 0;
  s.edge_radius = edge_radius;
  return s;
}
Shape Shape::Plane() {
  Shape s;
  s.type = ShapeType::kPlane;
  return s;
}
Shape Shape::Mesh(const std::string& path, double shell_thickness) {
  Shape s;
  s.type = ShapeType::kMesh;
  s.mesh_path = path;
  s.shell_thickness = shell_thickness;
  return s;
}

struct CollisionWorld::Impl {
  std::map<int, dSpaceID> spaces;  // one ODE space per group
  struct Geom {
    dGeomID id;
    int group;
    bool placeable;
    int compound;           // -1: on its own
    dGeomID proxy;          // capsules and cylinders: a triangle mesh of the same shape, in no space
    // The broad phase (see SetBroadPhaseMargin): the farthest point of the shape from the geom
    // origin, the pose set last and whether ODE has it yet, the pose the candidates were
    // found at, and the ODE box at that pose grown by the margin.
    double radius = 0;
    Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
    bool posed = true;
    Eigen::Isometry3d X_ref = Eigen::Isometry3d::Identity();
    std::array<double, 6> box_ref{};
    LocalBox box{};  // the shape's box in its own frame (the narrow phase's last cull)
    Eigen::Vector3d box_half = Eigen::Vector3d::Zero();  // kBox: half sides
    double edge_radius = 0;  // kBox, kCylinder: rounded at this radius (Shape::edge_radius)
    double mesh_curvature_radius = INFINITY;  // kMesh: geometry::SmallestCurvatureRadius
    // A rounded box's ODE geoms (in the group's space, `id` then in none: it only gives the
    // ODE box), each at X_GP in the geom's frame.
    std::vector<std::pair<dGeomID, Eigen::Isometry3d>> parts = {};
  };
  std::vector<Geom> geoms;
  double margin = kDefaultBroadPhaseMargin;
  // Candidates of the broad phase per (group a, group b), valid while every geom stays within
  // half the margin of its X_ref; cleared when one leaves it (or a geom is added).
  bool candidates_valid = false;
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> candidates;
  CollisionWorld::Stats stats;
  // One ODE point of a pair, with the keys its patch is merged by (compound, or -1 - geom id).
  struct RawPoint {
    int key_a, key_b, geom_a, geom_b, order;
    dContactGeom c;
  };
  // Scratch of Collide, kept so that the per-evaluation path does not allocate.
  std::vector<dContactGeom> points = std::vector<dContactGeom>(kMaxPointsPerPair);
  std::vector<RawPoint> raw;
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector2d> hull_points, hull;
  // ODE keeps pointers into the mesh arrays: they live as long as the world.
  struct MeshData {
    std::vector<double> vertices;
    std::vector<dTriIndex> indices;
    dTriMeshDataID data = nullptr;
  };
  // Builds ODE's mesh data for a mesh in the geom's frame.
  dTriMeshDataID AddMeshData(const geometry::TriangleMesh& mesh) {
    auto data = std::make_unique<MeshData>();
    for (const auto& v : mesh.vertices) data->vertices.insert(data->vertices.end(), {v.x(), v.y(), v.z()});
    for (const auto& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) data->indices.push_back(static_cast<dTriIndex>(t(k)));
    data->data = dGeomTriMeshDataCreate();
    dGeomTriMeshDataBuildDouble(data->data, data->vertices.data(), 3 * sizeof(double),
                                static_cast<int>(mesh.vertices.size()), data->indices.data(),
                                static_cast<int>(data->indices.size()), 3 * sizeof(dTriIndex));
    meshes.push_back(std::move(data));
    return meshes.back()->data;
  }
  std::vector<std::unique_ptr<MeshData>> meshes;
  std::set<std::pair<int, int>> excluded;
  dGeomID ray = nullptr;  // CastRay's, in no space

  // Hands geom id's last pose to ODE, if it has not got it yet.
  void PushPose(int id) {
    Geom& g = geoms[id];
    if (g.posed || !g.placeable) return;
    SetOdePose(g.id, g.X_WG);
    for (const auto& [part, X_GP] : g.parts) SetOdePose(part, g.X_WG * X_GP);
    g.posed = true;
    ++stats.poses_handed;
  }
  static void SetOdePose(dGeomID id, const Eigen::Isometry3d& X_WG) {
    const Eigen::Vector3d p = X_WG.translation();
    dGeomSetPosition(id, p.x(), p.y(), p.z());
    dMatrix3 R;
    ToOdeRotation(X_WG.linear(), R);
    dGeomSetRotation(id, R);
  }

  // A rounded box (half sides h, edge radius r) as ODE geoms in `space`: the three slabs of
  // the box shrunk by r on two axes (one left out where it has no thickness), and a capsule of
  // radius r along each of the shrunk box's twelve edges (none along an axis where the shrunk
  // box has no length).
  static std::vector<std::pair<dGeomID, Eigen::Isometry3d>> RoundedBoxParts(
      dSpaceID space, const Eigen::Vector3d& h, double r) {
    std::vector<std::pair<dGeomID, Eigen::Isometry3d>> parts;
    const Eigen::Vector3d inner = h - Eigen::Vector3d::Constant(r);
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Vector3d slab = inner;
      slab[axis] = h[axis];
      if (slab.minCoeff() <= 1e-9) continue;
      parts.push_back({dCreateBox(space, 2 * slab.x(), 2 * slab.y(), 2 * slab.z()),
                       Eigen::Isometry3d::Identity()});
    }
    for (int axis = 0; axis < 3; ++axis) {
      // An edge of no length is a corner the other edges' caps already hold (and ODE's
      // capsule colliders assert on a capsule of length 0 against a parallel face).
      if (inner[axis] <= 1e-9) continue;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      // The capsule's z along `axis`: columns (e_u, e_v, e_axis) form a rotation.
      Eigen::Matrix3d R;
      R.col(0) = Eigen::Vector3d::Unit(u);
      R.col(1) = Eigen::Vector3d::Unit(v);
      R.col(2) = Eigen::Vector3d::Unit(axis);
      for (const double su : {-1.0, 1.0}) {
        for (const double sv : {-1.0, 1.0}) {
          Eigen::Isometry3d X_GP = Eigen::Isometry3d::Identity();
          X_GP.linear() = R;
          X_GP.translation() = su * inner[u] * Eigen::Vector3d::Unit(u) +
                               sv * inner[v] * Eigen::Vector3d::Unit(v);
          parts.push_back({dCreateCapsule(space, r, 2 * inner[axis]), X_GP});
        }
      }
    }
    return parts;
  }

  // Every geom at its current pose becomes the reference; its ODE box grows by the margin.
  void Rebase() {
    for (size_t id = 0; id < geoms.size(); ++id) {
      Geom& g = geoms[id];
      PushPose(static_cast<int>(id));
      g.X_ref = g.X_WG;
      dGeomGetAABB(g.id, g.box_ref.data());
      for (int k = 0; k < 6; ++k) g.box_ref[k] += (k % 2 ? 1 : -1) * margin;
    }
    candidates.clear();
    candidates_valid = true;
    ++stats.broad_phase_builds;
  }

  // The pairs of two groups whose grown reference boxes overlap, not excluded, by (a, b).
  const std::vector<std::pair<int, int>>& Candidates(int group_a, int group_b) {
    if (!candidates_valid) Rebase();
    auto [it, inserted] = candidates.try_emplace({group_a, group_b});
    if (!inserted) return it->second;
    for (size_t a = 0; a < geoms.size(); ++a) {
      if (geoms[a].group != group_a) continue;
      for (size_t b = 0; b < geoms.size(); ++b) {
        if (geoms[b].group != group_b) continue;
        const int ia = static_cast<int>(a), ib = static_cast<int>(b);
        if (!excluded.empty() && excluded.count({std::min(ia, ib), std::max(ia, ib)})) continue;
        if (BoxesOverlap(geoms[a].box_ref.data(), geoms[b].box_ref.data()))
          it->second.emplace_back(ia, ib);
      }
    }
    return it->second;
  }

  // Whether the two geoms' shape boxes, at the poses last set, overlap (the separating-axis
  // test of the clamp module; touching counts as overlapping). ODE's axis-aligned boxes of a
  // capsule or a mesh at an angle are far larger than the shape: most pairs whose ODE boxes
  // overlap are separated here, which costs a fraction of ODE's capsule-box, cylinder-box or
  // mesh colliders. The boxes hold the shapes, so a pair culled cannot touch.
  bool ShapeBoxesOverlap(int ia, int ib) const {
    const Geom& a = geoms[ia];
    const Geom& b = geoms[ib];
    if (!a.box.bounded || !b.box.bounded) return true;
    if (a.box.round && b.box.round) {
      // Two round shapes: their axis segments' distance against the radii (the capsule or
      // cylinder against a capsule or cylinder costs ODE a mesh collider).
      const double d = SegmentDistance(a.X_WG.translation(), a.box.axis_half * a.X_WG.linear().col(2),
                                       b.X_WG.translation(), b.box.axis_half * b.X_WG.linear().col(2));
      if (d > a.box.radius + b.box.radius) return false;
    }
    clamp::Obb box_a, box_b;
    box_a.R_WB = a.X_WG.linear();
    box_a.p_WBo = a.X_WG * a.box.centre;
    box_a.half = a.box.half;
    box_b.R_WB = b.X_WG.linear();
    box_b.p_WBo = b.X_WG * b.box.centre;
    box_b.half = b.box.half;
    return clamp::CalcObbOverlap(box_a, box_b);
  }

  // Every ODE geom of a against every one of b (a rounded box has several).
  void CollidePairParts(int ia, int ib) {
    const Geom& a = geoms[ia];
    const Geom& b = geoms[ib];
    if (a.parts.empty() && b.parts.empty()) return CollidePair(a.id, b.id, ia, ib);
    auto each = [](const Geom& g, auto&& fn) {
      if (g.parts.empty()) return fn(g.id);
      for (const auto& part : g.parts) fn(part.first);
    };
    each(a, [&](dGeomID oa) { each(b, [&](dGeomID ob) { CollidePair(oa, ob, ia, ib); }); });
  }

  // ODE's points of one pair, o1 of group a (the normal points from b into a).
  void CollidePair(dGeomID o1, dGeomID o2, int id1, int id2) {
    if (NeedsMeshProxy(dGeomGetClass(o1), dGeomGetClass(o2))) {
      // Replace one side by its mesh at the same pose; trimesh-capsule and trimesh-cylinder
      // are native, and o1 stays first so the normal keeps its sense.
      dGeomID& side = geoms[id1].proxy ? o1 : o2;
      const dGeomID proxy = geoms[side == o1 ? id1 : id2].proxy;
      const dReal* p = dGeomGetPosition(side);
      dGeomSetPosition(proxy, p[0], p[1], p[2]);
      dGeomSetRotation(proxy, dGeomGetRotation(side));
      side = proxy;
    }
    ++stats.narrow_phase_pairs;
    const int n = dCollide(o1, o2, kMaxPointsPerPair, points.data(), sizeof(dContactGeom));
    const int key_a = geoms[id1].compound >= 0 ? geoms[id1].compound : -1 - id1;
    const int key_b = geoms[id2].compound >= 0 ? geoms[id2].compound : -1 - id2;
    for (int i = 0; i < n; ++i) raw.push_back({key_a, key_b, id1, id2, i, points[i]});
  }

  dSpaceID Space(int group) {
    auto it = spaces.find(group);
    if (it != spaces.end()) return it->second;
    const dSpaceID space = dSimpleSpaceCreate(nullptr);
    spaces[group] = space;
    return space;
  }
};

CollisionWorld::CollisionWorld() : impl_(std::make_unique<Impl>()) { InitOde(); }

CollisionWorld::~CollisionWorld() {
  for (auto& [group, space] : impl_->spaces) dSpaceDestroy(space);  // destroys its geoms
  for (auto& g : impl_->geoms)
    if (g.proxy) dGeomDestroy(g.proxy);
  for (auto& mesh : impl_->meshes) dGeomTriMeshDataDestroy(mesh->data);
  if (impl_->ray) dGeomDestroy(impl_->ray);
  for (auto& g : impl_->geoms)  // a rounded box's own geom is in no space
    if (!g.parts.empty()) dGeomDestroy(g.id);
}

int CollisionWorld::Add(const Shape& shape, int group, const Eigen::Isometry3d& X_WG,
                        int compound) {
  const dSpaceID space = impl_->Space(group);
  const Eigen::Vector3d& s = shape.size;
  auto require = [&](bool ok, const char* what) {
    if (!ok) {
      throw Error(std::string("collision shape: ") + what + " (size " + FormatExact(s.x()) +
                  ", " + FormatExact(s.y()) + ", " + FormatExact(s.z()) + ")");
    }
  };
  dGeomID geom = nullptr;
  bool placeable = true;
  geometry::TriangleMesh mesh;
  switch (shape.type) {
    case ShapeType::kBox:
      require(s.minCoeff() > 0 && s.allFinite(), "a box needs three positive side lengths");
      require(std::isfinite(shape.edge_radius) && shape.edge_radius >= 0 &&
                  shape.edge_radius <= 0.5 * s.minCoeff(),
              "a box's edge radius must lie in [0, half its smallest side]");
      // A rounded box's own ODE geom is in no space: its parts collide.
      geom = dCreateBox(shape.edge_radius > 0 ? nullptr : space, s.x(), s.y(), s.z());
      break;
    case ShapeType::kSphere:
      require(s.x() > 0 && std::isfinite(s.x()), "a sphere needs a positive radius");
      geom = dCreateSphere(space, s.x());
      break;
    case ShapeType::kCapsule:
      require(s.x() > 0 && s.y() >= 0 && s.allFinite(),
              "a capsule needs a positive radius and a length >= 0");
      geom = dCreateCapsule(space, s.x(), s.y());
      break;
    case ShapeType::kCylinder:
      require(s.x() > 0 && s.y() > 0 && s.allFinite(),
              "a cylinder needs a positive radius and length");
      require(std::isfinite(shape.edge_radius) && shape.edge_radius >= 0 &&
                  shape.edge_radius <= std::min(s.x(), 0.5 * s.y()),
              "a cylinder's edge radius must lie in [0, min(radius, half its length)]");
      geom = dCreateCylinder(space, s.x(), s.y());
      break;
    case ShapeType::kPlane: {
      const Eigen::Vector3d n = X_WG.linear().col(2);
      geom = dCreatePlane(space, n.x(), n.y(), n.z(), n.dot(X_WG.translation()));
      placeable = false;
      break;
    }
    case ShapeType::kMesh: {
      mesh = MakeShapeMesh(shape);
      if (mesh.triangles.empty())
        throw Error("mesh '" + shape.mesh_path + "' has no faces");
      geom = dCreateTriMesh(space, impl_->AddMeshData(mesh), nullptr, nullptr, nullptr);
      break;
    }
  }
  dGeomID proxy = nullptr;
  LocalBox box = ShapeBox(shape, &mesh);
  if (shape.type == ShapeType::kCapsule || shape.type == ShapeType::kCylinder) {
    // 48 sides: the chord error is 0.2% of the radius, well below the depths that matter.
    const geometry::TriangleMesh proxy_mesh = MakeShapeMesh(shape, 48);
    proxy = dCreateTriMesh(nullptr, impl_->AddMeshData(proxy_mesh), nullptr, nullptr, nullptr);
    for (const auto& v : proxy_mesh.vertices)  // the proxy stands in for the shape: hold it too
      box.half = box.half.cwiseMax(v.cwiseAbs() + Eigen::Vector3d::Constant(kShapeBoxGrowth));
  }
  const int id = static_cast<int>(impl_->geoms.size());
  // The geom's data pointer holds its id, so collision callbacks map back without a search.
  dGeomSetData(geom, reinterpret_cast<void*>(static_cast<intptr_t>(id)));
  if (proxy) dGeomSetData(proxy, reinterpret_cast<void*>(static_cast<intptr_t>(id)));
  Impl::Geom g{geom, group, placeable, compound, proxy};
  g.radius = BoundingRadius(shape, &mesh);
  g.box = box;
  if (shape.type == ShapeType::kMesh) g.mesh_curvature_radius = geometry::SmallestCurvatureRadius(mesh);
  if (shape.type == ShapeType::kCylinder) g.edge_radius = shape.edge_radius;
  if (shape.type == ShapeType::kBox) {
    g.box_half = shape.size / 2;
    g.edge_radius = shape.edge_radius;
    if (g.edge_radius > 0) g.parts = Impl::RoundedBoxParts(space, g.box_half, g.edge_radius);
    for (const auto& part : g.parts)
      dGeomSetData(part.first, reinterpret_cast<void*>(static_cast<intptr_t>(id)));
  }
  impl_->geoms.push_back(g);
  impl_->candidates_valid = false;
  if (placeable) {
    SetPose(id, X_WG);
    impl_->PushPose(id);
  }
  return id;
}

void CollisionWorld::SetPose(int geom, const Eigen::Isometry3d& X_WG) {
  Impl::Geom& g = impl_->geoms.at(geom);
  if (!g.placeable) throw Error("collision world: a plane cannot be moved");
  g.X_WG = X_WG;
  g.posed = false;
  if (impl_->margin == 0) {
    impl_->PushPose(geom);
    return;
  }
  // Every point of the shape (within `radius` of the origin) moved by at most |dp| +
  // ||R - R_ref||_F radius since the candidates were found (||.||_2 <= ||.||_F). Beyond half
  // the margin a pair left out could be closer than the margin: find them again.
  if (impl_->candidates_valid) {
    const double moved = (X_WG.translation() - g.X_ref.translation()).norm() +
                         (X_WG.linear() - g.X_ref.linear()).norm() * g.radius;
    if (!(moved <= 0.5 * impl_->margin)) impl_->candidates_valid = false;
  }
}

void CollisionWorld::SetBroadPhaseMargin(double margin) {
  if (!(margin >= 0) || !std::isfinite(margin))
    throw Error("collision world: broad_phase_margin must be a finite number >= 0 m (got " +
                std::to_string(margin) + ")");
  for (int id = 0; id < num_geoms(); ++id) impl_->PushPose(id);
  impl_->margin = margin;
  impl_->candidates_valid = false;
}

double CollisionWorld::broad_phase_margin() const { return impl_->margin; }
CollisionWorld::Stats CollisionWorld::stats() const { return impl_->stats; }

int CollisionWorld::num_geoms() const { return static_cast<int>(impl_->geoms.size()); }
int CollisionWorld::group(int geom) const { return impl_->geoms.at(geom).group; }

void CollisionWorld::ExcludePair(int geom_a, int geom_b) {
  impl_->excluded.insert({std::min(geom_a, geom_b), std::max(geom_a, geom_b)});
  impl_->candidates.clear();
}

namespace {

// Rays in a shape's own frame, from o along the unit d, up to `length`: the first t >= 0 where
// the ray enters the shape (the ray starts outside it), NaN when it does not. Analytic, where
// ODE's ray colliders assert on degenerate cases (a ray along a capsule's axis).
constexpr double kNoHit = std::numeric_limits<double>::quiet_NaN();

double Nearest(double a, double b) {  // the smaller of two hits, NaN for none
  if (std::isnan(a)) return b;
  if (std::isnan(b)) return a;
  return std::min(a, b);
}

double RayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& half,
              double length) {
  double t_in = 0, t_out = length;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-300) {
      if (std::abs(o[i]) > half[i]) return kNoHit;
      continue;
    }
    double t0 = (-half[i] - o[i]) / d[i], t1 = (half[i] - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
    if (t_in > t_out) return kNoHit;
  }
  return t_in;
}

double RaySphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c,
                 double r, double length) {
  const Eigen::Vector3d m = o - c;
  const double b = m.dot(d), cc = m.squaredNorm() - r * r;
  const double disc = b * b - cc;
  if (disc < 0) return kNoHit;
  const double t = -b - std::sqrt(disc);
  return t >= 0 && t <= length ? t : (cc <= 0 ? 0.0 : kNoHit);
}

// The side of a cylinder of radius r about the z axis, |z| <= half_z.
double RayCylinderSide(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r,
                       double half_z, double length) {
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a < 1e-300) return kNoHit;
  const double b = o.x() * d.x() + o.y() * d.y(), c = o.x() * o.x() + o.y() * o.y() - r * r;
  const double disc = b * b - a * c;
  if (disc < 0) return kNoHit;
  const double t = (-b - std::sqrt(disc)) / a;
  if (t < 0 || t > length || std::abs(o.z() + t * d.z()) > half_z) return kNoHit;
  return t;
}

double RayCapsule(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double half_z,
                  double length) {
  double t = RayCylinderSide(o, d, r, half_z, length);
  t = Nearest(t, RaySphere(o, d, Eigen::Vector3d(0, 0, half_z), r, length));
  return Nearest(t, RaySphere(o, d, Eigen::Vector3d(0, 0, -half_z), r, length));
}

double RayCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double half_z,
                   double length) {
  double t = RayCylinderSide(o, d, r, half_z, length);
  if (std::abs(d.z()) > 1e-300) {
    for (const double z : {-half_z, half_z}) {
      const double t_cap = (z - o.z()) / d.z();
      if (t_cap < 0 || t_cap > length) continue;
      const Eigen::Vector3d p = o + t_cap * d;
      if (p.x() * p.x() + p.y() * p.y() <= r * r) t = Nearest(t, t_cap);
    }
  }
  return t;
}

}  // namespace

bool CollisionWorld::is_mesh(int geom) const {
  return dGeomGetClass(impl_->geoms.at(geom).id) == dTriMeshClass;
}

bool CollisionWorld::is_sharp_box(int geom) const {
  const Impl::Geom& g = impl_->geoms.at(geom);
  return dGeomGetClass(g.id) == dBoxClass && g.edge_radius == 0;
}

double CollisionWorld::curvature_radius(int geom) const {
  const Impl::Geom& g = impl_->geoms.at(geom);
  switch (dGeomGetClass(g.id)) {
    case dSphereClass: return dGeomSphereGetRadius(g.id);
    case dCapsuleClass:
    case dCylinderClass: return g.edge_radius > 0 ? g.edge_radius : g.box.radius - kShapeBoxGrowth;
    case dBoxClass: return g.edge_radius > 0 ? g.edge_radius : INFINITY;
    case dTriMeshClass: return g.mesh_curvature_radius;
    default: return INFINITY;
  }
}

namespace {

// The signed distance of p (the shape's frame) from a cylinder of radius r and half length h
// whose rims are rounded by e.
double RoundedCylinderDistance(const Eigen::Vector3d& p, double r, double h, double e) {
  const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - (r - e), std::abs(p.z()) - (h - e));
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - e;
}

// A ray on a cylinder with rounded rims, given t_flat, where it meets the flat cylinder around
// them: the same point on a face's flat part or the side's straight part; else on through the
// rim's corner by sphere tracing the distance (steps of the distance to the rounded surface
// never pass it), to 1e-10 m.
double RayRoundedRim(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double h,
                     double e, double t_flat, double length) {
  if (std::isnan(t_flat)) return t_flat;
  const Eigen::Vector3d p = o + t_flat * d;
  if (std::hypot(p.x(), p.y()) <= r - e + 1e-12 || std::abs(p.z()) <= h - e + 1e-12) return t_flat;
  double t = t_flat;
  for (int i = 0; i < 200 && t <= length; ++i) {
    const double s = RoundedCylinderDistance(o + t * d, r, h, e);
    if (s < 1e-10) return t;
    t += s;
    // Out of the flat cylinder: the ray passed the corner without meeting the rim (both
    // shapes are convex, so it does not come back).
    const Eigen::Vector3d q = o + t * d;
    if (std::hypot(q.x(), q.y()) > r + 1e-9 || std::abs(q.z()) > h + 1e-9) return kNoHit;
  }
  return kNoHit;
}

}  // namespace

double CollisionWorld::CastRay(int geom, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                               double length) const {
  Impl& im = *impl_;
  const Impl::Geom& g = im.geoms.at(geom);
  const int cls = dGeomGetClass(g.id);
  if (cls != dTriMeshClass) {
    if (!g.placeable) {  // a plane: z < 0 of its frame, normal n, offset n.p
      dVector4 plane;
      dGeomPlaneGetParams(g.id, plane);
      const Eigen::Vector3d n(plane[0], plane[1], plane[2]);
      const double above = n.dot(origin) - plane[3], rate = n.dot(dir);
      if (above <= 0) return 0;
      if (rate >= 0) return kNoHit;
      const double t = -above / rate;
      return t <= length ? t : kNoHit;
    }
    const Eigen::Isometry3d X_GW = g.X_WG.inverse();
    const Eigen::Vector3d o = X_GW * origin, d = X_GW.linear() * dir;
    switch (cls) {
      case dSphereClass: return RaySphere(o, d, Eigen::Vector3d::Zero(), dGeomSphereGetRadius(g.id), length);
      case dCapsuleClass: {
        dReal r, l;
        dGeomCapsuleGetParams(g.id, &r, &l);
        return RayCapsule(o, d, r, l / 2, length);
      }
      case dCylinderClass: {
        dReal r, l;
        dGeomCylinderGetParams(g.id, &r, &l);
        const double t = RayCylinder(o, d, r, l / 2, length);
        return g.edge_radius > 0 ? RayRoundedRim(o, d, r, l / 2, g.edge_radius, t, length) : t;
      }
      case dBoxClass: {
        const double t_box = RayBox(o, d, g.box_half, length);
        if (g.edge_radius <= 0 || std::isnan(t_box)) return t_box;  // inside the sharp box
        // A rounded box meets the ray where the sharp box does if that point lies on a face's
        // flat part (within the shrunk box on the other two axes).
        const Eigen::Vector3d p = o + t_box * d;
        const Eigen::Vector3d q = p.cwiseAbs() - (g.box_half.array() - g.edge_radius).matrix();
        if ((q.array() <= 0).count() >= 2) return t_box;
        // Else its nearest part (slabs and edge capsules, as ODE has them).
        double t = kNoHit;
        for (const auto& [part, X_GP] : g.parts) {
          // Rigid X_GP: its inverse is (R^T, -R^T p).
          const Eigen::Matrix3d R_PG = X_GP.linear().transpose();
          const Eigen::Vector3d o_P = R_PG * (o - X_GP.translation()), d_P = R_PG * d;
          if (dGeomGetClass(part) == dBoxClass) {
            dVector3 side;
            dGeomBoxGetLengths(part, side);
            t = Nearest(t, RayBox(o_P, d_P, Eigen::Vector3d(side[0], side[1], side[2]) / 2, length));
          } else {
            dReal r, l;
            dGeomCapsuleGetParams(part, &r, &l);
            t = Nearest(t, RayCapsule(o_P, d_P, r, l / 2, length));
          }
        }
        return t;
      }
      default: break;
    }
  }
  // A mesh: ODE's ray collider (OPCODE's tree).
  im.PushPose(geom);
  if (!im.ray) {
    im.ray = dCreateRay(nullptr, 1);
    // The nearest hit on a mesh, not the first triangle found, and front and back faces alike
    // (a ray from outside meets a front face first anyway).
    dGeomRaySetFirstContact(im.ray, 0);
    dGeomRaySetBackfaceCull(im.ray, 0);
    dGeomRaySetClosestHit(im.ray, 1);
  }
  dGeomRaySetLength(im.ray, length);
  dGeomRaySet(im.ray, origin.x(), origin.y(), origin.z(), dir.x(), dir.y(), dir.z());
  dContactGeom hit;
  if (dCollide(im.ray, g.id, 1, &hit, sizeof(dContactGeom)) < 1) return kNoHit;
  return hit.depth;
}

double CollisionWorld::Overlap(int geom_a, int geom_b, const Eigen::Vector3d& n_W,
                               const Eigen::Vector3d& p_W) const {
  // Rays start outside both geoms: beyond every point of either from p_W (a plane's surface is
  // at p_W within the depth, and the normal points out of it when it is b, into it when a).
  double far = 1e-3;
  for (const int id : {geom_a, geom_b}) {
    const Impl::Geom& g = impl_->geoms.at(id);
    if (g.placeable) far = std::max(far, (p_W - g.X_WG.translation()).norm() + g.radius);
  }
  const double t_a = CastRay(geom_a, p_W - far * n_W, n_W, 2 * far);
  const double t_b = CastRay(geom_b, p_W + far * n_W, -n_W, 2 * far);
  return 2 * far - t_a - t_b;  // b's top at far - t_b, a's bottom at t_a - far
}

double CollisionWorld::PairReach(int geom_a, int geom_b) const {
  double reach = std::numeric_limits<double>::infinity();
  for (const int id : {geom_a, geom_b}) {
    const Impl::Geom& g = impl_->geoms.at(id);
    if (g.placeable) reach = std::min(reach, 2 * g.radius);
  }
  return std::isfinite(reach) ? reach : 1.0;  // two planes never touch
}

std::vector<ContactPatch> CollisionWorld::Collide(int group_a, int group_b) const {
  std::vector<ContactPatch> patches;
  Collide(group_a, group_b, &patches);
  return patches;
}

void CollisionWorld::Collide(int group_a, int group_b, std::vector<ContactPatch>* out) const {
  auto a = impl_->spaces.find(group_a), b = impl_->spaces.find(group_b);
  if (a == impl_->spaces.end() || b == impl_->spaces.end()) return;
  Impl& im = *impl_;
  im.raw.clear();
  if (im.margin > 0) {
    // The broad phase: only pairs whose grown reference boxes overlap can touch; ODE gets the
    // poses of their geoms, and a pair reaches the narrow phase when its boxes overlap now, as
    // in ODE's spaces.
    for (const auto& [ia, ib] : im.Candidates(group_a, group_b)) {
      im.PushPose(ia);
      im.PushPose(ib);
      dReal box_a[6], box_b[6];
      dGeomGetAABB(im.geoms[ia].id, box_a);
      dGeomGetAABB(im.geoms[ib].id, box_b);
      if (!BoxesOverlap(box_a, box_b)) continue;
      if (!im.ShapeBoxesOverlap(ia, ib)) {
        ++im.stats.shape_box_culls;
        continue;
      }
      im.CollidePairParts(ia, ib);
    }
  } else {
    struct Context {
      Impl* impl;
      int group_a;
    } context{&im, group_a};
    auto callback = [](void* data, dGeomID o1, dGeomID o2) {
      auto* c = static_cast<Context*>(data);
      Impl& w = *c->impl;
      int id1 = static_cast<int>(reinterpret_cast<intptr_t>(dGeomGetData(o1)));
      int id2 = static_cast<int>(reinterpret_cast<intptr_t>(dGeomGetData(o2)));
      if (!w.excluded.empty() && w.excluded.count({std::min(id1, id2), std::max(id1, id2)})) return;
      // Order the pair as (group a, group b) so the normal points from b into a.
      if (w.geoms[id1].group != c->group_a) {
        std::swap(o1, o2);
        std::swap(id1, id2);
      }
      w.CollidePair(o1, o2, id1, id2);
    };
    dSpaceCollide2(reinterpret_cast<dGeomID>(a->second), reinterpret_cast<dGeomID>(b->second),
                   &context, callback);
  }
  // dSpaceCollide2 visits pairs in an order that depends on the spaces' internals: sort the
  // points so that patches, and the forces summed from them, are deterministic.
  std::sort(im.raw.begin(), im.raw.end(), [](const Impl::RawPoint& x, const Impl::RawPoint& y) {
    if (x.key_a != y.key_a) return x.key_a < y.key_a;
    if (x.key_b != y.key_b) return x.key_b < y.key_b;
    if (x.geom_a != y.geom_a) return x.geom_a < y.geom_a;
    if (x.geom_b != y.geom_b) return x.geom_b < y.geom_b;
    return x.order < y.order;
  });
  const size_t first_patch = out->size();
  for (size_t begin = 0; begin < im.raw.size();) {
    size_t end = begin;
    while (end < im.raw.size() && im.raw[end].key_a == im.raw[begin].key_a &&
           im.raw[end].key_b == im.raw[begin].key_b)
      ++end;
    ContactPatch patch;
    patch.num_points = static_cast<int>(end - begin);
    Eigen::Vector3d normal_sum = Eigen::Vector3d::Zero(), point_sum = Eigen::Vector3d::Zero();
    double weight_sum = 0;
    im.positions.clear();
    for (size_t i = begin; i < end; ++i) {
      const dContactGeom& p = im.raw[i].c;
      const Eigen::Vector3d pos(p.pos[0], p.pos[1], p.pos[2]);
      const Eigen::Vector3d nrm(p.normal[0], p.normal[1], p.normal[2]);
      im.positions.push_back(pos);
      const double w = std::max(p.depth, 1e-12);
      normal_sum += w * nrm;
      point_sum += w * pos;
      weight_sum += w;
      if (p.depth > patch.depth || i == begin) {
        patch.depth = p.depth;
        patch.geom_a = im.raw[i].geom_a;
        patch.geom_b = im.raw[i].geom_b;
      }
    }
    // The depth-weighted centroid: a point entering or leaving the patch does so at zero depth,
    // so the point (and the force's moment) moves continuously, where the deepest point would
    // jump from one end of a line contact to the other as it tilts through level.
    patch.p_WC = point_sum / weight_sum;
    // ODE's normal points into o1 (moving o1 along it separates the pair): from b into a.
    patch.n_W = normal_sum.norm() > 0 ? normal_sum.normalized() : Eigen::Vector3d::UnitZ();
    patch.area = HullArea(im.positions, patch.n_W, &im.hull_points, &im.hull);
    if (patch.depth > 0) out->push_back(patch);
    begin = end;
  }
  std::sort(out->begin() + static_cast<std::ptrdiff_t>(first_patch), out->end(),
            [](const ContactPatch& x, const ContactPatch& y) {
              return x.geom_a < y.geom_a || (x.geom_a == y.geom_a && x.geom_b < y.geom_b);
            });
}

}  // namespace clampsim::contact
