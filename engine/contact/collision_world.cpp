#include "contact/collision_world.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <set>

#include <ode/ode.h>

#include "common/error.h"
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

// ODE 0.16 without libccd has no collider for these class pairs (dCollide returns no points).
bool NeedsMeshProxy(int class1, int class2) {
  auto round = [](int c) { return c == dCylinderClass || c == dCapsuleClass; };
  return round(class1) && round(class2) && (class1 == dCylinderClass || class2 == dCylinderClass);
}

}  // namespace

Shape Shape::Box(double lx, double ly, double lz) {
  Shape s;
  s.type = ShapeType::kBox;
  s.size << lx, ly, lz;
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
Shape Shape::Cylinder(double r, double length) {
  Shape s;
  s.type = ShapeType::kCylinder;
  s.size << r, length, 0;
  return s;
}
Shape Shape::Plane() {
  Shape s;
  s.type = ShapeType::kPlane;
  return s;
}
Shape Shape::Mesh(const std::string& path) {
  Shape s;
  s.type = ShapeType::kMesh;
  s.mesh_path = path;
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
  };
  std::vector<Geom> geoms;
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
}

int CollisionWorld::Add(const Shape& shape, int group, const Eigen::Isometry3d& X_WG,
                        int compound) {
  const dSpaceID space = impl_->Space(group);
  const Eigen::Vector3d& s = shape.size;
  auto require = [&](bool ok, const char* what) {
    if (!ok) {
      throw Error(std::string("collision shape: ") + what + " (size " + std::to_string(s.x()) +
                  ", " + std::to_string(s.y()) + ", " + std::to_string(s.z()) + ")");
    }
  };
  dGeomID geom = nullptr;
  bool placeable = true;
  switch (shape.type) {
    case ShapeType::kBox:
      require(s.minCoeff() > 0 && s.allFinite(), "a box needs three positive side lengths");
      geom = dCreateBox(space, s.x(), s.y(), s.z());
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
      geom = dCreateCylinder(space, s.x(), s.y());
      break;
    case ShapeType::kPlane: {
      const Eigen::Vector3d n = X_WG.linear().col(2);
      geom = dCreatePlane(space, n.x(), n.y(), n.z(), n.dot(X_WG.translation()));
      placeable = false;
      break;
    }
    case ShapeType::kMesh: {
      const geometry::TriangleMesh mesh = geometry::LoadMesh(shape.mesh_path);
      if (mesh.triangles.empty())
        throw Error("mesh '" + shape.mesh_path + "' has no faces");
      geom = dCreateTriMesh(space, impl_->AddMeshData(mesh), nullptr, nullptr, nullptr);
      break;
    }
  }
  dGeomID proxy = nullptr;
  if (shape.type == ShapeType::kCapsule || shape.type == ShapeType::kCylinder) {
    // 48 sides: the chord error is 0.2% of the radius, well below the depths that matter.
    proxy = dCreateTriMesh(nullptr, impl_->AddMeshData(MakeShapeMesh(shape, 48)), nullptr,
                           nullptr, nullptr);
  }
  const int id = static_cast<int>(impl_->geoms.size());
  // The geom's data pointer holds its id, so collision callbacks map back without a search.
  dGeomSetData(geom, reinterpret_cast<void*>(static_cast<intptr_t>(id)));
  if (proxy) dGeomSetData(proxy, reinterpret_cast<void*>(static_cast<intptr_t>(id)));
  impl_->geoms.push_back({geom, group, placeable, compound, proxy});
  if (placeable) SetPose(id, X_WG);
  return id;
}

void CollisionWorld::SetPose(int geom, const Eigen::Isometry3d& X_WG) {
  const Impl::Geom& g = impl_->geoms.at(geom);
  if (!g.placeable) throw Error("collision world: a plane cannot be moved");
  const Eigen::Vector3d p = X_WG.translation();
  dGeomSetPosition(g.id, p.x(), p.y(), p.z());
  dMatrix3 R;
  ToOdeRotation(X_WG.linear(), R);
  dGeomSetRotation(g.id, R);
}

int CollisionWorld::num_geoms() const { return static_cast<int>(impl_->geoms.size()); }
int CollisionWorld::group(int geom) const { return impl_->geoms.at(geom).group; }

void CollisionWorld::ExcludePair(int geom_a, int geom_b) {
  impl_->excluded.insert({std::min(geom_a, geom_b), std::max(geom_a, geom_b)});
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
    if (NeedsMeshProxy(dGeomGetClass(o1), dGeomGetClass(o2))) {
      // Replace one side by its mesh at the same pose; trimesh-capsule and trimesh-cylinder
      // are native, and o1 stays first so the normal keeps its sense.
      dGeomID& side = w.geoms[id1].proxy ? o1 : o2;
      const dGeomID proxy = w.geoms[side == o1 ? id1 : id2].proxy;
      const dReal* p = dGeomGetPosition(side);
      dGeomSetPosition(proxy, p[0], p[1], p[2]);
      dGeomSetRotation(proxy, dGeomGetRotation(side));
      side = proxy;
    }
    const int n = dCollide(o1, o2, kMaxPointsPerPair, w.points.data(), sizeof(dContactGeom));
    const int key_a = w.geoms[id1].compound >= 0 ? w.geoms[id1].compound : -1 - id1;
    const int key_b = w.geoms[id2].compound >= 0 ? w.geoms[id2].compound : -1 - id2;
    for (int i = 0; i < n; ++i) w.raw.push_back({key_a, key_b, id1, id2, i, w.points[i]});
  };
  dSpaceCollide2(reinterpret_cast<dGeomID>(a->second), reinterpret_cast<dGeomID>(b->second),
                 &context, callback);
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
