#include "robot/inverse_kinematics.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Cholesky>

#include "common/error.h"
#include "common/format.h"

namespace clampsim::robot {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// The 6-vector [p_W - p(q); rotation vector of R_WL R(q)^T] (its rotation rows 0 without R_WL).
Vector6d Error6(const RigidModel& model, const IkTarget& target, const Eigen::VectorXd& q) {
  const Eigen::Isometry3d X_WL = model.CalcLinkPose(target.link, q);
  Vector6d e = Vector6d::Zero();
  e.head<3>() = target.p_W - X_WL * target.p_L;
  if (target.R_WL) {
    const Eigen::AngleAxisd aa(Eigen::Matrix3d(*target.R_WL * X_WL.linear().transpose()));
    e.tail<3>() = aa.angle() * aa.axis();
  }
  return e;
}

double Cost(const Vector6d& e) { return e.squaredNorm(); }

Eigen::VectorXd Clamp(const RobotDescription& d, Eigen::VectorXd q) {
  for (int i = 0; i < q.size(); ++i) q(i) = std::clamp(q(i), d.movable_joint(i).q_min, d.movable_joint(i).q_max);
  return q;
}

}  // namespace

IkResult SolveIk(const RigidModel& model, const IkTarget& target, const Eigen::VectorXd& q0,
                 const IkOptions& options) {
  const RobotDescription& d = model.description();
  const int n = model.num_dofs();
  if (target.link < 0 || target.link >= static_cast<int>(d.links.size()))
    throw Error("ik: link index " + std::to_string(target.link) + " out of range");
  if (!target.p_W.allFinite() || !target.p_L.allFinite() ||
      (target.R_WL && !target.R_WL->allFinite()))
    throw Error("ik: the target is not finite");
  if (q0.size() != n || !q0.allFinite()) throw Error("ik: q0 must be " + std::to_string(n) + " finite numbers");
  const bool oriented = target.R_WL.has_value();
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  IkResult best;
  best.q = Clamp(d, q0);
  double best_cost = INFINITY;
  auto done = [&](const Vector6d& e) {
    return e.head<3>().norm() <= options.position_tolerance &&
           e.tail<3>().norm() <= options.rotation_tolerance;
  };
  for (int start = 0; start <= options.restarts; ++start) {
    Eigen::VectorXd q = best.q;
    if (start > 0) {  // a random configuration within the limits (unlimited joints: +-pi)
      for (int i = 0; i < n; ++i) {
        const JointDescription& j = d.movable_joint(i);
        const double lo = std::max(j.q_min, -M_PI), hi = std::min(j.q_max, M_PI);
        q(i) = lo + (hi - lo) * unit(rng);
      }
    } else {
      q = Clamp(d, q0);
    }
    ++best.starts;
    Vector6d e = Error6(model, target, q);
    double cost = Cost(e);
    double lambda = 1e-2;  // damping, adapted: smaller after a good step, larger after a bad one
    for (int it = 0; it < options.max_iterations && !done(e); ++it) {
      ++best.iterations;
      Eigen::MatrixXd J = model.CalcJacobian(target.link, target.p_L, q);
      if (!oriented) J.bottomRows(3).setZero();
      // dq = J^T (J J^T + lambda^2 I)^-1 e: the damped least-squares step.
      const Eigen::Matrix<double, 6, 6> A =
          J * J.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
      const Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(e);
      const Eigen::VectorXd q_new = Clamp(d, q + dq);
      const Vector6d e_new = Error6(model, target, q_new);
      const double cost_new = Cost(e_new);
      if (cost_new < cost) {
        q = q_new;
        e = e_new;
        cost = cost_new;
        lambda = std::max(lambda / 3, 1e-9);
      } else {
        lambda *= 4;
        if (lambda > 1e3) break;  // stalled: at a limit or a local minimum
      }
    }
    if (cost < best_cost) {
      best_cost = cost;
      best.q = q;
      best.position_error = e.head<3>().norm();
      best.rotation_error = e.tail<3>().norm();
    }
    if (done(e)) {
      best.ok = true;
      return best;
    }
  }
  return best;
}

}  // namespace clampsim::robot
