#include "clamp/obb_evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "clamp/obb_distance.h"
#include "common/error.h"

namespace clampsim::clamp {
namespace {

// U[0, 1) from the top 53 bits: the same numbers from the same seed everywhere.
double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

Obb RandomObb(std::mt19937_64& rng, const RandomObbPairsOptions& o) {
  const double pi = std::acos(-1.0);
  Obb box;
  for (int i = 0; i < 3; ++i) box.half(i) = 0.5 * o.side_max * Uniform(rng);
  for (int i = 0; i < 3; ++i) box.p_WBo(i) = o.offset_max * Uniform(rng);
  const double z = 2 * Uniform(rng) - 1, phi = 2 * pi * Uniform(rng);
  const double s = std::sqrt(std::max(0.0, 1 - z * z));
  const Eigen::Vector3d axis(s * std::cos(phi), s * std::sin(phi), z);
  box.R_WB = Eigen::AngleAxisd(2 * pi * Uniform(rng), axis.normalized()).toRotationMatrix();
  return box;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

fcl::Transform3d ToFcl(const Obb& box) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.linear() = box.R_WB;
  X.translation() = box.p_WBo;
  return X;
}

// Keeps a result alive so that the timed calls are not optimised away.
volatile double g_sink = 0;

}  // namespace

std::vector<ObbPair> MakeRandomObbPairs(const RandomObbPairsOptions& options) {
  if (options.n < 0) throw Error("random OBB pairs: n must be >= 0 (got " + std::to_string(options.n) + ")");
  if (!(options.side_max >= 0) || !(options.offset_max >= 0))
    throw Error("random OBB pairs: side_max and offset_max must be >= 0");
  std::mt19937_64 rng(options.seed);
  std::vector<ObbPair> pairs(options.n);
  for (ObbPair& pair : pairs) {
    pair.a = RandomObb(rng, options);
    pair.b = RandomObb(rng, options);
  }
  return pairs;
}

ErrorStats CalcErrorStats(const std::vector<double>& errors) {
  ErrorStats s;
  s.n = static_cast<int>(errors.size());
  if (s.n == 0) return s;
  for (double e : errors) {
    s.e_max = std::max(s.e_max, e);
    s.e_mean += e;
  }
  s.e_mean /= s.n;
  double sum2 = 0;
  for (double e : errors) sum2 += (e - s.e_mean) * (e - s.e_mean);
  s.e_std = s.n > 1 ? std::sqrt(sum2 / (s.n - 1)) : 0;
  return s;
}

ObbAccuracy EvaluateObbAccuracy(const std::vector<ObbPair>& pairs, SatAxisSystems systems) {
  ObbAccuracy out;
  std::vector<double> e_min, e_max, e_adhoc;
  for (const ObbPair& pair : pairs) {
    const ObbDistance ours = CalcObbDistanceSat(pair.a, pair.b, systems);
    const ObbDistance exact = CalcObbDistanceExact(pair.a, pair.b);
    ObbPairSample s;
    s.d_min_exact = exact.d_min;
    s.d_min_approx = ours.d_min;
    s.d_max_exact = exact.d_max;
    s.d_max_approx = ours.d_max;
    s.d_max_adhoc = CalcObbMaxDistanceAdHoc(pair.a, pair.b, exact.d_min);
    s.overlap_exact = exact.overlap;
    s.overlap_approx = ours.overlap;
    out.samples.push_back(s);
    if (ours.overlap != exact.overlap) ++out.overlap_mismatches;
    if (exact.overlap) {
      ++out.colliding;
      continue;
    }
    e_min.push_back(std::abs(s.d_min_approx - s.d_min_exact) / s.d_min_exact);
    e_max.push_back(std::abs(s.d_max_approx - s.d_max_exact) / s.d_max_exact);
    e_adhoc.push_back(std::abs(s.d_max_adhoc - s.d_max_exact) / s.d_max_exact);
  }
  out.d_min_approx = CalcErrorStats(e_min);
  out.d_max_approx = CalcErrorStats(e_max);
  out.d_max_adhoc = CalcErrorStats(e_adhoc);
  return out;
}

ObbTimings TimeObbDistances(const std::vector<ObbPair>& pairs, int repeats) {
  if (repeats < 1) throw Error("OBB timing: repeats must be >= 1 (got " + std::to_string(repeats) + ")");
  using Clock = std::chrono::steady_clock;
  const size_t n = pairs.size();
  std::vector<fcl::Boxd> boxes_a, boxes_b;
  std::vector<fcl::Transform3d> X_WA(n), X_WB(n);
  boxes_a.reserve(n);
  boxes_b.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    boxes_a.emplace_back(2 * pairs[k].a.half);
    boxes_b.emplace_back(2 * pairs[k].b.half);
    X_WA[k] = ToFcl(pairs[k].a);
    X_WB[k] = ToFcl(pairs[k].b);
  }
  fcl::DistanceRequestd distance_request;
  distance_request.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionRequestd collision_request;

  auto per_pair_ns = [n](Clock::time_point start) {
    return std::chrono::duration<double, std::nano>(Clock::now() - start).count() /
           static_cast<double>(std::max<size_t>(n, 1));
  };
  std::vector<double> overlap, sat, thesis, fcl_distance, fcl_collide, corners;
  for (int r = 0; r < repeats; ++r) {
    double sink = 0;
    Clock::time_point start = Clock::now();
    for (const ObbPair& p : pairs) sink += CalcObbOverlap(p.a, p.b) ? 1 : 0;
    overlap.push_back(per_pair_ns(start));

    start = Clock::now();
    for (const ObbPair& p : pairs) {
      const ObbDistance d = CalcObbDistanceSat(p.a, p.b);
      sink += d.d_min + d.d_max;
    }
    sat.push_back(per_pair_ns(start));

    start = Clock::now();
    for (const ObbPair& p : pairs) {
      const ObbDistance d = CalcObbDistanceSat(p.a, p.b, SatAxisSystems::kThesis);
      sink += d.d_min + d.d_max;
    }
    thesis.push_back(per_pair_ns(start));

    start = Clock::now();
    for (size_t k = 0; k < n; ++k) {
      fcl::DistanceResultd result;
      fcl::distance(&boxes_a[k], X_WA[k], &boxes_b[k], X_WB[k], distance_request, result);
      sink += result.min_distance;
    }
    fcl_distance.push_back(per_pair_ns(start));

    start = Clock::now();
    for (size_t k = 0; k < n; ++k) {
      fcl::CollisionResultd result;
      fcl::collide(&boxes_a[k], X_WA[k], &boxes_b[k], X_WB[k], collision_request, result);
      sink += result.isCollision() ? 1 : 0;
    }
    fcl_collide.push_back(per_pair_ns(start));

    start = Clock::now();
    for (const ObbPair& p : pairs) sink += CalcObbMaxDistanceExact(p.a, p.b);
    corners.push_back(per_pair_ns(start));
    g_sink = g_sink + sink;
  }
  ObbTimings t;
  t.pairs = static_cast<int>(n);
  t.repeats = repeats;
  t.sat_overlap_ns = Median(overlap);
  t.sat_distance_ns = Median(sat);
  t.sat_thesis_ns = Median(thesis);
  t.fcl_distance_ns = Median(fcl_distance);
  t.fcl_collide_ns = Median(fcl_collide);
  t.corner_d_max_ns = Median(corners);
  return t;
}

}  // namespace clampsim::clamp
