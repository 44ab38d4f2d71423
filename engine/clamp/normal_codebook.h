#pragma once
// The codebook of unit vectors that sample normals are quantized against (thesis Sec. 2.2.4,
// Fig. 2.26b), with the same / opposite half-sphere index sets of eq. 2.86 as bit masks, so the
// normal early-outs (2.87-2.88) become set operations on a node's histogram.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace clampsim::clamp {

constexpr int kMaxCodes = 128;

// A set of code indices, bit i for code i.
struct CodeSet {
  std::array<std::uint64_t, 2> bits{0, 0};
  void Insert(int i) { bits[i >> 6] |= std::uint64_t{1} << (i & 63); }
  bool Contains(int i) const { return (bits[i >> 6] >> (i & 63)) & 1; }
  // True when every member of this set is also in `other`.
  bool SubsetOf(const CodeSet& other) const {
    return (bits[0] & ~other.bits[0]) == 0 && (bits[1] & ~other.bits[1]) == 0;
  }
  bool operator==(const CodeSet& o) const { return bits == o.bits; }
};

class NormalCodebook {
 public:
  // `size` near-uniform directions on a Fibonacci sphere (1 <= size <= kMaxCodes; throws
  // clampsim::Error naming 'codebook size' otherwise).
  explicit NormalCodebook(int size = 100);

  int size() const { return static_cast<int>(codes_.size()); }
  const Eigen::Vector3d& code(int i) const { return codes_[i]; }
  // The nearest code (largest dot product) to a direction; ties go to the lower index.
  int Quantize(const Eigen::Vector3d& n) const;
  // {j : v_i . v_j > 0} and {k : v_i . v_k < 0} of eq. 2.86.
  const CodeSet& same_half(int i) const { return same_[i]; }
  const CodeSet& opposite_half(int i) const { return opposite_[i]; }

 private:
  std::vector<Eigen::Vector3d> codes_;
  std::vector<CodeSet> same_, opposite_;
};

}  // namespace clampsim::clamp
