#pragma once
// Inverse kinematics of a link point: damped least squares (Levenberg-Marquardt on the
// 6-vector of position and rotation error, Wampler 1986; Buss 2004, "Introduction to inverse
// kinematics with Jacobian transpose, pseudoinverse and damped least squares methods"), each
// step projected onto the URDF's joint limits, restarted from seeded random configurations
// within the limits when it stalls. The solution is checked, never assumed: `ok` only when
// both residuals are within tolerance.
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robot/rigid_model.h"

namespace clampsim::robot {

struct IkTarget {
  int link = -1;                                   // index into the description's links
  Eigen::Vector3d p_L = Eigen::Vector3d::Zero();   // the point of the link, in L
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   // where it must be, in W
  std::optional<Eigen::Matrix3d> R_WL;             // the link's orientation, if it is given
};

struct IkOptions {
  double position_tolerance = 1e-7;  // m
  double rotation_tolerance = 1e-7;  // rad
  int max_iterations = 300;          // per start
  int restarts = 20;                 // random starts after q0
  unsigned seed = 1;
};

struct IkResult {
  bool ok = false;
  Eigen::VectorXd q;             // the best configuration found (within the limits)
  double position_error = 0;     // m, |p_W - p(q)|
  double rotation_error = 0;     // rad, the angle of R_WL R(q)^T (0 without R_WL)
  int iterations = 0;            // in all starts
  int starts = 0;
};

// Throws Error for a target that is not finite or a link out of range; an unreachable target
// is a result with ok = false and its residuals.
IkResult SolveIk(const RigidModel& model, const IkTarget& target, const Eigen::VectorXd& q0,
                 const IkOptions& options = {});

}  // namespace clampsim::robot
