#pragma once
// The compliant contact law (thesis Sec. 2.2.1: the environment as a spring k_e): a normal force
// from penetration depth and its rate, Hunt-Crossley style, f_n = k d^n (1 + c ddot), with the
// linear case n = 1 giving the ISO/TS 15066 effective spring F = k_eff * compression; and
// regularized Coulomb friction. Geometry (depth, normal, point) comes from the collision module.
#include <string>

#include <Eigen/Core>

namespace clampsim::contact {

struct Material {
  double stiffness = 1e5;    // k, N/m^exponent (N/m for the linear law)
  double exponent = 1.0;     // n: 1 linear (k_eff), 1.5 Hertz-like
  double dissipation = 0.0;  // Hunt-Crossley c, s/m: f_n = k d^n (1 + c ddot)
  double friction = 0.5;     // Coulomb coefficient mu
  // Throws clampsim::Error naming `where` and the field for non-finite or out-of-range values.
  void Validate(const std::string& where) const;
};

// The material of a touching pair. Two power-law springs in series with the same exponent n
// combine exactly to k = (k_a^(-1/n) + k_b^(-1/n))^(-n) (for n = 1: k_a k_b / (k_a + k_b)); with
// different exponents the softer body's law is used. Dissipation is weighted toward the softer
// body, c = (c_a k_b + c_b k_a) / (k_a + k_b); friction is 2 mu_a mu_b / (mu_a + mu_b).
Material Combine(const Material& a, const Material& b);

// f_n = k d^n (1 + c ddot) for depth d > 0, never pulling (>= 0). depth_rate > 0 is approach.
double CalcNormalForce(const Material& m, double depth, double depth_rate);

// Regularized Coulomb friction on a sliding velocity v_t (tangential, m/s):
// f_t = -mu f_n v_t / sqrt(|v_t|^2 + v_slip^2), smooth and bounded by mu f_n.
Eigen::Vector3d CalcFrictionForce(double mu, double f_n, const Eigen::Vector3d& v_t,
                                  double v_slip);

}  // namespace clampsim::contact
