#include "clamp/surface_sampling.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <unordered_map>

#include <Eigen/Geometry>

#include "common/error.h"
#include "common/format.h"
#include "common/interrupt.h"

namespace clampsim::clamp {
namespace {

// Uniform double in [0, 1) from the top 53 bits, so the stream does not depend on the standard
// library's distribution implementation.
double Uniform(std::mt19937_64* rng) {
  return static_cast<double>((*rng)() >> 11) * (1.0 / 9007199254740992.0);
}

int FindRoot(std::vector<int>* parent, int i) {
  while ((*parent)[i] != i) {
    (*parent)[i] = (*parent)[(*parent)[i]];
    i = (*parent)[i];
  }
  return i;
}

// The kept samples bucketed in cubic cells of side `radius` (so every kept point within radius
// of a dart lies in the dart's cell or one of its 26 neighbours): an open-addressing hash of
// the occupied cells, each the head of a list of its samples' indices. The dart loop probes 27
// cells per dart, tens of millions of times for a 2 mm table top, so the probe is a multiply
// and a few compares on one cache line instead of a node-based map's division and pointer
// chase. Which points are kept does not depend on it.
class CellGrid {
 public:
  static constexpr int kNone = -1;

  CellGrid() { Grow(); }

  // The first sample of cell (x, y, z), or kNone; next(i) follows the list.
  int Head(std::int64_t x, std::int64_t y, std::int64_t z) const {
    for (std::size_t i = Slot(x, y, z);; i = (i + 1) & mask_) {
      const Cell& c = cells_[i];
      if (c.head == kNone) return kNone;
      if (c.x == x && c.y == y && c.z == z) return c.head;
    }
  }
  int Next(int sample) const { return next_[sample]; }

  // Adds sample index `sample` (the next one: 0, 1, 2, ...) to cell (x, y, z).
  void Add(std::int64_t x, std::int64_t y, std::int64_t z, int sample) {
    if (2 * (used_ + 1) > cells_.size()) Grow();
    Cell& c = Find(x, y, z);
    if (c.head == kNone) {
      c.x = x, c.y = y, c.z = z;
      ++used_;
    }
    next_.push_back(c.head);
    c.head = sample;
  }

 private:
  struct Cell {
    std::int64_t x = 0, y = 0, z = 0;
    int head = kNone;
  };

  std::size_t Slot(std::int64_t x, std::int64_t y, std::int64_t z) const {
    std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ULL;
    h ^= static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4FULL;
    h ^= static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ULL;
    return static_cast<std::size_t>((h ^ (h >> 29)) * 0xBF58476D1CE4E5B9ULL >> shift_);
  }
  Cell& Find(std::int64_t x, std::int64_t y, std::int64_t z) {
    for (std::size_t i = Slot(x, y, z);; i = (i + 1) & mask_) {
      Cell& c = cells_[i];
      if (c.head == kNone || (c.x == x && c.y == y && c.z == z)) return c;
    }
  }
  void Grow() {
    std::vector<Cell> old;
    old.swap(cells_);
    cells_.assign(old.empty() ? 1024 : 2 * old.size(), Cell{});
    mask_ = cells_.size() - 1;
    shift_ = 64;
    for (std::size_t n = cells_.size(); n > 1; n >>= 1) --shift_;
    for (const Cell& c : old)
      if (c.head != kNone) Find(c.x, c.y, c.z) = c;
  }

  std::vector<Cell> cells_;  // a power of two, at most half full
  std::size_t mask_ = 0, used_ = 0;
  int shift_ = 64;
  std::vector<int> next_;  // per sample: the next sample of its cell, or kNone
};

}  // namespace

std::vector<geometry::TriangleMesh> SplitShells(const geometry::TriangleMesh& mesh) {
  const int n_vertices = static_cast<int>(mesh.vertices.size());
  std::vector<int> parent(n_vertices);
  std::iota(parent.begin(), parent.end(), 0);
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || tri[k] >= n_vertices)
        throw Error("mesh: triangle refers to vertex " + std::to_string(tri[k]) +
                    " of " + std::to_string(n_vertices));
    }
    const int a = FindRoot(&parent, tri[0]);
    parent[FindRoot(&parent, tri[1])] = a;
    parent[FindRoot(&parent, tri[2])] = a;
  }
  std::unordered_map<int, int> shell_of_root;
  std::vector<geometry::TriangleMesh> shells;
  std::vector<std::unordered_map<int, int>> vertex_maps;
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const int root = FindRoot(&parent, tri[0]);
    auto it = shell_of_root.find(root);
    if (it == shell_of_root.end()) {
      it = shell_of_root.emplace(root, static_cast<int>(shells.size())).first;
      shells.emplace_back();
      vertex_maps.emplace_back();
    }
    geometry::TriangleMesh& shell = shells[it->second];
    std::unordered_map<int, int>& map = vertex_maps[it->second];
    Eigen::Vector3i local;
    for (int k = 0; k < 3; ++k) {
      auto v = map.find(tri[k]);
      if (v == map.end()) {
        v = map.emplace(tri[k], static_cast<int>(shell.vertices.size())).first;
        shell.vertices.push_back(mesh.vertices[tri[k]]);
      }
      local[k] = v->second;
    }
    shell.triangles.push_back(local);
  }
  return shells;
}

std::vector<SurfaceSample> SamplePoissonDisc(const geometry::TriangleMesh& mesh, double radius,
                                             std::uint64_t seed, const std::string& context) {
  if (mesh.triangles.empty()) throw Error(context + ": mesh has no triangles");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double diagonal = (hi - lo).norm();
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw Error(context + ": sampling radius must be > 0 m, got " + FormatExact(radius));
  if (radius > diagonal)
    throw Error(context + ": sampling radius " + FormatExact(radius) +
                " m is larger than the mesh (bounding-box diagonal " + FormatExact(diagonal) +
                " m)");

  const std::vector<geometry::TriangleMesh> shells = SplitShells(mesh);
  // Per shell: cumulative triangle areas for area-weighted picking, and whether it is closed
  // (only closed shells have an inside that can hide another shell's points).
  struct ShellData {
    std::vector<double> cumulative;
    bool closed = false;
    Eigen::Vector3d lo, hi;
    // Face planes n . x <= d of a convex closed shell (empty otherwise): the inside test is
    // then a few dot products instead of a winding number.
    std::vector<Eigen::Vector4d> planes;
  };
  std::vector<ShellData> data(shells.size());
  std::vector<double> shell_cumulative;
  double total_area = 0.0;
  for (std::size_t s = 0; s < shells.size(); ++s) {
    data[s].closed = geometry::CheckMesh(shells[s]).closed();
    data[s].lo = data[s].hi = shells[s].vertices[0];
    for (const Eigen::Vector3d& v : shells[s].vertices) {
      data[s].lo = data[s].lo.cwiseMin(v);
      data[s].hi = data[s].hi.cwiseMax(v);
    }
    if (!data[s].closed) continue;
    // Tolerance for vertices rounded to a micrometre grid (the Panda meshes).
    const double eps = 1e-6 * diagonal + 5e-6;
    bool convex = true;
    for (const Eigen::Vector3i& tri : shells[s].triangles) {
      const Eigen::Vector3d& a = shells[s].vertices[tri[0]];
      const Eigen::Vector3d n =
          (shells[s].vertices[tri[1]] - a).cross(shells[s].vertices[tri[2]] - a);
      if (!(n.norm() > 0.0)) continue;
      const Eigen::Vector3d u = n.normalized();
      const double d = u.dot(a);
      for (const Eigen::Vector3d& v : shells[s].vertices)
        if (u.dot(v) > d + eps) {
          convex = false;
          break;
        }
      if (!convex) break;
      data[s].planes.emplace_back(u.x(), u.y(), u.z(), d);
    }
    if (!convex) data[s].planes.clear();
  }
  auto inside = [&](std::size_t o, const Eigen::Vector3d& p) {
    if ((p.array() < data[o].lo.array()).any() || (p.array() > data[o].hi.array()).any())
      return false;
    if (!data[o].planes.empty()) {
      for (const Eigen::Vector4d& plane : data[o].planes)
        if (plane.head<3>().dot(p) >= plane[3]) return false;  // on the surface counts outside
      return true;
    }
    return geometry::WindingNumber(shells[o], p) >= 0.5;
  };
  for (std::size_t s = 0; s < shells.size(); ++s) {
    double area = 0.0;
    for (const Eigen::Vector3i& tri : shells[s].triangles) {
      const Eigen::Vector3d& a = shells[s].vertices[tri[0]];
      double tri_area =
          0.5 * (shells[s].vertices[tri[1]] - a).cross(shells[s].vertices[tri[2]] - a).norm();
      // A triangle inside a convex closed shell is hidden as a whole: leave it out of the
      // sampling instead of rejecting its darts one by one.
      for (std::size_t o = 0; o < shells.size() && tri_area > 0.0; ++o) {
        if (o == s || data[o].planes.empty()) continue;
        if (inside(o, shells[s].vertices[tri[0]]) && inside(o, shells[s].vertices[tri[1]]) &&
            inside(o, shells[s].vertices[tri[2]]))
          tri_area = 0.0;
      }
      area += tri_area;
      data[s].cumulative.push_back(area);
    }
    total_area += area;
    shell_cumulative.push_back(total_area);
  }
  if (!(total_area > 1e-12 * diagonal * diagonal))
    throw Error(context + ": mesh has no surface area");

  // About 0.9 r^2 of area per kept point in a maximal packing; 30 darts per expected point
  // saturate the surface well (the acceptance rate is then a few percent).
  const std::size_t darts =
      static_cast<std::size_t>(std::ceil(30.0 * total_area / (0.9 * radius * radius))) + 64;
  std::mt19937_64 rng(seed);
  CellGrid grid;
  std::vector<SurfaceSample> samples;
  const double r2 = radius * radius;
  // Whether a kept point lies within radius of p (in cell c): its own cell first, where a
  // rejecting neighbour is most likely, then the 26 around it.
  auto near_kept = [&](const Eigen::Vector3d& p, std::int64_t cx, std::int64_t cy,
                       std::int64_t cz) {
    auto in_cell = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      for (int i = grid.Head(x, y, z); i != CellGrid::kNone; i = grid.Next(i))
        if ((samples[i].p_MS - p).squaredNorm() < r2) return true;
      return false;
    };
    if (in_cell(cx, cy, cz)) return true;
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz)
          if ((dx || dy || dz) && in_cell(cx + dx, cy + dy, cz + dz)) return true;
    return false;
  };
  for (std::size_t d = 0; d < darts; ++d) {
    if ((d & 4095) == 0) ThrowIfInterrupted();  // a fine radius throws millions of darts
    const double pick_shell = Uniform(&rng) * total_area;
    const std::size_t s = std::min<std::size_t>(
        std::upper_bound(shell_cumulative.begin(), shell_cumulative.end(), pick_shell) -
            shell_cumulative.begin(),
        shells.size() - 1);
    const std::vector<double>& cum = data[s].cumulative;
    if (!(cum.back() > 0.0)) continue;
    const double pick_tri = Uniform(&rng) * cum.back();
    const std::size_t t = std::min<std::size_t>(
        std::upper_bound(cum.begin(), cum.end(), pick_tri) - cum.begin(), cum.size() - 1);
    double u = Uniform(&rng), v = Uniform(&rng);
    if (u + v > 1.0) {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const Eigen::Vector3i& tri = shells[s].triangles[t];
    const Eigen::Vector3d& a = shells[s].vertices[tri[0]];
    const Eigen::Vector3d ab = shells[s].vertices[tri[1]] - a;
    const Eigen::Vector3d ac = shells[s].vertices[tri[2]] - a;
    const Eigen::Vector3d normal = ab.cross(ac);
    if (normal.norm() <= 0.0) continue;  // degenerate triangle: no direction to report
    const Eigen::Vector3d p = a + u * ab + v * ac;

    const auto cx = static_cast<std::int64_t>(std::floor((p.x() - lo.x()) / radius));
    const auto cy = static_cast<std::int64_t>(std::floor((p.y() - lo.y()) / radius));
    const auto cz = static_cast<std::int64_t>(std::floor((p.z() - lo.z()) / radius));
    if (near_kept(p, cx, cy, cz)) continue;
    bool hidden = false;
    for (std::size_t o = 0; o < shells.size() && !hidden; ++o)
      if (o != s && data[o].closed) hidden = inside(o, p);
    if (hidden) continue;
    grid.Add(cx, cy, cz, static_cast<int>(samples.size()));
    samples.push_back(SurfaceSample{p, normal.normalized()});
  }
  if (samples.empty()) throw Error(context + ": no surface point survived sampling");
  return samples;
}

}  // namespace clampsim::clamp
