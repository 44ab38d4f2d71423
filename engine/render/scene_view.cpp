#include "render/scene_view.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>

#include "common/error.h"
#include "contact/shape_mesh.h"
#include "sim/simulation.h"

namespace clampsim::render {
namespace {

namespace fs = std::filesystem;

using geometry::MakeBox;
using geometry::TriangleMesh;
using MeshPtr = std::shared_ptr<const TriangleMesh>;

const Eigen::Vector4d kRobotColour(0.92, 0.92, 0.90, 1);
const Eigen::Vector4d kGhostColour(0.20, 0.75, 0.30, 0.35);
const Eigen::Vector4d kEnvironmentColour(0.72, 0.68, 0.60, 1);
const Eigen::Vector4d kFloorColour(0.55, 0.57, 0.60, 1);
const Eigen::Vector4d kSkinColour(0.93, 0.72, 0.58, 1);  // body parts and the human
const Eigen::Vector4d kZoneColour(0.25, 0.45, 0.95, 0.22);
const Eigen::Vector4d kContactColour(0.90, 0.10, 0.10, 1);
const Eigen::Vector4d kClampColour(0.95, 0.45, 0.05, 0.8);

MeshPtr ShapeMesh(const contact::Shape& s) {
  if (s.type == contact::ShapeType::kMesh) return CachedMesh(s.mesh_path);
  // Planes: a thin 4 m square slab just below the plane's surface (z < 0 of its frame).
  return std::make_shared<TriangleMesh>(contact::MakeShapeMesh(s, 32, 4.0));
}

MeshPtr CollisionMesh(const robot::CollisionShapeDescription& c) {
  using Kind = robot::CollisionShapeDescription::Kind;
  switch (c.kind) {
    case Kind::kMesh: return CachedMesh(c.mesh_path);
    case Kind::kBox: return ShapeMesh(contact::Shape::Box(c.size.x(), c.size.y(), c.size.z()));
    case Kind::kSphere: return ShapeMesh(contact::Shape::Sphere(c.size.x()));
    case Kind::kCylinder: return ShapeMesh(contact::Shape::Cylinder(c.size.x(), c.size.y()));
  }
  throw Error("render: unknown collision shape");
}

}  // namespace

Overlays Overlays::FromNames(const std::vector<std::string>& names) {
  Overlays o;
  for (const std::string& n : names) {
    if (n == "zones") {
      o.zones = true;
    } else if (n == "contacts") {
      o.contacts = true;
    } else if (n == "target") {
      o.target = true;
    } else if (n == "label") {
      o.label = true;
    } else if (n == "clamp") {
      o.clamp = true;
    } else {
      std::string known;
      for (const std::string& k : Names()) known += (known.empty() ? "" : ", ") + k;
      throw Error("overlays: unknown overlay '" + n + "' (known: " + known + ")");
    }
  }
  return o;
}

std::vector<std::string> Overlays::Names() {
  return {"zones", "contacts", "target", "label", "clamp"};
}

MeshPtr CachedMesh(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, MeshPtr> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(path);
  if (it != cache.end()) return it->second;
  MeshPtr m = std::make_shared<TriangleMesh>(geometry::LoadMesh(path));
  cache.emplace(path, m);
  return m;
}

MeshPtr BoxMesh(const Eigen::Vector3d& size) { return std::make_shared<TriangleMesh>(MakeBox(size)); }

TriangleMesh ArrowMesh(double length, double r) {
  const double head = std::min(length * 0.35, 6 * r);
  const Eigen::Vector3d z(0, 0, 1);
  TriangleMesh m;
  if (length - head > 0)
    m = geometry::MakeRoundedCylinder(Eigen::Vector3d::Zero(), z * (length - head), r, 0, 16, 1);
  // The head: a cone from a ring of radius 2.5 r to the tip.
  const int n = 16, base = static_cast<int>(m.vertices.size());
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    m.vertices.emplace_back(2.5 * r * std::cos(a), 2.5 * r * std::sin(a), length - head);
  }
  m.vertices.emplace_back(0, 0, length);
  m.vertices.emplace_back(0, 0, length - head);
  for (int i = 0; i < n; ++i) {
    const int a = base + i, b = base + (i + 1) % n;
    m.triangles.emplace_back(a, b, base + n);
    m.triangles.emplace_back(b, a, base + n + 1);
  }
  return m;
}

void AddRobot(const sim::Simulation& sim, const Eigen::VectorXd& q, const Eigen::Vector4d& rgba,
              SceneView* view, bool focus_end_effector) {
  const robot::RobotDescription& desc = sim.model().description();
  const int n = static_cast<int>(desc.links.size());
  for (int l = 0; l < n; ++l) {
    const robot::LinkDescription& link = desc.links[l];
    const Eigen::Isometry3d X_WL = sim.model().CalcLinkPose(l, q);
    const bool focus = focus_end_effector && l >= n - 2;
    if (!link.mesh_paths.empty()) {
      for (size_t k = 0; k < link.mesh_paths.size(); ++k) {
        DrawItem d{CachedMesh(link.mesh_paths[k]), X_WL * link.X_LM[k], rgba};
        d.focus = focus;
        d.owner = link.name;
        view->items.push_back(d);
      }
    } else {
      for (const auto& c : link.collisions) {
        DrawItem d{CollisionMesh(c), X_WL * c.X_LG, rgba};
        d.focus = focus;
        d.owner = link.name;
        view->items.push_back(d);
      }
    }
  }
}

std::vector<std::string> BodyPartNames(const sim::Simulation& sim) {
  std::vector<std::string> names;
  for (const sim::BodyPartSpec& b : sim.body_parts()) names.push_back(b.name);
  if (const sim::HumanSpec* h = sim.human())
    for (const human::Segment& seg : h->model.segments)
      for (const human::SegmentGeometry& g : seg.geometries) names.push_back(g.name);
  return names;
}

double ContactForceOn(const std::vector<contact::PairReport>& contacts, const std::string& name) {
  if (name.empty()) {
    double f = 0;
    for (const contact::PairReport& c : contacts) f += c.f_C_W.norm();
    return f;
  }
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (const contact::PairReport& c : contacts)
    if (c.part == name) f += c.f_C_W;
  return f.norm();
}

SceneFrame CaptureFrame(sim::Simulation& sim, const Overlays& overlays,
                        const std::vector<contact::PairReport>* contacts) {
  SceneFrame frame;
  frame.t = sim.time();
  if (sim.has_robot()) frame.q = sim.q();
  for (const sim::BodyPartSpec& b : sim.body_parts())
    frame.p_WP.push_back(sim.BodyPartPosition(b.name));
  if (const sim::HumanSpec* h = sim.human())
    for (const human::Segment& seg : h->model.segments)
      frame.X_WS.push_back(sim.HumanSegmentPose(seg.name));
  frame.contacts = contacts ? *contacts : sim.Contacts();
  if (overlays.clamp && sim.clamp_monitor() != nullptr) {
    const sim::ClampMonitor& m = *sim.clamp_monitor();
    for (int l = 0; l < static_cast<int>(m.links().size()); ++l) {
      clamp::Obb a, b;
      if (m.DangerousBoxes(l, &a, &b)) frame.danger_boxes.emplace_back(a, b);
    }
  }
  if (overlays.target && sim.has_robot() && sim.controller() != nullptr) {
    const Eigen::VectorXd q_d = sim.controller()->target(sim.time());
    if (q_d.size() == sim.model().num_dofs()) frame.q_d = q_d;
  }
  return frame;
}

SceneView BuildSceneView(sim::Simulation& sim, const Overlays& overlays) {
  return BuildSceneView(sim, CaptureFrame(sim, overlays), overlays);
}

SceneView BuildSceneView(const sim::Simulation& sim, const SceneFrame& frame,
                         const Overlays& overlays) {
  SceneView view;
  if (sim.has_robot() && frame.q.size() > 0) AddRobot(sim, frame.q, kRobotColour, &view, true);
  for (const contact::EnvironmentPart& p : sim.environment()) {
    const bool plane = p.shape.type == contact::ShapeType::kPlane;
    DrawItem item{ShapeMesh(p.shape), p.X_WP, plane ? kFloorColour : kEnvironmentColour};
    item.unbounded = plane;
    item.owner = p.name;
    view.items.push_back(item);
  }
  for (size_t i = 0; i < sim.body_parts().size(); ++i) {
    const sim::BodyPartSpec& b = sim.body_parts()[i];
    Eigen::Isometry3d X_WP = b.X_WP;  // sprung parts translate only
    if (i < frame.p_WP.size()) X_WP.translation() = frame.p_WP[i];
    DrawItem d{ShapeMesh(b.item.shape), X_WP, kSkinColour};
    d.focus = true;
    d.owner = b.name;
    view.items.push_back(d);
  }
  if (const sim::HumanSpec* h = sim.human()) {
    // Every segment geometry at its segment's pose (the rest pose in a frame without them).
    const std::vector<human::Segment>& segments = h->model.segments;
    const std::vector<Eigen::Isometry3d> rest =
        frame.X_WS.size() == segments.size() ? std::vector<Eigen::Isometry3d>()
                                             : human::RestPoses(h->model);
    for (size_t i = 0; i < segments.size(); ++i) {
      const Eigen::Isometry3d X_WS = rest.empty() ? frame.X_WS[i] : h->X_WH * rest[i];
      for (const human::SegmentGeometry& g : segments[i].geometries) {
        // Generated meshes (head, trunk) hold their surface in the model, not in a file.
        MeshPtr mesh = g.shape.type == contact::ShapeType::kMesh
                           ? std::make_shared<TriangleMesh>(g.mesh)
                           : ShapeMesh(g.shape);
        DrawItem d{std::move(mesh), X_WS * g.X_SG, kSkinColour};
        d.focus = true;
        d.owner = g.name;
        view.items.push_back(d);
      }
    }
  }
  if (overlays.zones) {
    for (const scene::Zone& z : sim.zones())
      view.items.push_back({BoxMesh(z.size), z.X_WZ, kZoneColour});
  }
  for (const auto& [a, b] : frame.danger_boxes) {
    for (const clamp::Obb& box : {a, b}) {
      Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
      X_WB.linear() = box.R_WB;
      X_WB.translation() = box.p_WBo;
      // A leaf can be flat (on a face): at least 2 mm thick so that it shows.
      DrawItem d{BoxMesh((2 * box.half).cwiseMax(2e-3)), X_WB, kClampColour};
      d.on_top = true;
      view.items.push_back(d);
    }
  }
  if (frame.q_d.size() > 0 && sim.has_robot()) {
    const size_t first = view.items.size();
    AddRobot(sim, frame.q_d, kGhostColour, &view);
    for (size_t i = first; i < view.items.size(); ++i) view.items[i].owner.clear();  // hides nothing
  }
  for (const contact::PairReport& c : frame.contacts)
    view.contacts.push_back({c.p_WC, c.link, c.part, c.normal_force, c.area});
  // Contact points are framed by the "auto" camera even when not drawn.
  static const MeshPtr dot = std::make_shared<TriangleMesh>(geometry::MakeCapsule(
      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.008, 16, 4));
  for (const contact::PairReport& c : frame.contacts) {
    DrawItem d{dot, Eigen::Isometry3d(Eigen::Translation3d(c.p_WC)), kContactColour};
    d.on_top = true;  // a point on the surface between two solids: shown through them
    d.focus = true;
    if (!overlays.contacts) d.rgba(3) = 0;  // framed, not drawn
    view.items.push_back(d);
  }
  if (overlays.contacts) {
    // Arrows fit what the auto camera frames: the largest at most half its radius.
    const double radius = FocusRadius(view);
    double f_max = 0;
    for (const contact::PairReport& c : frame.contacts) f_max = std::max(f_max, c.f_C_W.norm());
    const double scale = overlays.arrow_scale > 0
                             ? overlays.arrow_scale
                             : (f_max > 0 ? std::min(2e-3, 0.5 * radius / f_max) : 2e-3);
    const double r = std::clamp(0.02 * radius, 0.003, 0.008);  // shaft radius, m
    for (const contact::PairReport& c : frame.contacts) {
      const double f = c.f_C_W.norm();
      const double length = f * scale;
      if (!(length > 1e-4)) continue;
      // Frame A: z along the force on the link, at the contact point. Depth-tested.
      Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
      X_WA.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), c.f_C_W / f)
                          .toRotationMatrix();
      X_WA.translation() = c.p_WC;
      DrawItem a{std::make_shared<TriangleMesh>(ArrowMesh(length, r)), X_WA, kContactColour};
      a.unbounded = true;  // not part of the named cameras' framing
      // The arrow starts at the contact, so part of it is always inside one of the two
      // solids: that part is drawn faint, not hidden and not over everything.
      a.ghost_hidden = true;
      view.items.push_back(a);
    }
  }
  if (overlays.label) {
    // The run's name: its output folder, else its script.
    const std::string& named =
        sim.options().out_dir.empty() ? sim.options().script : sim.options().out_dir;
    std::string run = fs::path(named).filename().string();
    if (run.empty()) run = fs::path(named).parent_path().filename().string();
    double force = 0;
    const std::vector<std::string> parts = BodyPartNames(sim);
    if (parts.empty()) force = ContactForceOn(frame.contacts, "");
    for (const std::string& name : parts)
      force = std::max(force, ContactForceOn(frame.contacts, name));
    char t[96];
    std::snprintf(t, sizeof t, "t = %.3f s  F = %.1f N", frame.t, force);
    view.label = std::string(t) + (run.empty() ? "" : "  " + run);
  }
  return view;
}

double FocusRadius(const SceneView& view) {
  Eigen::Vector3d lo, hi;
  if (!FocusBounds(view, &lo, &hi)) return 0.5;
  return std::max(0.5 * (hi - lo).norm(), kMinFocusRadius);
}

bool FocusBounds(const SceneView& view, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  *lo = Eigen::Vector3d::Constant(1e30);
  *hi = Eigen::Vector3d::Constant(-1e30);
  for (const DrawItem& it : view.items) {
    if (!it.focus) continue;
    for (const Eigen::Vector3d& v : it.mesh->vertices) {
      const Eigen::Vector3d p = it.X_WM * v;
      *lo = lo->cwiseMin(p);
      *hi = hi->cwiseMax(p);
    }
  }
  return lo->x() <= hi->x();
}

ViewHit CastViewRay(const SceneView& view, const Eigen::Vector3d& origin,
                    const Eigen::Vector3d& dir, double length) {
  ViewHit hit;
  double best = length;
  for (size_t i = 0; i < view.items.size(); ++i) {
    const DrawItem& it = view.items[i];
    if (it.owner.empty() || it.on_top || !(it.rgba(3) >= 1)) continue;
    // In the item's frame: one transform per item, not per vertex.
    const Eigen::Isometry3d X_MW = it.X_WM.inverse();
    const Eigen::Vector3d o = X_MW * origin, d = X_MW.linear() * dir;
    for (const Eigen::Vector3i& tri : it.mesh->triangles) {
      const Eigen::Vector3d& a = it.mesh->vertices[tri(0)];
      const Eigen::Vector3d e1 = it.mesh->vertices[tri(1)] - a, e2 = it.mesh->vertices[tri(2)] - a;
      const Eigen::Vector3d p = d.cross(e2);
      const double det = e1.dot(p);
      if (std::abs(det) < 1e-18) continue;  // the ray in the triangle's plane
      const Eigen::Vector3d s = o - a;
      const double u = s.dot(p) / det;
      if (u < 0 || u > 1) continue;
      const Eigen::Vector3d q = s.cross(e1);
      const double v = d.dot(q) / det;
      if (v < 0 || u + v > 1) continue;
      const double t = e2.dot(q) / det;
      if (t > 0 && t < best) {
        best = t;
        hit = {static_cast<int>(i), t};
      }
    }
  }
  return hit;
}

const ViewContact* MainContact(const SceneView& view) {
  const ViewContact* main = nullptr;
  for (const ViewContact& c : view.contacts)
    if (!main || c.normal_force > main->normal_force) main = &c;
  return main;
}

}  // namespace clampsim::render
