#pragma once
// What a collaborative zone lets the clamp monitor assume (thesis Sec. 2.1.1, Table 3.3): the
// body parts it may hold, reduced to the smallest size_min, the largest size_max and the
// smallest f_max. One type for the scene (zones and items) and the clamp identification.
#include <algorithm>

namespace clampsim {

struct ZoneLimits {
  double size_min = 0, size_max = 0;  // m; size_max = 0: no body part can be there
  double f_max = 0;                   // N
  bool empty() const { return !(size_max > 0); }
};

// The worst case of two sets of items or zones: the smallest size_min, the largest size_max
// and the smallest f_max. An empty side (no body part) leaves the other unchanged.
inline ZoneLimits CombineZoneLimits(const ZoneLimits& a, const ZoneLimits& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.size_min, b.size_min), std::max(a.size_max, b.size_max),
          std::min(a.f_max, b.f_max)};
}

}  // namespace clampsim
