#include "control/comparative_law.h"

#include <cmath>

#include "common/error.h"
#include "control/ccic.h"

namespace clampsim::control {

void ValidateComparative(const ComparativeParams& p, const std::string& context) {
  ImpedanceParams as_impedance;
  as_impedance.K = p.K;
  as_impedance.D = p.D;
  as_impedance.Lambda_d = Eigen::VectorXd::Ones(p.K.size());
  as_impedance.f_max = p.f_max;
  ValidateImpedance(as_impedance, context);
  if (!(p.v_max_dynamic > 0)) throw Error(context + ": v_max_dynamic must be > 0 m/s");
  if (!(p.v_quasi_static >= 0)) throw Error(context + ": v_quasi_static must be >= 0 m/s");
}

Eigen::VectorXd CalcComparativeForce(const ComparativeParams& p, const Eigen::MatrixXd& R_PW,
                                     const CartesianState& s, const Eigen::VectorXd& x_d_W,
                                     ComparativeTerms* terms) {
  const long n = s.p_W.size();
  const Eigen::VectorXd e_R = R_PW * (s.p_W - x_d_W);
  const Eigen::VectorXd v_R = R_PW * s.v_W;
  const Eigen::VectorXd v_d = -p.K.cwiseQuotient(p.D).cwiseProduct(e_R);  // (3.17)
  const double f_c = s.f_ext_W.norm();
  const Eigen::VectorXd f_lim =
      p.split_by_contact && f_c > 0
          ? Eigen::VectorXd(p.f_max / f_c * (R_PW * s.f_ext_W).cwiseAbs())
          : Eigen::VectorXd::Constant(n, p.f_max / std::sqrt(double(n)));
  Eigen::VectorXd v_max = f_lim.cwiseQuotient(p.D);
  if (s.v_W.norm() >= p.v_quasi_static) v_max = v_max.cwiseMin(p.v_max_dynamic);
  const double speed_d = v_d.norm();
  Eigen::VectorXd nu(n), f_R(n);
  for (long i = 0; i < n; ++i) {
    nu(i) = speed_d > v_max(i) ? v_max(i) / speed_d : 1.0;
    f_R(i) = p.D(i) * (v_R(i) - nu(i) * v_d(i));
  }
  if (terms) *terms = {f_lim, v_max, nu};
  return -(R_PW.transpose() * f_R);
}

}  // namespace clampsim::control
