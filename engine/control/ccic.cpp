#include "control/ccic.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "common/format.h"

namespace clampsim::control {
namespace {

std::string Str(double v) { return FormatExact(v); }

void CheckPositive(const Eigen::VectorXd& v, const char* name, const std::string& context) {
  for (int i = 0; i < v.size(); ++i) {
    if (!(v(i) > 0) || !std::isfinite(v(i))) {
      throw Error(context + ": " + name + " must be positive definite (diagonal entries > 0), got " +
                  name + "[" + std::to_string(i + 1) + "] = " + Str(v(i)));
    }
  }
}

}  // namespace

void ValidateImpedance(const ImpedanceParams& p, const std::string& context) {
  const long n = p.K.size();
  if (n < 1 || n > 3) {
    throw Error(context + ": K must have 1 to 3 entries, got " + std::to_string(n));
  }
  if (p.D.size() != n || p.Lambda_d.size() != n) {
    throw Error(context + ": K, D and Lambda_d must have the same size (got " + std::to_string(n) +
                ", " + std::to_string(p.D.size()) + ", " + std::to_string(p.Lambda_d.size()) + ")");
  }
  CheckPositive(p.K, "K", context);
  CheckPositive(p.D, "D", context);
  CheckPositive(p.Lambda_d, "Lambda_d", context);
  if (!(p.f_max > 0) || !std::isfinite(p.f_max)) {
    throw Error(context + ": f_max must be > 0 N, got " + Str(p.f_max));
  }
  if (!(p.v_max_cap > 0)) throw Error(context + ": v_max must be > 0 m/s, got " + Str(p.v_max_cap));
}

double SaturationFactor(double v_d, double v_max) {
  const double speed = std::abs(v_d);
  return speed > v_max ? v_max / speed : 1.0;
}

Eigen::VectorXd CalcSaturatedSpringDamper(const ImpedanceParams& p, const Eigen::VectorXd& e_P,
                                          const Eigen::VectorXd& v_P, double* nu) {
  Eigen::VectorXd f_s_P = p.K.cwiseProduct(e_P) + p.D.cwiseProduct(v_P);
  const double v_d = -p.K(0) / p.D(0) * e_P(0);
  const double v_max = std::min(p.f_max / p.D(0), p.v_max_cap);
  const double factor = SaturationFactor(v_d, v_max);
  f_s_P(0) = p.D(0) * (v_P(0) - factor * v_d);
  if (nu) *nu = factor;
  return f_s_P;
}

Eigen::VectorXd CalcCcicAcceleration(const ImpedanceParams& p, const Eigen::MatrixXd& R_PW,
                                     const Eigen::VectorXd& e_W, const Eigen::VectorXd& v_W,
                                     const Eigen::VectorXd& f_ext_W, double* nu) {
  const Eigen::VectorXd f_s_P = CalcSaturatedSpringDamper(p, R_PW * e_W, R_PW * v_W, nu);
  return R_PW.transpose() * (-f_s_P + R_PW * f_ext_W).cwiseQuotient(p.Lambda_d);  // (2.71)
}

Eigen::VectorXd CalcCcicForce(const ImpedanceParams& p, const Eigen::MatrixXd& R_PW,
                              const CartesianState& s, const Eigen::VectorXd& x_d_W, double* nu) {
  const Eigen::VectorXd a_W = CalcCcicAcceleration(p, R_PW, s.p_W - x_d_W, s.v_W, s.f_ext_W, nu);
  return s.Lambda * a_W - s.f_ext_W;
}

}  // namespace clampsim::control
