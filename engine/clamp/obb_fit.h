#pragma once
// A tight OBB around a point set (thesis Sec. 2.2.3): PCA axes as the start, then a pattern
// search over rotations that keeps the smallest box, as the thesis' rotation sampling does.
#include <vector>

#include <Eigen/Core>

#include "clamp/obb.h"

namespace clampsim::clamp {

// The box contains every point (to round-off: extents are taken over all points in the final
// frame). Deterministic. Throws clampsim::Error if `points` is empty or not finite.
Obb FitObb(const std::vector<Eigen::Vector3d>& points_W);

// Box volume, m^3.
double ObbVolume(const Obb& box);

}  // namespace clampsim::clamp
