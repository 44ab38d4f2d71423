#pragma once
// The compliant contact law (thesis Sec. 2.2.1: the environment as a spring k_e): a normal force
// from penetration depth and its rate, Hunt-Crossley style, f_n = k d^n (1 + c ddot), with the
// linear case n = 1 giving the ISO/TS 15066 effective spring F = k_eff * compression; and
// Coulomb friction, regularized or with elastic stiction. Geometry (depth, normal, point)
// comes from the collision module.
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

// Coulomb friction with elastic stiction: a tangential spring-damper on the stretch s_t of the
// contact since it stuck (tangential, m) and the sliding velocity v_t, capped at the Coulomb
// limit: f_t = -(k_t s_t + c_t v_t), scaled down to |f_t| = mu f_n where it would exceed it.
// A stuck contact holds without creeping, and the force is no stiffer than k_t and c_t.
Eigen::Vector3d CalcStictionForce(double mu, double f_n, const Eigen::Vector3d& s_t,
                                  const Eigen::Vector3d& v_t, double k_t, double c_t);

// The tangential stiffness and damping of a stuck contact of material m at depth d > 0: the
// normal law's stiffness times `ratio`, k_t = ratio dF/dd = ratio n k d^(n-1), and its
// Hunt-Crossley damping coefficient at that depth times sqrt(ratio), c_t = sqrt(ratio) c k d^n,
// so that the stiction spring is damped at the normal contact's damping ratio (c_t / c_n =
// sqrt(k_t / k_n), as the Hertz-Mindlin law of discrete-element codes damps both directions
// with one restitution coefficient, e.g. LIGGGHTS' gamma_t / gamma_n = sqrt(S_t / S_n)). A
// stuck contact slips after a stretch of mu d / (n ratio). Where tissue touches (a body part or
// a human segment) the ratio is the tissue's own: an elastic contact on an incompressible solid
// has tangential over normal stiffness 2(1 - nu) / (2 - nu) = 2/3 at nu = 0.5 (Mindlin 1949;
// Johnson, Contact Mechanics, 1985, Sec. 7.2), so skin shears by about the depth before it
// slips. Between two hard bodies (a link on the wall) the ratio is a penalty, 10, so that the
// stuck contact barely creeps (ContactOptions; engine/contact/README.md "Friction" has the
// measurements of both).
// A light contact slips no sooner than after `min_stretch` (m, 0: no floor): where
// mu d / (n ratio) is shorter, the ratio falls to mu d / (n min_stretch) in both gains, so
// k_t = mu k d^n / min_stretch (the elastic Coulomb limit over the stretch). Real contacts
// stick over a finite presliding displacement; without the floor a 2 N touch of tissue
// (d = 15 um) would slip after 0.8 um, with a tangential spring of 1.3e6 N/m whatever the load
// (README "Friction": on a hand about its wrist, a 1 kHz mode).
void CalcStictionGains(const Material& m, double depth, double ratio, double min_stretch,
                       double* k_t, double* c_t);

}  // namespace clampsim::contact
