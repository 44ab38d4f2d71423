#pragma once
// Vector alignment (thesis App. B.2) and the principal frame P of the rotated impedance
// (2.31-2.35). R_PW maps a vector expressed in W into P, whose x-axis is the principal
// impedance direction p: R_PW p_W = x.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace clampsim::control {

inline Eigen::Matrix3d Skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}

// The rotation that takes the unit vector a onto the unit vector b (B.2):
// R = I + [w]x + [w]x^2 / (1 + c), w = a x b, c = a . b.
// The formula loses all precision as b -> -a (1 + c -> 0), so for c < 0 we first turn a onto
// -a by a half turn about an axis perpendicular to a and then align -a with b, where c > 0.
inline Eigen::Matrix3d AlignUnitVectors(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = a.dot(b);
  if (c >= 0) {
    const Eigen::Matrix3d S = Skew(a.cross(b));
    return Eigen::Matrix3d::Identity() + S + S * S / (1 + c);
  }
  // A half turn about a unit axis u perpendicular to a maps a to -a: R_half = 2 u u^T - I.
  // u is the coordinate axis least aligned with a, made perpendicular to it; for vectors in
  // the x-y plane that is z (ties go to the last axis), so planar alignments stay planar.
  int i_min = 0;
  for (int i = 1; i < 3; ++i) i_min = std::abs(a(i)) <= std::abs(a(i_min)) ? i : i_min;
  const Eigen::Vector3d axis = Eigen::Vector3d::Unit(i_min);
  const Eigen::Vector3d u = (axis - axis.dot(a) * a).normalized();
  const Eigen::Matrix3d R_half = 2 * u * u.transpose() - Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d S = Skew((-a).cross(b));
  return (Eigen::Matrix3d::Identity() + S + S * S / (1 - c)) * R_half;
}

// The principal frame for a new principal direction p_W (any length > 0) in n = 1..3
// dimensions, reached from the previous frame R_PW_prev by the smallest rotation (B.2:
// R_p(e1) = R(e0 -> e1) R_p(e0)), so that in 3-D the axes perpendicular to p do not spin.
// In 2-D the result is the planar rotation with first row p^T; in 1-D it is +-1.
inline Eigen::MatrixXd UpdatePrincipalFrame(const Eigen::MatrixXd& R_PW_prev,
                                            const Eigen::VectorXd& p_W) {
  const int n = static_cast<int>(p_W.size());
  if (n == 1) return Eigen::MatrixXd::Constant(1, 1, p_W(0) >= 0 ? 1.0 : -1.0);
  Eigen::Vector3d p3 = Eigen::Vector3d::Zero();
  p3.head(n) = p_W.normalized();
  Eigen::Matrix3d R3 = Eigen::Matrix3d::Identity();
  R3.topLeftCorner(n, n) = R_PW_prev;
  const Eigen::Vector3d p_P = R3 * p3;  // the new direction seen in the old frame
  const Eigen::Matrix3d R = AlignUnitVectors(p_P.normalized(), Eigen::Vector3d::UnitX()) * R3;
  return R.topLeftCorner(n, n);
}

}  // namespace clampsim::control
