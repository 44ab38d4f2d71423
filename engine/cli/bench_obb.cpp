// `clampsim bench obb`: the SAT distance approximation (thesis Alg. 3) against FCL's box-box
// distance, on the thesis' 10000 random OBB pairs (Sec. 3.1.1), side by side in one process.
#include <cstdio>

#include "cli/bench.h"
#include "clamp/obb_evaluation.h"

namespace clampsim::cli {

int RunObbBenchmark() {
  const clamp::RandomObbPairsOptions options;  // the thesis' distribution, seed 1
  const std::vector<clamp::ObbPair> pairs = clamp::MakeRandomObbPairs(options);
  const int repeats = 11;
  const clamp::ObbTimings t = clamp::TimeObbDistances(pairs, repeats);
  const clamp::ObbAccuracy accuracy = clamp::EvaluateObbAccuracy(pairs);

  std::printf("benchmark obb: %d random OBB pairs (sides U[0, %g], centres U[0, %g], seed %llu),\n",
              t.pairs, options.side_max, options.offset_max,
              static_cast<unsigned long long>(options.seed));
  std::printf("median of %d interleaved passes over all pairs, ns per pair\n\n", repeats);
  std::printf("%-52s %10s %9s\n", "method", "ns/pair", "vs ours");
  const double ours = t.sat_distance_ns;
  auto row = [ours](const char* name, double ns) {
    std::printf("%-52s %10.1f %9.2f\n", name, ns, ns / ours);
  };
  row("ours: SAT d~min + d~max (default axis systems)", t.sat_distance_ns);
  row("ours: SAT d~min + d~max (Algorithm 3 single system)", t.sat_thesis_ns);
  row("ours: SAT overlap test (15 axes)", t.sat_overlap_ns);
  row("FCL 0.7: distance, box-box, libccd GJK", t.fcl_distance_ns);
  row("FCL 0.7: collide, box-box", t.fcl_collide_ns);
  row("exact d_max: corner enumeration (A.1)", t.corner_d_max_ns);
  std::printf("\naccuracy on the %d separated pairs (e_mean / e_max): d~min %.4f / %.4f, "
              "d~max %.4f / %.4f\n",
              accuracy.d_min_approx.n, accuracy.d_min_approx.e_mean, accuracy.d_min_approx.e_max,
              accuracy.d_max_approx.e_mean, accuracy.d_max_approx.e_max);
  std::printf("overlap test vs FCL collide: %d disagreements on %d pairs\n\n",
              accuracy.overlap_mismatches, t.pairs);
  std::printf("sat_ns_per_pair: %.1f\n", t.sat_distance_ns);
  std::printf("fcl_ns_per_pair: %.1f\n", t.fcl_distance_ns);
  std::printf("speedup_vs_fcl: %.2f\n", t.fcl_distance_ns / t.sat_distance_ns);
  return 0;
}

}  // namespace clampsim::cli
