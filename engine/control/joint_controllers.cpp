#include "control/joint_controllers.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/format.h"

namespace clampsim::control {

JointTargetController::JointTargetController(const Eigen::VectorXd& q_d) : path_{q_d, q_d} {}

void JointTargetController::SetTarget(const Eigen::VectorXd& q_goal, double t_now,
                                      double duration) {
  SetPath({q_goal}, t_now, duration);
}

void JointTargetController::SetPath(const std::vector<Eigen::VectorXd>& waypoints, double t_now,
                                    double duration) {
  if (waypoints.empty()) throw Error("joint target: a path needs at least one waypoint");
  for (const Eigen::VectorXd& q : waypoints) {
    if (q.size() != path_.front().size()) {
      throw Error("joint target: expected " + std::to_string(path_.front().size()) +
                  " values, got " + std::to_string(q.size()));
    }
    if (!q.allFinite()) throw Error("joint target: a waypoint is not finite");
  }
  if (!(duration >= 0) || !std::isfinite(duration)) {
    throw Error("joint target: duration must be a finite number >= 0 s, got " +
                FormatExact(duration));
  }
  std::vector<Eigen::VectorXd> path;
  path.reserve(waypoints.size() + 1);
  path.push_back(target(t_now));  // start from where the target is now: no jump in q_d
  path.insert(path.end(), waypoints.begin(), waypoints.end());
  path_ = std::move(path);
  t_start_ = t_now;
  duration_ = duration;
}

double JointTargetController::Progress(double t, double* rate) const {
  if (duration_ <= 0 || t >= t_start_ + duration_) {
    *rate = 0;
    return 1;
  }
  const double s = std::max(0.0, (t - t_start_) / duration_);
  // Minimum-jerk profile 10 s^3 - 15 s^4 + 6 s^5: zero rate and acceleration at both ends.
  *rate = (30 * s * s - 60 * s * s * s + 30 * s * s * s * s) / duration_;
  return s * s * s * (10 - 15 * s + 6 * s * s);
}

Eigen::VectorXd JointTargetController::target(double t) const {
  double rate = 0;
  const double s = Progress(t, &rate);
  const int segments = static_cast<int>(path_.size()) - 1;
  const double u = s * segments;
  const int k = std::min(segments - 1, static_cast<int>(std::floor(u)));
  return path_[k] + (u - k) * (path_[k + 1] - path_[k]);
}

Eigen::VectorXd JointTargetController::target_rate(double t) const {
  double rate = 0;
  const double s = Progress(t, &rate);
  const int segments = static_cast<int>(path_.size()) - 1;
  const int k = std::min(segments - 1, static_cast<int>(std::floor(s * segments)));
  return rate * segments * (path_[k + 1] - path_[k]);
}

JointGains DefaultJointGains(int n) {
  JointGains g{Eigen::VectorXd::Constant(n, 100.0), Eigen::VectorXd::Constant(n, 10.0)};
  if (n == 7) {
    g.stiffness << 600, 600, 600, 600, 250, 150, 50;
    g.damping << 50, 50, 50, 50, 30, 25, 15;
  }
  return g;
}

PdGravityController::PdGravityController(const Eigen::VectorXd& q_d, const Eigen::VectorXd& kp,
                                         const Eigen::VectorXd& kd)
    : JointTargetController(q_d), kp_(kp), kd_(kd) {}

Eigen::VectorXd PdGravityController::CalcTorque(const ControlInput& input,
                                                const robot::RigidModel& model) {
  const JointSensors& s = input.sensors;
  return kp_.cwiseProduct(target(s.t) - s.q) + kd_.cwiseProduct(target_rate(s.t) - s.qdot) +
         model.CalcGravityTorques(s.q);
}

JointImpedanceController::JointImpedanceController(const Eigen::VectorXd& q_d,
                                                   const Eigen::VectorXd& stiffness,
                                                   const Eigen::VectorXd& damping_ratio)
    : JointTargetController(q_d), stiffness_(stiffness), damping_ratio_(damping_ratio) {}

Eigen::VectorXd JointImpedanceController::CalcTorque(const ControlInput& input,
                                                     const robot::RigidModel& model) {
  const JointSensors& s = input.sensors;
  const Eigen::VectorXd mbar_diag = model.CalcMbarDiagonal(s.q);
  const Eigen::VectorXd damping =
      2 * damping_ratio_.cwiseProduct(stiffness_.cwiseProduct(mbar_diag).cwiseSqrt());
  return stiffness_.cwiseProduct(target(s.t) - s.q) +
         damping.cwiseProduct(target_rate(s.t) - s.qdot) + model.CalcGravityTorques(s.q);
}

}  // namespace clampsim::control
