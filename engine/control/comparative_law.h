#pragma once
// The comparative control law of thesis Sec. 3.2.2 (3.10): an impedance without inertia
// shaping and without cancelling the external force,
//   f_tau = -R^T K R e - R^T D R xdot = -(K_R e + D_R xdot),
// with a velocity saturation per coordinate direction (3.17) that keeps the steady-state
// spring force within the share of f_max each direction carries (3.14-3.16):
//   f_i     = D_R,ii (xdot_i - nu_i xdot_d,i),        xdot_d = D_R^-1 K_R (-e),
//   nu_i    = min(1, v_max,i / |xdot_d|),           v_max,i = f_lim,i / D_R,ii,
//   f_lim   = f_max |f_c| / ||f_c||  (per component) in contact; f_max / sqrt(s) out of it,
// and f_cmd = -f. At rest |f_i| <= f_lim,i, so ||f|| <= f_max. In dynamic phases v_max,i is
// also capped by `v_max_dynamic`; the cap is lifted in quasi-steady state (|xdot| <
// `v_quasi_static`), where the contact force must reach its limit (Fig. 3.35).
// (v_max,i = f_lim,i / D_R,ii reads the print's D_R^-1 f_lim with the diagonal of D_R, the
// reading under which (3.15) holds.)
#include <limits>
#include <string>

#include <Eigen/Core>

#include "control/cartesian_plant.h"

namespace clampsim::control {

struct ComparativeParams {
  Eigen::VectorXd K, D;  // diagonal stiffness (N/m) and damping (Ns/m) in the frame R
  double f_max = 100;    // N
  double v_max_dynamic = std::numeric_limits<double>::infinity();  // m/s
  double v_quasi_static = 0.01;  // m/s
  double contact_force = 1;      // N: a smaller measured force counts as no contact
};
void ValidateComparative(const ComparativeParams& params, const std::string& context);

struct ComparativeTerms {
  Eigen::VectorXd f_lim, v_max, nu;
};

// (state with measured f_ext = f_c, R_PW, x_d) => f_cmd_W.
Eigen::VectorXd CalcComparativeForce(const ComparativeParams& params, const Eigen::MatrixXd& R_PW,
                                     const CartesianState& state, const Eigen::VectorXd& x_d_W,
                                     ComparativeTerms* terms = nullptr);

}  // namespace clampsim::control
