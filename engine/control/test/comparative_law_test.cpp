#include "control/comparative_law.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "common/error.h"
#include "control/alignment.h"
#include "control/point_mass.h"

namespace clampsim::control {
namespace {

CartesianState At(const Eigen::Vector3d& e, const Eigen::Vector3d& v, const Eigen::Vector3d& f) {
  CartesianState s;
  s.p_W = e;  // goal at the origin
  s.v_W = v;
  s.Lambda = Eigen::Matrix3d::Identity();
  s.f_ext_W = f;
  return s;
}

// Tests that below the limits the law is exactly (3.10): -(R^T K R e + R^T D R xdot), for
// isotropic damping (where D_R is diagonal).
TEST(ComparativeLaw, EqualsTheImpedanceBelowTheLimits) {
  ComparativeParams p;
  p.K = Eigen::Vector3d(400, 1000, 1000);
  p.D = Eigen::Vector3d(50, 50, 50);
  p.f_max = 1e6;
  const Eigen::Matrix3d R = UpdatePrincipalFrame(Eigen::MatrixXd::Identity(3, 3), Eigen::Vector3d(1, 2, -1));
  const Eigen::Vector3d e(0.02, -0.01, 0.03), v(0.1, 0.2, -0.1);
  const Eigen::VectorXd f = CalcComparativeForce(p, R, At(e, v, Eigen::Vector3d::Zero()), Eigen::Vector3d::Zero());
  const Eigen::Vector3d expected = -(R.transpose() * p.K.asDiagonal() * R * e + R.transpose() * p.D.asDiagonal() * R * v);
  EXPECT_LT((f - expected).norm(), 1e-9);
}

// Tests the limit (3.14-3.16) at rest: |f_i| <= f_lim,i = f_max |f_c,i| / |f_c| in contact and
// f_max / sqrt(3) without contact, hence |f| <= f_max, for random errors, frames and forces.
TEST(ComparativeLaw, StaticForceStaysWithinItsShareOfFmax) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 500; ++i) {
    ComparativeParams p;
    p.K = Eigen::Vector3d(100 + 900 * std::abs(n(rng)), 1000, 1000 * (1 + std::abs(n(rng))));
    p.D = Eigen::Vector3d(40, 63, 63 + 10 * std::abs(n(rng)));
    p.f_max = 50;
    const Eigen::Matrix3d R = UpdatePrincipalFrame(Eigen::MatrixXd::Identity(3, 3),
                                                   Eigen::Vector3d(n(rng), n(rng), n(rng)));
    const Eigen::Vector3d e = 0.5 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const Eigen::Vector3d f_c = i % 4 == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(20 * n(rng), 20 * n(rng), 20 * n(rng));
    ComparativeTerms terms;
    const Eigen::VectorXd f = CalcComparativeForce(p, R, At(e, Eigen::Vector3d::Zero(), f_c), Eigen::Vector3d::Zero(), &terms);
    const Eigen::Vector3d f_lim = f_c.norm() > p.contact_force ? Eigen::Vector3d(p.f_max * f_c.cwiseAbs() / f_c.norm())
                                                              : Eigen::Vector3d::Constant(p.f_max / std::sqrt(3.0));
    EXPECT_LT((terms.f_lim - f_lim).norm(), 1e-12);
    for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(f(k)), f_lim(k) * (1 + 1e-12)) << "trial " << i;
    EXPECT_LE(f.norm(), p.f_max * (1 + 1e-12));
  }
}

// Tests the cap on v_max in dynamic phases and that it is lifted in quasi-steady state.
TEST(ComparativeLaw, CapsVmaxOnlyWhenMoving) {
  ComparativeParams p;
  p.K = Eigen::Vector3d(400, 1000, 1000);
  p.D = Eigen::Vector3d(40, 63, 63);
  p.f_max = 100;
  p.v_max_dynamic = 0.1;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  ComparativeTerms moving, resting;
  CalcComparativeForce(p, I, At(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-0.5, 0, 0), Eigen::Vector3d::Zero()), Eigen::Vector3d::Zero(), &moving);
  CalcComparativeForce(p, I, At(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), Eigen::Vector3d::Zero(), &resting);
  EXPECT_NEAR(moving.v_max(0), 0.1, 1e-15);
  EXPECT_NEAR(resting.v_max(0), 100 / std::sqrt(3.0) / 40, 1e-12);
}

// Tests that on the 2-D plant the comparative law settles on a line with |f_ext| <= f_max.
TEST(ComparativeLaw, SettlesBelowFmaxOnThePointMass) {
  PointMass2dParams p;
  p.law = Law::kComparative;
  p.impedance.K = Eigen::Vector2d(200, 1e3);
  p.impedance.D = Eigen::Vector2d(89.4, 200);
  p.impedance.Lambda_d = p.mass;
  p.impedance.f_max = 100;
  LineObstacle line;
  line.p_W = Eigen::Vector2d(0, 0.6);
  line.n_W = Eigen::Vector2d(1, 1).normalized();
  p.obstacles = {line};
  p.duration = 10;
  p.integrator = Integrator::kRk4;
  const PointMass2dResult r = SimulatePointMass2d(p, DirectionPreset("force dir."));
  EXPECT_GT(r.f_final, 50);
  EXPECT_LE(r.f_final, 100 * (1 + 1e-3));
}

// Tests that bad comparative parameters are clear errors.
TEST(ComparativeLaw, RejectsBadInput) {
  ComparativeParams p;
  p.K = Eigen::Vector3d(400, -1, 1000);
  p.D = Eigen::Vector3d(40, 63, 63);
  EXPECT_THROW(ValidateComparative(p, "comparative"), Error);
  p.K(1) = 1000;
  p.v_max_dynamic = 0;
  EXPECT_THROW(ValidateComparative(p, "comparative"), Error);
}

}  // namespace
}  // namespace clampsim::control
