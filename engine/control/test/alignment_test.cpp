#include "control/alignment.h"

#include <random>

#include <gtest/gtest.h>

namespace clampsim::control {
namespace {

// Tests that B.2's alignment maps random unit vectors onto random targets, is a proper
// rotation, and stays exact for targets near -a (where the printed formula divides by ~0).
TEST(Alignment, MapsUnitVectorsIncludingNearOpposite) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d a = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    Eigen::Vector3d b = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    if (i % 2 == 1) b = (-a + std::pow(10.0, -(i % 16)) * b).normalized();  // near -a
    const Eigen::Matrix3d R = AlignUnitVectors(a, b);
    EXPECT_LT((R * a - b).norm(), 1e-12) << "a = " << a.transpose() << ", b = " << b.transpose();
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1, 1e-12);
  }
}

// Tests that the principal frame maps e/|e| to the x-axis to 1e-12 for random e, including
// e near and at -x, in 3-D and in 2-D (where it must stay a planar rotation).
TEST(Alignment, PrincipalFrameMapsErrorToXAxis) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0, 1);
  for (int dim : {2, 3}) {
    Eigen::MatrixXd R_PW = Eigen::MatrixXd::Identity(dim, dim);
    for (int i = 0; i < 2000; ++i) {
      Eigen::VectorXd e(dim);
      for (int k = 0; k < dim; ++k) e(k) = n(rng);
      if (i % 3 == 1) {
        e = -Eigen::VectorXd::Unit(dim, 0) + std::pow(10.0, -(i % 17)) * e;  // near -x
      } else if (i % 3 == 2) {
        e = -3 * Eigen::VectorXd::Unit(dim, 0);  // exactly -x
      }
      // Once from the identity frame and once from the previous frame (B.2's update).
      for (const Eigen::MatrixXd& R_prev : {Eigen::MatrixXd(Eigen::MatrixXd::Identity(dim, dim)), R_PW}) {
        const Eigen::MatrixXd R = UpdatePrincipalFrame(R_prev, e);
        EXPECT_LT((R * e.normalized() - Eigen::VectorXd::Unit(dim, 0)).norm(), 1e-12)
            << "e = " << e.transpose();
        EXPECT_LT((R.transpose() * R - Eigen::MatrixXd::Identity(dim, dim)).norm(), 1e-12);
        EXPECT_NEAR(R.determinant(), 1, 1e-12);
        R_PW = R;
      }
    }
  }
}

// Tests that updating the frame by the smallest rotation leaves an axis perpendicular to both
// the old and the new direction unchanged (no spin about p in 3-D).
TEST(Alignment, FrameUpdateDoesNotSpin) {
  const Eigen::MatrixXd R0 = UpdatePrincipalFrame(Eigen::MatrixXd::Identity(3, 3),
                                                  Eigen::Vector3d(1, 1, 0));
  const Eigen::MatrixXd R1 = UpdatePrincipalFrame(R0, Eigen::Vector3d(1, 2, 0));
  // z is perpendicular to both directions: its coordinates in P stay the same.
  EXPECT_LT((R1 * Eigen::Vector3d::UnitZ() - R0 * Eigen::Vector3d::UnitZ()).norm(), 1e-14);
}

}  // namespace
}  // namespace clampsim::control
