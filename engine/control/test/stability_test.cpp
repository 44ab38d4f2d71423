#include "control/stability_monitor.h"

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "control/alignment.h"
#include "control/ccic.h"

namespace clampsim::control {
namespace {

// The closed loop of the CCIC on an exact point mass (inertia Lambda), no external force,
// with p kept along the position error at every integrator stage (the stability controller's
// rule, 2.36); the goal is the origin. Returns V (2.40) after each of `steps` RK4 steps.
struct Loop {
  ImpedanceParams params;
  Eigen::MatrixXd Lambda;
  Eigen::MatrixXd R_PW;
  Eigen::VectorXd Accel(const Eigen::VectorXd& x, const Eigen::VectorXd& v) {
    const int n = static_cast<int>(x.size());
    R_PW = UpdatePrincipalFrame(R_PW, x);
    CartesianState s;
    s.p_W = x;
    s.v_W = v;
    s.Lambda = Lambda;
    s.f_ext_W = Eigen::VectorXd::Zero(n);
    return Lambda.ldlt().solve(CalcCcicForce(params, R_PW, s, Eigen::VectorXd::Zero(n)));
  }
  double V(const Eigen::VectorXd& x, const Eigen::VectorXd& v) {
    const Eigen::MatrixXd R = UpdatePrincipalFrame(R_PW, x);
    const Eigen::VectorXd Rv = R * v, Rx = R * x;
    return 0.5 * Rv.dot(params.Lambda_d.cwiseProduct(Rv)) + 0.5 * Rx.dot(params.K.cwiseProduct(Rx));
  }
  void Step(Eigen::VectorXd& x, Eigen::VectorXd& v, double h) {
    const Eigen::VectorXd a1 = Accel(x, v);
    const Eigen::VectorXd x2 = x + 0.5 * h * v, v2 = v + 0.5 * h * a1;
    const Eigen::VectorXd a2 = Accel(x2, v2);
    const Eigen::VectorXd x3 = x + 0.5 * h * v2, v3 = v + 0.5 * h * a2;
    const Eigen::VectorXd a3 = Accel(x3, v3);
    const Eigen::VectorXd x4 = x + h * v3, v4 = v + h * a3;
    const Eigen::VectorXd a4 = Accel(x4, v4);
    x += h / 6 * (v + 2 * v2 + 2 * v3 + v4);
    v += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
  }
};

// Tests that with isotropic desired inertia (Lambda_d = lambda I), no external force and p
// along the position error, V (2.40) never increases along simulated trajectories (2.46 with
// A's symmetric part = D), for random initial states, gains and plant inertias.
TEST(StabilityMonitor, LyapunovFunctionNeverIncreasesForIsotropicInertia) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = trial % 2 == 0 ? 3 : 2;
    Loop loop;
    loop.params.K = Eigen::VectorXd::NullaryExpr(n, [&] { return 50 + 2000 * u(rng); });
    loop.params.D = Eigen::VectorXd::NullaryExpr(n, [&] { return 5 + 200 * u(rng); });
    loop.params.Lambda_d = Eigen::VectorXd::Constant(n, 1 + 20 * u(rng));
    loop.params.f_max = 1e9;  // the unsaturated dynamics (2.38)
    loop.Lambda = Eigen::VectorXd::NullaryExpr(n, [&] { return 1 + 20 * u(rng); }).asDiagonal();
    loop.R_PW = Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd x = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng) - 0.5; });
    Eigen::VectorXd v = Eigen::VectorXd::NullaryExpr(n, [&] { return 4 * (u(rng) - 0.5); });
    loop.R_PW = UpdatePrincipalFrame(loop.R_PW, x);
    double V = loop.V(x, v);
    const double V0 = V;
    for (int k = 0; k < 3000 && x.norm() > 1e-6; ++k) {
      loop.Step(x, v, 1e-4);
      const double V_next = loop.V(x, v);
      ASSERT_LE(V_next, V + 1e-12 * V0) << "trial " << trial << ", step " << k;
      V = V_next;
    }
    EXPECT_LT(V, V0);
  }
}

// Tests the monitor against an independent check: the conditions hold exactly when the
// symmetric part of A = D - Lambda_d [w]x (2.47, with w from 2.48) is positive definite.
TEST(StabilityMonitor, AgreesWithEigenvaluesOfTheSymmetricPart) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  int violated = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    ImpedanceParams p;
    p.K = Eigen::Vector3d(100, 1000, 1000);
    p.D = Eigen::Vector3d(1 + 20 * u(rng), 1 + 20 * u(rng), 1 + 20 * u(rng));
    p.Lambda_d = Eigen::Vector3d(1 + 30 * u(rng), 1 + 30 * u(rng), 1 + 30 * u(rng));
    p.f_max = 100;
    const Eigen::Vector3d e(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    const Eigen::Vector3d e_dot = 6 * Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    const StabilityReport r = CheckStability(p, e, e_dot);
    // Independent: w in the error frame from (2.48), A from (2.47).
    const Eigen::Matrix3d R_EW = UpdatePrincipalFrame(Eigen::MatrixXd::Identity(3, 3), e);
    const Eigen::Vector3d w_E = R_EW * e.cross(e_dot) / e.squaredNorm();
    const Eigen::Matrix3d A = Eigen::Matrix3d(p.D.asDiagonal()) -
                              Eigen::Matrix3d(p.Lambda_d.asDiagonal()) * Skew(w_E);
    const double min_eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (A + A.transpose()))
                               .eigenvalues()
                               .minCoeff();
    EXPECT_NEAR(std::abs(w_E(0)), 0, 1e-12);
    if (std::abs(min_eig) > 1e-9) {
      EXPECT_EQ(r.ok(), min_eig > 0) << "trial " << trial;
    }
    violated += r.ok() ? 0 : 1;
  }
  EXPECT_GT(violated, 100);  // the sample does reach the unstable region
}

// Tests that with anisotropic Lambda_d the monitor flags every state at which V (2.40)
// grows along a simulated 2-D trajectory (p along e, no external force), and that V does grow.
TEST(StabilityMonitor, FlagsTheStatesWhereVGrows) {
  Loop loop;
  loop.params.K = Eigen::Vector2d(100, 2000);
  loop.params.D = Eigen::Vector2d(2, 2);
  loop.params.Lambda_d = Eigen::Vector2d(1, 30);
  loop.params.f_max = 1e9;
  loop.Lambda = Eigen::Vector2d(10, 10).asDiagonal();
  Eigen::VectorXd x = Eigen::Vector2d(0.3, 0.05), v = Eigen::Vector2d(0, 2);
  loop.R_PW = UpdatePrincipalFrame(Eigen::MatrixXd::Identity(2, 2), x);
  double V = loop.V(x, v);
  int grew = 0, flagged = 0;
  for (int k = 0; k < 20000; ++k) {
    const StabilityReport before = CheckStability(loop.params, x, v);
    loop.Step(x, v, 1e-5);
    const StabilityReport after = CheckStability(loop.params, x, v);
    const double V_next = loop.V(x, v);
    flagged += before.ok() ? 0 : 1;
    if (V_next > V * (1 + 1e-10)) {
      ++grew;
      EXPECT_FALSE(before.ok() && after.ok()) << "V grew at step " << k << " without a flag";
    }
    V = V_next;
  }
  EXPECT_GT(grew, 0);
  EXPECT_GT(flagged, 0);
}

}  // namespace
}  // namespace clampsim::control
