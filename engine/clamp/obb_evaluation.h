#pragma once
// The thesis' evaluation of the OBB distance approximation (Sec. 3.1.1, Tables 3.1 and 3.2):
// random OBB pairs, relative errors against the exact references, and timings of ours vs FCL
// measured side by side on the same pairs.
#include <cstdint>
#include <vector>

#include "clamp/obb.h"
#include "clamp/obb_distance.h"

namespace clampsim::clamp {

struct ObbPair {
  Obb a, b;
};

// Sec. 3.1.1: side lengths i.i.d. U[0, side_max], centre coordinates i.i.d. U[0, offset_max],
// each box rotated by an angle U[0, 2 pi) about an axis uniform on the unit sphere. The same
// options give the same pairs on every platform (own uniform generator on std::mt19937_64).
struct RandomObbPairsOptions {
  int n = 10000;
  uint64_t seed = 1;
  double side_max = 50;
  double offset_max = 100;
};
std::vector<ObbPair> MakeRandomObbPairs(const RandomObbPairsOptions& options);

// (3.2)-(3.4) over n relative errors e = |x - x_gt| / x_gt.
struct ErrorStats {
  int n = 0;
  double e_max = 0, e_mean = 0, e_std = 0;
};
ErrorStats CalcErrorStats(const std::vector<double>& errors);

struct ObbPairSample {
  double d_min_exact = 0, d_min_approx = 0;
  double d_max_exact = 0, d_max_approx = 0, d_max_adhoc = 0;
  bool overlap_exact = false, overlap_approx = false;
};

// Table 3.1. Colliding pairs (FCL's collide) are left out of the error statistics; the ad-hoc
// d_max (3.1) is built on the exact d_min, as in the thesis.
struct ObbAccuracy {
  std::vector<ObbPairSample> samples;  // one per pair, in order
  int colliding = 0;
  int overlap_mismatches = 0;  // pairs where our SAT test and FCL's collide disagree
  ErrorStats d_min_approx, d_max_approx, d_max_adhoc;
};
ObbAccuracy EvaluateObbAccuracy(const std::vector<ObbPair>& pairs,
                                SatAxisSystems systems = SatAxisSystems::kBest);

// Table 3.2: mean time per pair, ns, each the median over `repeats` interleaved passes over
// all pairs. FCL's shapes and transforms are built before timing, as are ours.
struct ObbTimings {
  int pairs = 0, repeats = 0;
  double sat_overlap_ns = 0;   // CalcObbOverlap
  double sat_distance_ns = 0;  // CalcObbDistanceSat: d~min and d~max
  double sat_thesis_ns = 0;    // the same with SatAxisSystems::kThesis (Algorithm 3 as published)
  double fcl_distance_ns = 0;  // fcl::distance, libccd GJK (FCL's default solver)
  double fcl_collide_ns = 0;   // fcl::collide
  double corner_d_max_ns = 0;  // exact d_max by corner enumeration
};
ObbTimings TimeObbDistances(const std::vector<ObbPair>& pairs, int repeats);

}  // namespace clampsim::clamp
