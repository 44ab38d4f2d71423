#pragma once
// Clamping Conscious Impedance Control (thesis Sec. 2.1.6): velocity saturation (2.20-2.22),
// the rotated impedance (2.31-2.34) in the principal frame P, and the control force with
// inertia shaping (2.69, 2.71) whose spring/damper force f_s is saturated in the principal
// direction (2.72-2.73). Plant independent: it sees a CartesianState only.
#include <limits>
#include <string>

#include <Eigen/Core>

#include "control/cartesian_plant.h"

namespace clampsim::control {

// Diagonal impedance in the principal frame P (first axis = principal direction p):
// stiffness K (N/m), damping D (Ns/m), desired inertia Lambda_d (kg), and the force limit.
struct ImpedanceParams {
  Eigen::VectorXd K, D, Lambda_d;
  double f_max = 100;  // N
  // An upper bound on the v_max of (2.73), m/s: the approach-speed cap of dynamic situations.
  // The caller lifts it (infinity) in quasi-steady state, so the steady force still reaches
  // f_max (as the comparative law's bound, Fig. 3.35's caption).
  double v_max_cap = std::numeric_limits<double>::infinity();
};
// Throws clampsim::Error naming `context`, the parameter and the value unless K, D and
// Lambda_d have the same size 1..3 and are positive definite, and f_max > 0.
void ValidateImpedance(const ImpedanceParams& params, const std::string& context);

// The velocity saturation factor of (2.20)/(2.73): nu = min(1, v_max / |v_d|).
double SaturationFactor(double v_d, double v_max);

// (2.72-2.73): the spring/damper force in P, saturated in the principal direction, for the
// pose error e_P = R_PW (x - x_d) and velocity v_P = R_PW xdot:
//   f_s,1 = D_1 (v_1 - nu v_d,1),  v_d,1 = -K_1/D_1 e_1,  v_max = min(f_max / D_1, v_max_cap);
//   f_s,i = K_i e_i + D_i v_i      (i > 1).
// So |K_1 e_1| is replaced by f_max where it is larger (2.19-2.22). `nu` may be null.
Eigen::VectorXd CalcSaturatedSpringDamper(const ImpedanceParams& params,
                                          const Eigen::VectorXd& e_P, const Eigen::VectorXd& v_P,
                                          double* nu = nullptr);

// (e_W, v_W, f_ext_W, R_PW) => the commanded acceleration of (2.71) in W,
//   a = R^T Lambda_d^-1 (-f_s + R f_ext),
// the one CCIC core of the point-mass plants and the robot.
Eigen::VectorXd CalcCcicAcceleration(const ImpedanceParams& params, const Eigen::MatrixXd& R_PW,
                                     const Eigen::VectorXd& e_W, const Eigen::VectorXd& v_W,
                                     const Eigen::VectorXd& f_ext_W, double* nu = nullptr);

// (state, R_PW, x_d) => f_cmd_W, the force the actuator must add. (2.71) without the
// J-dot term (zero for point masses; left out on the robot, 2.75):
//   f_tau = Lambda R^T Lambda_d^-1 (-f_s + R f_ext),
// and the external force is cancelled first (2.65), so f_cmd = f_tau - f_ext. With an exact
// plant the closed loop is Lambda_d R xddot + f_s = R f_ext (2.70 with f_s for K e + D xdot).
Eigen::VectorXd CalcCcicForce(const ImpedanceParams& params, const Eigen::MatrixXd& R_PW,
                              const CartesianState& state, const Eigen::VectorXd& x_d_W,
                              double* nu = nullptr);

}  // namespace clampsim::control
