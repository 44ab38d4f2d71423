#include "contact/contact_law.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/format.h"

namespace clampsim::contact {
namespace {

void Check(bool ok, const std::string& where, const char* field, double value,
           const char* expected) {
  if (ok) return;
  const std::string shown = FormatExact(value);
  throw Error(where + ": " + field + " = " + shown + " is invalid: expected " + expected);
}

}  // namespace

void Material::Validate(const std::string& where) const {
  Check(std::isfinite(stiffness) && stiffness > 0, where, "stiffness", stiffness,
        "a positive finite stiffness in N/m^exponent");
  Check(std::isfinite(exponent) && exponent >= 1 && exponent <= 3, where, "exponent", exponent,
        "a number in [1, 3]");
  Check(std::isfinite(dissipation) && dissipation >= 0, where, "dissipation", dissipation,
        "a finite dissipation >= 0 in s/m");
  Check(std::isfinite(friction) && friction >= 0, where, "friction", friction,
        "a finite friction coefficient >= 0");
}

Material Combine(const Material& a, const Material& b) {
  Material m;
  if (a.exponent == b.exponent) {
    const double n = a.exponent;
    m.exponent = n;
    m.stiffness = std::pow(std::pow(a.stiffness, -1 / n) + std::pow(b.stiffness, -1 / n), -n);
  } else {
    const Material& softer = a.stiffness <= b.stiffness ? a : b;
    m.exponent = softer.exponent;
    m.stiffness = softer.stiffness;
  }
  m.dissipation =
      (a.dissipation * b.stiffness + b.dissipation * a.stiffness) / (a.stiffness + b.stiffness);
  m.friction = a.friction + b.friction > 0
                   ? 2 * a.friction * b.friction / (a.friction + b.friction)
                   : 0.0;
  return m;
}

double CalcNormalForce(const Material& m, double depth, double depth_rate) {
  if (!(depth > 0)) return 0;
  const double elastic = m.exponent == 1.0 ? m.stiffness * depth
                                           : m.stiffness * std::pow(depth, m.exponent);
  // Hunt-Crossley: the damping scales with the elastic force, so the force is continuous at
  // first touch; clamped at zero so a separating contact never pulls.
  return std::max(0.0, elastic * (1 + m.dissipation * depth_rate));
}

Eigen::Vector3d CalcFrictionForce(double mu, double f_n, const Eigen::Vector3d& v_t,
                                  double v_slip) {
  const double speed2 = v_t.squaredNorm();
  if (speed2 == 0 || f_n <= 0 || mu <= 0) return Eigen::Vector3d::Zero();
  return -mu * f_n / std::sqrt(speed2 + v_slip * v_slip) * v_t;
}

Eigen::Vector3d CalcStictionForce(double mu, double f_n, const Eigen::Vector3d& s_t,
                                  const Eigen::Vector3d& v_t, double k_t, double c_t) {
  if (f_n <= 0 || mu <= 0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d f_t = -(k_t * s_t + c_t * v_t);
  const double limit = mu * f_n, norm2 = f_t.squaredNorm();
  return norm2 > limit * limit ? Eigen::Vector3d(f_t * (limit / std::sqrt(norm2))) : f_t;
}

void CalcStictionGains(const Material& m, double depth, double ratio, double min_stretch,
                       double* k_t, double* c_t) {
  if (!(depth > 0)) {
    *k_t = *c_t = 0;
    return;
  }
  // The stretch before slip, mu d / (n ratio), at least min_stretch.
  if (min_stretch > 0) ratio = std::min(ratio, m.friction * depth / (m.exponent * min_stretch));
  const double power = m.exponent == 1.0 ? 1.0 : std::pow(depth, m.exponent - 1);
  *k_t = ratio * m.exponent * m.stiffness * power;
  // The normal law's damping ratio: c_t / c_n = sqrt(k_t / k_n).
  *c_t = std::sqrt(ratio) * m.dissipation * m.stiffness * power * depth;
}

}  // namespace clampsim::contact
