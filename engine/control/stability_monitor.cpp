#include "control/stability_monitor.h"

#include "control/alignment.h"

namespace clampsim::control {

StabilityReport CheckStability(const ImpedanceParams& p, const Eigen::VectorXd& e_W,
                               const Eigen::VectorXd& e_dot_W) {
  StabilityReport r;
  const int n = static_cast<int>(e_W.size());
  const double D1 = p.D(0);
  r.ok_2_54 = 2 * D1 > 0;
  const double e_norm = e_W.norm();
  if (n < 2) return r;
  if (e_norm > 0) {
    // The error seen in its own frame E (x-axis along e), as in (2.49).
    const Eigen::MatrixXd R_EW = UpdatePrincipalFrame(Eigen::MatrixXd::Identity(n, n), e_W);
    const Eigen::VectorXd e_dot_E = R_EW * e_dot_W;
    r.w_E(2) = e_dot_E(1) / e_norm;
    if (n == 3) r.w_E(1) = e_dot_E(2) / e_norm;
  }
  const double D2 = p.D(1);
  const double a12 = r.w_E(2) * (p.Lambda_d(0) - p.Lambda_d(1));
  r.margin_2_55 = 4 * D1 * D2 - a12 * a12;
  r.ok_2_55 = r.margin_2_55 > 0;
  if (n < 3) return r;
  const double D3 = p.D(2);
  const double a13 = r.w_E(1) * (p.Lambda_d(0) - p.Lambda_d(2));
  r.margin_2_56 = 4 * D1 * D2 * D3 - D2 * a13 * a13 - D3 * a12 * a12;
  r.ok_2_56 = r.margin_2_56 > 0;
  return r;
}

}  // namespace clampsim::control
