// robot::SolveIk on the Panda: 100 random reachable flange poses (from configurations drawn
// within the URDF limits) are reached to 1e-6 m and 1e-6 rad within the limits, checked by
// forward kinematics; 20 targets beyond the arm's reach are reported as failures with their
// residuals; bad targets are errors.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "common/error.h"
#include "robot/inverse_kinematics.h"
#include "robot/rigid_model.h"
#include "robot/robot_description.h"

namespace clampsim::robot {
namespace {

const std::string kUrdf = std::string(CLAMPSIM_SOURCE_DIR) + "/robots/panda/panda.urdf";

class IkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    robot_ = LoadUrdf(kUrdf);
    DriveParams drive;
    drive.joints.resize(robot_.num_dofs());
    model_ = std::make_unique<RigidModel>(robot_, drive);
    flange_ = robot_.GetLinkIndex("panda_link8", "ik test");
    home_.resize(7);
    home_ << 0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4;
  }
  RobotDescription robot_;
  std::unique_ptr<RigidModel> model_;
  int flange_ = -1;
  Eigen::VectorXd home_;
};

TEST_F(IkTest, ReachesRandomReachablePosesWithinTheLimits) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int reached = 0, iterations = 0;
  for (int c = 0; c < 100; ++c) {
    Eigen::VectorXd q_true(7);
    for (int i = 0; i < 7; ++i) {
      const JointDescription& j = robot_.movable_joint(i);
      q_true(i) = j.q_min + (j.q_max - j.q_min) * unit(rng);
    }
    const Eigen::Isometry3d X_WT = model_->CalcLinkPose(flange_, q_true);
    IkTarget target;
    target.link = flange_;
    target.p_W = X_WT.translation();
    target.R_WL = X_WT.linear();
    const IkResult r = SolveIk(*model_, target, home_);
    iterations += r.iterations;
    EXPECT_TRUE(r.ok) << "pose " << c << ": residual " << r.position_error << " m, "
                      << r.rotation_error << " rad after " << r.starts << " starts";
    // The residual is checked by forward kinematics, not taken from the solver.
    const Eigen::Isometry3d X_WL = model_->CalcLinkPose(flange_, r.q);
    const double dp = (X_WL.translation() - X_WT.translation()).norm();
    const double dr = Eigen::AngleAxisd(Eigen::Matrix3d(X_WT.linear() * X_WL.linear().transpose())).angle();
    EXPECT_LE(dp, 1e-6) << "pose " << c;
    EXPECT_LE(dr, 1e-6) << "pose " << c;
    for (int i = 0; i < 7; ++i) {
      EXPECT_GE(r.q(i), robot_.movable_joint(i).q_min) << "pose " << c << " joint " << i;
      EXPECT_LE(r.q(i), robot_.movable_joint(i).q_max) << "pose " << c << " joint " << i;
    }
    reached += r.ok && dp <= 1e-6 && dr <= 1e-6;
  }
  EXPECT_EQ(reached, 100);
  std::printf("ik: %d of 100 random poses reached, %.1f iterations each on average\n", reached,
              iterations / 100.0);
}

TEST_F(IkTest, ReportsUnreachableTargetsWithTheirResidual) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int c = 0; c < 20; ++c) {
    Eigen::Vector3d dir(normal(rng), normal(rng), normal(rng));
    dir.normalize();
    IkTarget target;
    target.link = flange_;
    // The Panda reaches about 0.86 m from its shoulder (0.333 m above the base): 1.5-3 m is out.
    target.p_W = Eigen::Vector3d(0, 0, 0.333) + (1.5 + 0.075 * c) * dir;
    IkOptions options;
    options.restarts = 3;
    const IkResult r = SolveIk(*model_, target, home_, options);
    EXPECT_FALSE(r.ok) << "target " << c;
    EXPECT_GT(r.position_error, 0.4) << "target " << c;
    const double dp = (model_->CalcLinkPose(flange_, r.q).translation() - target.p_W).norm();
    EXPECT_NEAR(r.position_error, dp, 1e-9) << "the reported residual is the configuration's";
  }
}

TEST_F(IkTest, BadTargetsAreErrors) {
  IkTarget target;
  target.link = flange_;
  target.p_W = Eigen::Vector3d(std::nan(""), 0, 0.5);
  EXPECT_THROW(SolveIk(*model_, target, home_), Error);
  target.p_W = Eigen::Vector3d(0.5, 0, 0.5);
  target.link = 99;
  EXPECT_THROW(SolveIk(*model_, target, home_), Error);
  target.link = flange_;
  EXPECT_THROW(SolveIk(*model_, target, Eigen::VectorXd::Zero(3)), Error);
}

}  // namespace
}  // namespace clampsim::robot
