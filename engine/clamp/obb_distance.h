#pragma once
// Distances between two OBBs: the separating-axis overlap test (thesis 2.3, 2.89-2.103), the
// SAT distance approximation of Algorithm 3 (2.5-2.8, 2.98-2.107), the ad-hoc maximum
// distance (3.1), and exact references (FCL's GJK for d_min, corner enumeration for d_max,
// Appendix A.1). Boxes are taken as given: check user input with CheckObb first.
#include "clamp/obb.h"

namespace clampsim::clamp {

struct ObbDistance {
  double d_min = 0;      // minimum distance, m (0 when the boxes overlap)
  double d_max = 0;      // maximum distance between any two points of the boxes, m
  bool overlap = false;  // the boxes intersect (touching counts as intersecting)
};

enum class ObbDistanceMethod {
  kSat,    // Algorithm 3: d~min <= d_min, d~max >= d_max; about 90 ns
  kExact,  // FCL's GJK (libccd) for d_min, corner enumeration for d_max; about 1 us
};

// The Boolean separating-axis test over the 15 axes, in A's frame. An axis separates only if
// the gap is strictly positive, so touching boxes overlap. Near-parallel edges: the absolute
// rotation entries of the 9 edge-edge axes are padded by a few ulps, so that a cross product
// of (almost) parallel edges, which is round-off, never separates.
bool CalcObbOverlap(const Obb& a, const Obb& b);

// Which perpendicular axis systems CalcObbDistanceSat evaluates.
enum class SatAxisSystems {
  kThesis,  // Algorithm 3 as published: the one system built on the biggest gap
  kBest,    // the default: both face systems, both systems (second axis a_i or b_j) on the
            // edge axis of biggest gap, and both on the edge axis of smallest d+; the best
            // bound of each kind wins (tighter, at about the same cost)
};

// Algorithm 3. Guarantees, up to round-off: d_min <= exact d_min, d_min == 0 exactly when the
// boxes overlap (then `overlap` is set), d_max >= exact maximum distance.
ObbDistance CalcObbDistanceSat(const Obb& a, const Obb& b,
                               SatAxisSystems systems = SatAxisSystems::kBest);

// The exact references. d_min from FCL's box-box distance with the libccd GJK solver (0 when
// FCL's box-box collide reports an intersection); d_max the largest of the 64 corner-to-corner
// distances (A.1: the farthest point of the Minkowski difference is a vertex).
ObbDistance CalcObbDistanceExact(const Obb& a, const Obb& b);
double CalcObbMinDistanceFcl(const Obb& a, const Obb& b);  // FCL distance only, -1 if colliding
double CalcObbMaxDistanceExact(const Obb& a, const Obb& b);

// Eq. 3.1: d_max = d_min + diagonal(A) + diagonal(B), an upper bound from a known d_min.
double CalcObbMaxDistanceAdHoc(const Obb& a, const Obb& b, double d_min);

ObbDistance CalcObbDistance(const Obb& a, const Obb& b, ObbDistanceMethod method);

namespace internal {
// Algorithm 3 as published (SatAxisSystems::kThesis).
ObbDistance CalcObbDistanceAlgorithm3(const Obb& a, const Obb& b);
}  // namespace internal

}  // namespace clampsim::clamp
