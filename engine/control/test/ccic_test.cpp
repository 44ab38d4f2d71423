#include "control/ccic.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "common/error.h"
#include "control/principal_direction.h"

namespace clampsim::control {
namespace {

ImpedanceParams Table35() {
  ImpedanceParams p;
  p.K = Eigen::Vector2d(200, 1e3);
  p.D = Eigen::Vector2d(89.4, 200);
  p.Lambda_d = Eigen::Vector2d(10, 10);
  p.f_max = 100;
  return p;
}

// Tests that the saturated spring (2.72-2.73) equals K e in the principal direction below
// the limit and exactly f_max above it, while the other directions stay linear.
TEST(Ccic, SaturatesOnlyThePrincipalSpring) {
  const ImpedanceParams p = Table35();
  double nu = 0;
  Eigen::VectorXd f = CalcSaturatedSpringDamper(p, Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d::Zero(), &nu);
  EXPECT_DOUBLE_EQ(nu, 1);
  EXPECT_NEAR(f(0), 20, 1e-12);
  EXPECT_NEAR(f(1), 200, 1e-12);
  f = CalcSaturatedSpringDamper(p, Eigen::Vector2d(-2, 0.2), Eigen::Vector2d(0.5, -0.1), &nu);
  EXPECT_NEAR(nu, 100 / 400.0, 1e-15);
  EXPECT_NEAR(f(0), 89.4 * 0.5 - 100, 1e-12);  // D v - f_max sgn(e)
  EXPECT_NEAR(f(1), 200 - 20, 1e-12);
}

// Tests that with an exact plant the command realises the rotated, inertia-shaped closed loop
// Lambda_d R xddot + f_s = R f_ext (2.70-2.71) for an anisotropic Lambda_d and any R.
TEST(Ccic, InertiaShapingRealisesTheDesiredDynamics) {
  ImpedanceParams p = Table35();
  p.Lambda_d = Eigen::Vector2d(4, 25);
  CartesianState s;
  s.p_W = Eigen::Vector2d(0.3, 0.7);
  s.v_W = Eigen::Vector2d(-0.2, 0.4);
  s.Lambda = Eigen::Matrix2d(Eigen::Vector2d(10, 7).asDiagonal());
  s.f_ext_W = Eigen::Vector2d(12, -30);
  const Eigen::Vector2d x_d(0, -1);
  const double angle = 0.7;
  Eigen::Matrix2d R_PW;
  R_PW << std::cos(angle), std::sin(angle), -std::sin(angle), std::cos(angle);
  const Eigen::Vector2d f_cmd = CalcCcicForce(p, R_PW, s, x_d);
  const Eigen::Vector2d xddot = s.Lambda.inverse() * (f_cmd + s.f_ext_W);  // the plant
  const Eigen::VectorXd f_s = CalcSaturatedSpringDamper(p, R_PW * (s.p_W - x_d), R_PW * s.v_W);
  const Eigen::Vector2d lhs = p.Lambda_d.cwiseProduct(R_PW * xddot) + f_s;
  EXPECT_LT((lhs - R_PW * s.f_ext_W).norm(), 1e-12);
}

// Tests that bad impedance input is a clear error naming the parameter and the value.
TEST(Ccic, RejectsBadInput) {
  ImpedanceParams p = Table35();
  auto message = [](const ImpedanceParams& q) {
    try {
      ValidateImpedance(q, "ccic");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(p), "");
  p.K(1) = -5;
  EXPECT_NE(message(p).find("K must be positive definite"), std::string::npos) << message(p);
  EXPECT_NE(message(p).find("K[2] = -5"), std::string::npos);
  p = Table35();
  p.D(0) = 0;
  EXPECT_NE(message(p).find("D[1] = 0"), std::string::npos) << message(p);
  p = Table35();
  p.Lambda_d(1) = -1;
  EXPECT_NE(message(p).find("Lambda_d[2] = -1"), std::string::npos) << message(p);
  p = Table35();
  p.f_max = -3;
  EXPECT_NE(message(p).find("f_max must be > 0 N, got -3"), std::string::npos) << message(p);
  try {
    DirectionPreset("force direction");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown controller 'force direction'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'c.1 force dir.'"), std::string::npos);
  }
}

// Tests the sigmoid of (3.7): 0.007 at the collision, 0.99 one second later, increasing.
TEST(PrincipalDirection, GainSigmoidEndpoints) {
  EXPECT_NEAR(GainSigmoid(0), 0.007, 1e-15);
  EXPECT_NEAR(GainSigmoid(1), 0.99, 1e-15);
  EXPECT_LT(GainSigmoid(0.3), GainSigmoid(0.31));
}

}  // namespace
}  // namespace clampsim::control
