#include "sim/human_placement.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/format.h"
#include "contact/collision_world.h"
#include "geometry/mesh.h"
#include "sim/simulation.h"

namespace clampsim::sim {
namespace {

// The sweep's step before bisection: finer than any segment's radius (the fingers' is about
// 1 cm), so a thin geometry cannot pass through the part between two samples.
constexpr double kHeightStep = 2e-3;       // m
constexpr double kAngleStep = M_PI / 720;  // rad (0.25 degrees: 2 mm at an 0.5 m arm's end)
// A resting contact's normal (from the part into the segment) points at most 60 degrees from
// the world's +z: the segment lies on the part's top, not against its side.
constexpr double kMinUpNormal = 0.5;

// A generated mesh as a file the collision world can load: named by its content, so that a
// changed table never reuses a stale file, and written through a temporary name.
std::string WriteMeshFile(const geometry::TriangleMesh& mesh, const std::string& dir,
                          const std::string& name) {
  uint64_t hash = 1469598103934665603ull;  // FNV-1a over the vertex and index bytes
  auto mix = [&hash](const void* data, size_t n) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) hash = (hash ^ bytes[i]) * 1099511628211ull;
  };
  for (const auto& v : mesh.vertices) mix(v.data(), 3 * sizeof(double));
  for (const auto& t : mesh.triangles) mix(t.data(), 3 * sizeof(int));
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  const std::string path = (std::filesystem::path(dir) / (name + "-" + hex + ".stl")).string();
  if (std::filesystem::exists(path)) return path;
  CreateParentFolder(path, "sim:human mesh");
  const std::string temporary = TemporaryPathFor(path);
  geometry::WriteStl(mesh, temporary, name);
  CommitTemporary(temporary, path, "sim:human mesh");
  return path;
}

// The world z range [lo, hi] of a shape at X_WG (a plane: its surface and 10 m below).
std::pair<double, double> HeightRange(const contact::Shape& shape, const Eigen::Isometry3d& X_WG,
                                      const std::string& name) {
  using contact::ShapeType;
  if (shape.type == ShapeType::kPlane) {
    if (X_WG.linear().col(2).z() < 1 - 1e-9)
      throw Error("sim:human rest: part '" + name + "' is a plane that is not horizontal; a "
                  "segment rests on a part's top");
    const double z = X_WG.translation().z();
    return {z - 10, z};
  }
  Eigen::AlignedBox3d local;
  const Eigen::Vector3d& s = shape.size;
  switch (shape.type) {
    case ShapeType::kBox: local.extend(s / 2).extend(-s / 2); break;
    case ShapeType::kSphere: local.extend(Eigen::Vector3d::Constant(s.x())).extend(Eigen::Vector3d::Constant(-s.x())); break;
    case ShapeType::kCapsule:
    case ShapeType::kCylinder: {
      const double half = s.y() / 2 + (shape.type == ShapeType::kCapsule ? s.x() : 0);
      local.extend(Eigen::Vector3d(s.x(), s.x(), half)).extend(Eigen::Vector3d(-s.x(), -s.x(), -half));
      break;
    }
    case ShapeType::kMesh:
      for (const Eigen::Vector3d& v : geometry::LoadMesh(shape.mesh_path).vertices) local.extend(v);
      local.min().array() -= shape.shell_thickness;
      local.max().array() += shape.shell_thickness;
      break;
    case ShapeType::kPlane: break;
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int c = 0; c < 8; ++c) {
    const double z = (X_WG * local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c))).z();
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  return {lo, hi};
}

// The person's geometries and the environment in one collision world, posed for a height
// offset and the model's rest angles.
class PlacementWorld {
 public:
  PlacementWorld(const HumanSpec& spec, const std::vector<contact::EnvironmentPart>& parts)
      : spec_(spec) {
    for (const human::Segment& seg : spec.model.segments)
      for (const human::SegmentGeometry& g : seg.geometries) {
        geometries_.push_back(&g);
        segment_of_.push_back(static_cast<int>(&seg - spec.model.segments.data()));
        ids_.push_back(world_.Add(contact::TissueShape(SegmentGeometryShape(g, spec.mesh_dir)),
                                  0, Eigen::Isometry3d::Identity()));
      }
    for (const contact::EnvironmentPart& p : parts) part_ids_.push_back(world_.Add(p.shape, 1, p.X_WP));
    world_.SetBroadPhaseMargin(0);  // poses jump between evaluations
  }

  // Poses every geometry at X_WH raised by dz, at the model's rest angles now.
  void Pose(const human::HumanModel& model, double dz) {
    Eigen::Isometry3d X_WH = spec_.X_WH;
    X_WH.translation().z() += dz;
    const std::vector<Eigen::Isometry3d> X_HS = human::RestPoses(model);
    size_t i = 0;
    for (const human::Segment& seg : model.segments)
      for (const human::SegmentGeometry& g : seg.geometries)
        world_.SetPose(ids_[i++], X_WH * X_HS[&seg - model.segments.data()] * g.X_SG);
  }

  struct Touch {
    double depth = 0;  // the deepest of the resting geometries into the part, 0 when apart
    int geometry = -1;
    double up = 1;     // that contact normal's world z
  };
  Touch Resting(const std::vector<int>& rest_geometries, int part) const {
    Touch t;
    for (const contact::ContactPatch& c : world_.Collide(0, 1)) {
      if (c.geom_b != part_ids_[part] || !(c.depth > t.depth)) continue;
      const int g = Index(c.geom_a);
      if (std::find(rest_geometries.begin(), rest_geometries.end(), g) == rest_geometries.end()) continue;
      t = {c.depth, g, c.n_W.z()};
    }
    return t;
  }

  struct Overlap {
    int geometry, part;
    double depth;
  };
  std::vector<Overlap> Overlaps(double tolerance) const {
    std::vector<Overlap> found;
    for (const contact::ContactPatch& c : world_.Collide(0, 1))
      if (c.depth > tolerance) {
        const int part = static_cast<int>(
            std::find(part_ids_.begin(), part_ids_.end(), c.geom_b) - part_ids_.begin());
        found.push_back({Index(c.geom_a), part, c.depth});
      }
    std::stable_sort(found.begin(), found.end(),
                     [](const Overlap& a, const Overlap& b) { return a.depth > b.depth; });
    return found;
  }

  // The deepest overlap of the geometries `which` into any part, 0 when none touches.
  double DeepestOf(const std::vector<int>& which) const {
    double deepest = 0;
    for (const contact::ContactPatch& c : world_.Collide(0, 1))
      if (c.depth > deepest && std::find(which.begin(), which.end(), Index(c.geom_a)) != which.end())
        deepest = c.depth;
    return deepest;
  }

  const human::SegmentGeometry& geometry(int i) const { return *geometries_[i]; }
  int segment_of(int i) const { return segment_of_[i]; }
  int num_geometries() const { return static_cast<int>(geometries_.size()); }

  // The world z range of the geometries `which` at height offset dz and the model's angles.
  std::pair<double, double> HeightRangeOf(const human::HumanModel& model, const std::vector<int>& which,
                                          double dz) const {
    Eigen::Isometry3d X_WH = spec_.X_WH;
    X_WH.translation().z() += dz;
    const std::vector<Eigen::Isometry3d> X_HS = human::RestPoses(model);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int i : which) {
      const Eigen::Isometry3d X_WG = X_WH * X_HS[segment_of_[i]] * geometries_[i]->X_SG;
      const Eigen::AlignedBox3d box = human::GeometryBounds(*geometries_[i]);
      for (int c = 0; c < 8; ++c) {
        const double z = (X_WG * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c))).z();
        lo = std::min(lo, z);
        hi = std::max(hi, z);
      }
    }
    return {lo, hi};
  }

 private:
  int Index(int geom) const {
    return static_cast<int>(std::find(ids_.begin(), ids_.end(), geom) - ids_.begin());
  }
  const HumanSpec& spec_;
  contact::CollisionWorld world_;
  std::vector<const human::SegmentGeometry*> geometries_;
  std::vector<int> segment_of_, ids_, part_ids_;
};

// From `from` toward `dir` in steps of kAngleStep within [lo, hi]: the first angle at which
// `changed` holds, and the angle before it; nothing when the range ends first.
std::optional<std::pair<double, double>> SweepUntil(double from, double dir, double lo, double hi,
                                                    const std::function<bool(double)>& changed) {
  double prev = from;
  for (double a = from + dir * kAngleStep;; a += dir * kAngleStep) {
    a = std::clamp(a, lo, hi);
    if (changed(a)) return std::make_pair(prev, a);
    if (a == lo || a == hi) return std::nullopt;
    prev = a;
  }
}

std::string Fixed(double v, int digits) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}
std::string Mm(double m) { return Fixed(m * 1e3, 2) + " mm"; }

}  // namespace

contact::Shape SegmentGeometryShape(const human::SegmentGeometry& g, const std::string& mesh_dir) {
  if (g.shape.type != contact::ShapeType::kMesh) return g.shape;
  return contact::Shape::Mesh(WriteMeshFile(g.mesh, mesh_dir, g.name));
}

std::string OverlapRemedy(const human::HumanModel& model, const std::string& geometry) {
  for (const human::Segment& seg : model.segments) {
    bool here = false;
    for (const human::SegmentGeometry& g : seg.geometries) here = here || g.name == geometry;
    if (!here) continue;
    if (seg.parent < 0) return "move the person (position, yaw)";
    // A limb or the head: its own joint first, then the one before it (not the trunk's base).
    std::string names;
    for (const human::Segment* s = &seg; s && s->parent >= 0;
         s = s->parent >= 0 && model.segments[s->parent].parent >= 0 ? &model.segments[s->parent] : nullptr)
      for (const human::Coordinate& c : s->coordinates) {
        names += (names.empty() ? "" : ", ") + c.name;
        if (s != &seg) break;  // of the parent's joint, its first coordinate suffices as a hint
      }
    return "change the posture at " + names + " (joints = {...}), or move the person";
  }
  return "move the person (position, yaw) or pose the segment's joints (joints = {...})";
}

Placement PlaceHuman(HumanSpec* spec, const RestRequest& request,
                     const std::vector<contact::EnvironmentPart>& parts) {
  const std::string ctx = "sim:human '" + spec->name + "' rest";
  human::HumanModel& model = spec->model;
  // The part.
  int part = -1;
  std::string known_parts;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].name == request.on) part = static_cast<int>(i);
    known_parts += (known_parts.empty() ? "" : ", ") + parts[i].name;
  }
  if (part < 0)
    throw Error(ctx + ": no environment part named '" + request.on + "' (known: " +
                (known_parts.empty() ? "none: add the environment before the human" : known_parts) + ")");
  PlacementWorld world(*spec, parts);
  // The resting geometries: a segment's, or one.
  std::vector<int> rest;
  std::string known;
  for (int i = 0; i < world.num_geometries(); ++i) {
    if (model.segments[world.segment_of(i)].name == request.segment || world.geometry(i).name == request.segment)
      rest.push_back(i);
    known += (known.empty() ? "" : ", ") + world.geometry(i).name;
  }
  if (rest.empty()) {
    for (const human::Segment& s : model.segments)  // the segments that are no geometry's name
      if ((", " + known + ", ").find(", " + s.name + ", ") == std::string::npos) known += ", " + s.name;
    throw Error(ctx + ": no segment or geometry named '" + request.segment + "' (valid: " + known + ")");
  }
  // The coordinate to turn, if any.
  human::Coordinate* coord = nullptr;
  if (!request.joint.empty()) {
    for (human::Segment& s : model.segments)
      for (human::Coordinate& c : s.coordinates)
        if (c.name == request.joint) coord = &c;
    if (!coord) {
      std::string names;
      for (const std::string& n : model.CoordinateNames()) names += (names.empty() ? "" : ", ") + n;
      throw Error(ctx + ": no joint coordinate named '" + request.joint + "' (valid: " + names + ")");
    }
  }
  const auto [part_lo, part_hi] = HeightRange(parts[part].shape, parts[part].X_WP, request.on);

  // touching(x): the resting geometries overlap the part at parameter x (dz or the angle).
  double dz = 0;
  auto evaluate = [&](double x) {
    if (coord) coord->rest = x;
    else dz = x;
    world.Pose(model, dz);
    return world.Resting(rest, part);
  };
  // The boundary between x_out (apart) and x_in (touching), to a depth in (0, kRestDepth].
  auto bisect = [&](double x_out, double x_in) {
    PlacementWorld::Touch t = evaluate(x_in);
    for (int k = 0; k < 100 && t.depth > kRestDepth; ++k) {
      const double mid = 0.5 * (x_out + x_in);
      const PlacementWorld::Touch m = evaluate(mid);
      if (m.depth > 0) {
        x_in = mid;
        t = m;
      } else {
        x_out = mid;
      }
    }
    evaluate(x_in);
    return std::make_pair(x_in, t);
  };

  double x = 0, start = 0;
  PlacementWorld::Touch touch;
  if (!coord) {
    // Lowered from just above the part's top until the segment first touches it.
    const auto [seg_lo, seg_hi] = world.HeightRangeOf(model, rest, 0);
    const double from = part_hi - seg_lo + 0.01, to = part_lo - seg_hi - 0.01;
    double out = from;
    bool found = false;
    for (double z = from; z >= to; z -= kHeightStep) {
      if (evaluate(z).depth > 0) {
        std::tie(x, touch) = bisect(out, z);
        found = true;
        break;
      }
      out = z;
    }
    if (!found)
      throw Error(ctx + ": segment '" + request.segment + "' does not reach '" + request.on +
                  "' by moving the person along z: it passes beside it; move the person over "
                  "the part (position, yaw) or name a joint to turn (rest = {..., joint = ...})");
  } else {
    // The angle nearest the start at which the segment starts (or stops) touching.
    start = coord->rest;
    const bool inside = evaluate(start).depth > 0;
    double best = std::numeric_limits<double>::infinity();
    for (double dir : {-1.0, 1.0}) {
      const auto hit = SweepUntil(start, dir, coord->lower, coord->upper,
                                  [&](double a) { return (evaluate(a).depth > 0) != inside; });
      if (!hit || !(std::abs(hit->second - start) < best)) continue;
      const auto [prev, a] = *hit;
      const auto [xa, ta] = inside ? bisect(a, prev) : bisect(prev, a);
      best = std::abs(a - start);
      x = xa;
      touch = ta;
    }
    if (!std::isfinite(best))
      throw Error(ctx + ": turning '" + request.joint + "' within its range [" + Fixed(coord->lower, 3) +
                  ", " + Fixed(coord->upper, 3) + "] rad never brings segment '" + request.segment +
                  "' onto '" + request.on + "'; move the person or name another joint");
    evaluate(x);
  }
  if (touch.up < kMinUpNormal)
    throw Error(ctx + ": segment '" + request.segment + "' meets '" + request.on +
                "' from below or from its side (contact normal z " + Fixed(touch.up, 2) +
                "), not on its top; move the person over the part (position, yaw)");

  // The segments beyond the resting one (a hand beyond a forearm) that now reach into the
  // environment are lifted: each coordinate of their joint in turn, to the nearest angle at
  // which they touch by at most kRestDepth, as a hand lies beside the forearm on a table.
  const int rest_segment = world.segment_of(rest.front());
  std::vector<std::string> posed;
  for (size_t d = 0; d < model.segments.size(); ++d) {
    int a = static_cast<int>(d);
    while (a >= 0 && a != rest_segment) a = model.segments[a].parent;
    if (a != rest_segment || static_cast<int>(d) == rest_segment) continue;
    std::vector<int> beyond;  // the geometries of segment d and of the segments beyond it
    for (int i = 0; i < world.num_geometries(); ++i) {
      int b = world.segment_of(i);
      while (b >= 0 && b != static_cast<int>(d)) b = model.segments[b].parent;
      if (b == static_cast<int>(d)) beyond.push_back(i);
    }
    world.Pose(model, dz);
    if (world.DeepestOf(beyond) <= kRestDepth) continue;
    for (human::Coordinate& c : model.segments[d].coordinates) {
      const double from = c.rest;
      auto clear = [&](double angle) {
        c.rest = angle;
        world.Pose(model, dz);
        return world.DeepestOf(beyond) <= kRestDepth;
      };
      double best = std::numeric_limits<double>::infinity(), best_angle = from;
      for (double dir : {-1.0, 1.0}) {
        const auto hit = SweepUntil(from, dir, c.lower, c.upper, clear);
        if (!hit) continue;
        double bad = hit->first, good = hit->second;  // to the boundary: the least turn that clears
        for (int k = 0; k < 40; ++k) {
          const double mid = 0.5 * (bad + good);
          (clear(mid) ? good : bad) = mid;
        }
        if (std::abs(good - from) < best) {
          best = std::abs(good - from);
          best_angle = good;
        }
      }
      c.rest = std::isfinite(best) ? best_angle : from;
      if (std::isfinite(best)) {
        posed.push_back(c.name);
        break;
      }
    }
    world.Pose(model, dz);
  }

  // Nothing else may overlap the environment now.
  const std::vector<PlacementWorld::Overlap> overlaps = world.Overlaps(spec->overlap_tolerance);
  if (!overlaps.empty()) {
    std::ostringstream msg;
    msg << ctx << ": with '" << world.geometry(touch.geometry).name << "' resting on '" << request.on
        << "' (" << (coord ? request.joint + " at " + Fixed(x, 4) + " rad"
                           : "the person moved " + Fixed(x, 4) + " m along z")
        << "), " << overlaps.size() << (overlaps.size() == 1 ? " overlap" : " overlaps")
        << ", deepest first: ";
    for (size_t i = 0; i < overlaps.size(); ++i) {
      const std::string& g = world.geometry(overlaps[i].geometry).name;
      msg << (i ? "; " : "") << "segment '" << g << "' overlaps '" << parts[overlaps[i].part].name
          << "' by " << Mm(overlaps[i].depth) << " (tolerance " << Mm(spec->overlap_tolerance)
          << "): " << OverlapRemedy(model, g);
    }
    throw Error(msg.str());
  }

  Placement p;
  p.request = request;
  if (!coord) spec->X_WH.translation().z() += x;
  p.position = spec->X_WH.translation();
  p.moved = coord ? x - start : x;
  p.depth = touch.depth;
  p.touching = world.geometry(touch.geometry).name;
  p.posed = posed;
  for (const human::Segment& s : model.segments)
    for (const human::Coordinate& c : s.coordinates) p.joints[c.name] = c.rest;
  return p;
}

}  // namespace clampsim::sim
