#include "clamp/normal_codebook.h"

#include <cmath>
#include <string>

#include "common/error.h"

namespace clampsim::clamp {

NormalCodebook::NormalCodebook(int size) {
  if (size < 1 || size > kMaxCodes)
    throw Error("codebook size must be in [1, " + std::to_string(kMaxCodes) + "], got " +
                std::to_string(size));
  // Fibonacci sphere: equal-area latitude bands, golden-angle longitudes.
  const double golden = std::acos(-1.0) * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < size; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / size;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    codes_.emplace_back(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
  }
  same_.resize(size);
  opposite_.resize(size);
  for (int i = 0; i < size; ++i)
    for (int j = 0; j < size; ++j) {
      const double c = codes_[i].dot(codes_[j]);
      if (c > 0.0) same_[i].Insert(j);
      if (c < 0.0) opposite_[i].Insert(j);
    }
}

int NormalCodebook::Quantize(const Eigen::Vector3d& n) const {
  int best = 0;
  double best_dot = -INFINITY;
  for (int i = 0; i < size(); ++i) {
    const double c = codes_[i].dot(n);
    if (c > best_dot) {
      best_dot = c;
      best = i;
    }
  }
  return best;
}

}  // namespace clampsim::clamp
