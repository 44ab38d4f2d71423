#include "control/joint_controllers.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace clampsim::control {

JointTargetController::JointTargetController(const Eigen::VectorXd& q_d)
    : q_start_(q_d), q_goal_(q_d) {}

void JointTargetController::SetTarget(const Eigen::VectorXd& q_goal, double t_now,
                                      double duration) {
  if (q_goal.size() != q_goal_.size()) {
    throw Error("joint target: expected " + std::to_string(q_goal_.size()) + " values, got " +
                std::to_string(q_goal.size()));
  }
  if (!(duration >= 0) || !std::isfinite(duration)) {
    throw Error("joint target: duration must be a finite number >= 0 s, got " +
                std::to_string(duration));
  }
  q_start_ = target(t_now);  // start from where the target is now: no jump in q_d
  q_goal_ = q_goal;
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
  return q_start_ + s * (q_goal_ - q_start_);
}

Eigen::VectorXd JointTargetController::target_rate(double t) const {
  double rate = 0;
  Progress(t, &rate);
  return rate * (q_goal_ - q_start_);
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
