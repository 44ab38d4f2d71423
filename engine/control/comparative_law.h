#pragma once
// The comparative control law of thesis Sec. 3.2.2 (3.10): an impedance without inertia
// shaping and without cancelling the external force,
//   f_tau = -R^T K R e - R^T D R xdot = -(K_R e + D_R xdot),
// with the velocity saturation (3.17) per axis of the frame R (K, D diagonal there), after
// (2.72) for every axis i, in R coordinates (e_R = R e, xdot_R = R xdot, f_c,R = R f_c):
//   f_R,i   = D_i (xdot_R,i - nu_i xdot_d,i),        xdot_d = D^-1 K (-e_R),
//   nu_i    = min(1, v_max,i / ||xdot_d||),          v_max,i = f_lim,i / D_i,
//   f_lim   = f_max |f_c,R| / ||f_c|| (per axis) with `split_by_contact`, else f_max / sqrt(s),
// and f_tau = -R^T f_R. Below the limits (every nu_i = 1) that is exactly -(K_R e + D_R xdot)
// with the full matrices; at rest |f_R,i| <= f_lim,i, so ||f|| <= f_max (3.14-3.16). In
// dynamic phases v_max,i is also capped by `v_max_dynamic`; the cap is lifted in quasi-steady
// state (||xdot|| < `v_quasi_static`), where the contact force must reach its limit (Fig. 3.35).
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
  // f_lim split by the measured f_c (3.15, 3.17) when true, f_max / sqrt(s) on every axis
  // (the thesis' no-contact and non-clamping rule, Sec. 3.2.3) when false.
  bool split_by_contact = false;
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
