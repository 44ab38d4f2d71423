#include "clamp/mesh_simplification.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include <Eigen/Geometry>

#include "common/error.h"

namespace clampsim::clamp {
namespace {

geometry::TriangleMesh Cluster(const geometry::TriangleMesh& mesh, const Eigen::Vector3d& lo,
                               double cell) {
  std::map<std::tuple<long, long, long>, int> cell_index;
  std::vector<Eigen::Vector3d> sums;
  std::vector<int> counts, remap(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3d g = (mesh.vertices[v] - lo) / cell;
    const auto key = std::make_tuple(static_cast<long>(std::floor(g.x())),
                                     static_cast<long>(std::floor(g.y())),
                                     static_cast<long>(std::floor(g.z())));
    auto it = cell_index.find(key);
    if (it == cell_index.end()) {
      it = cell_index.emplace(key, static_cast<int>(sums.size())).first;
      sums.push_back(Eigen::Vector3d::Zero());
      counts.push_back(0);
    }
    sums[it->second] += mesh.vertices[v];
    ++counts[it->second];
    remap[v] = it->second;
  }
  geometry::TriangleMesh out;
  for (std::size_t c = 0; c < sums.size(); ++c) out.vertices.push_back(sums[c] / counts[c]);
  std::set<std::tuple<int, int, int>> seen;  // a triangle twice over is dropped once
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const int a = remap[t[0]], b = remap[t[1]], c = remap[t[2]];
    if (a == b || b == c || a == c) continue;
    // Rotated so the smallest index leads: the same oriented triangle has one key.
    std::tuple<int, int, int> key = a < b && a < c ? std::make_tuple(a, b, c)
                                    : b < c        ? std::make_tuple(b, c, a)
                                                   : std::make_tuple(c, a, b);
    if (!seen.insert(key).second) continue;
    out.triangles.emplace_back(a, b, c);
  }
  return out;
}

double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Closest point by Voronoi regions of the triangle (Ericson, Real-Time Collision Detection).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0.0)) return std::min({ap.norm(), bp.norm(), cp.norm()});
  return (p - (a + ab * (vb / denom) + ac * (vc / denom))).norm();
}

}  // namespace

geometry::TriangleMesh SimplifyMesh(const geometry::TriangleMesh& mesh, int max_faces) {
  if (mesh.triangles.empty()) throw Error("SimplifyMesh: mesh has no triangles");
  if (max_faces < 4) throw Error("SimplifyMesh: max_faces must be >= 4");
  if (static_cast<int>(mesh.triangles.size()) <= max_faces) return mesh;
  Eigen::Vector3d lo = mesh.vertices[0], hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  // Bisection on the cell size: `coarse` always meets the budget, `fine` does not.
  double fine = 0.0, coarse = (hi - lo).maxCoeff() + 1e-9;
  geometry::TriangleMesh best = Cluster(mesh, lo, coarse);
  for (int it = 0; it < 40; ++it) {
    const double cell = 0.5 * (fine + coarse);
    geometry::TriangleMesh trial = Cluster(mesh, lo, cell);
    if (static_cast<int>(trial.triangles.size()) <= max_faces) {
      coarse = cell;
      best = std::move(trial);
    } else {
      fine = cell;
    }
    if (coarse - fine < 1e-4 * coarse) break;
  }
  return best;
}

double DistanceToMesh(const geometry::TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = INFINITY;
  for (const Eigen::Vector3i& t : mesh.triangles)
    best = std::min(best, PointTriangleDistance(p, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                                mesh.vertices[t[2]]));
  return best;
}

HausdorffEstimate EstimateHausdorff(const geometry::TriangleMesh& a,
                                    const std::vector<SurfaceSample>& points_a,
                                    const geometry::TriangleMesh& b,
                                    const std::vector<SurfaceSample>& points_b) {
  HausdorffEstimate h;
  double sum = 0.0;
  for (const SurfaceSample& s : points_a) {
    const double d = DistanceToMesh(b, s.p_MS);
    sum += d;
    h.a_to_b_max = std::max(h.a_to_b_max, d);
  }
  if (!points_a.empty()) h.a_to_b_mean = sum / points_a.size();
  for (const SurfaceSample& s : points_b)
    h.b_to_a_max = std::max(h.b_to_a_max, DistanceToMesh(a, s.p_MS));
  return h;
}

}  // namespace clampsim::clamp
