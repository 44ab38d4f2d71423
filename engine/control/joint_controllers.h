#pragma once
// Joint-space controllers. Each maps what the real robot measures (JointSensors) and the
// controller's own model (a RigidModel, which may differ from the plant) to the desired joint
// torque tau_d, which the robot's internal torque loop then realises (thesis 2.12-2.13).
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "control/contact_point.h"
#include "robot/rigid_model.h"

namespace clampsim::control {

struct JointSensors {
  double t = 0;              // s
  Eigen::VectorXd q, qdot;   // link side, rad, rad/s
  Eigen::VectorXd theta, thetadot;  // motor side (equal to q, qdot for rigid joints)
  Eigen::VectorXd tau_J;     // joint torque sensors, Nm
};

// What the clamp monitor concluded this step (thesis Sec. 2.2.7): whether clamping is possible
// now, and the smallest f_max (N) of the flagged links' zones (0 when none is flagged).
struct ClampVerdict {
  bool clamping_possible = false;
  double f_max = 0;
};

// A contact point the simulation can supply each step, when the controller declares it wants
// one (JointController::contact_hint_source).
enum class ContactHintSource {
  kNone,
  kGroundTruth,  // the touching pair with the largest normal force on a robot link
  kObbCentre,    // the centre of the clamp monitor's dangerous leaf OBB of a link
};

// Everything a controller is given in one control step; it reads nothing else of the
// simulation.
struct ControlInput {
  JointSensors sensors;
  std::optional<ClampVerdict> clamp;         // with a clamp monitor in the run
  std::optional<ContactPoint> contact_hint;  // from the declared source, when it knows one
};

class JointController {
 public:
  virtual ~JointController() = default;
  virtual std::string name() const = 0;
  // (sensors, clamp verdict, contact hint, model) => tau_d
  virtual Eigen::VectorXd CalcTorque(const ControlInput& input,
                                     const robot::RigidModel& model) = 0;
  // Joint target q_d(t) and its rate; controllers without one return empty vectors.
  virtual Eigen::VectorXd target(double /*t*/) const { return {}; }
  virtual Eigen::VectorXd target_rate(double /*t*/) const { return {}; }
  // Signals the controller publishes for logs and scripts, as (name, width), and their values
  // from the last CalcTorque (empty for an unknown name).
  virtual std::vector<std::pair<std::string, int>> SignalList() const { return {}; }
  virtual Eigen::VectorXd SignalValue(const std::string& /*name*/) const { return {}; }
  // The contact hint this controller wants in its input, and for kObbCentre the link whose
  // tree is read.
  virtual ContactHintSource contact_hint_source() const { return ContactHintSource::kNone; }
  virtual int contact_hint_link() const { return -1; }
};

// Default joint gains of the joint-space controllers: for a 7-joint arm (the Panda) the
// stiffness and damping of Franka's example joint-impedance controller (franka_ros,
// franka_example_controllers, joint_impedance_example_controller: k_gains 600, 600, 600, 600,
// 250, 150, 50 Nm/rad; d_gains 50, 50, 50, 50, 30, 25, 15 Nm s/rad); a neutral 100 / 10 for
// other robots.
struct JointGains {
  Eigen::VectorXd stiffness, damping;
};
JointGains DefaultJointGains(int num_dofs);

// A controller that follows joint targets: a new target is reached by a quintic (minimum-jerk)
// interpolation over a given duration, or at once when the duration is 0. A path is a list of
// joint waypoints, passed through at equal steps of the path parameter, which follows the
// same minimum-jerk profile in time (a straight Cartesian line's waypoints from inverse
// kinematics: the target stays on the line and starts and stops smoothly).
class JointTargetController : public JointController {
 public:
  explicit JointTargetController(const Eigen::VectorXd& q_d);
  void SetTarget(const Eigen::VectorXd& q_goal, double t_now, double duration);
  // From the target now through `waypoints` (the last one the goal) over `duration`.
  void SetPath(const std::vector<Eigen::VectorXd>& waypoints, double t_now, double duration);
  Eigen::VectorXd target(double t) const override;
  Eigen::VectorXd target_rate(double t) const override;

 protected:
  double Progress(double t, double* rate) const;  // s(t) in [0, 1] and ds/dt

 private:
  std::vector<Eigen::VectorXd> path_;  // path_[0]: the target when it was set
  double t_start_ = 0, duration_ = 0;
};

// PD with gravity compensation: tau_d = Kp (q_d - q) + Kd (qdot_d - qdot) + g(q).
class PdGravityController final : public JointTargetController {
 public:
  PdGravityController(const Eigen::VectorXd& q_d, const Eigen::VectorXd& kp,
                      const Eigen::VectorXd& kd);
  std::string name() const override { return "pd_gravity"; }
  Eigen::VectorXd CalcTorque(const ControlInput& input, const robot::RigidModel& model) override;

 private:
  Eigen::VectorXd kp_, kd_;
};

// Joint impedance with gravity compensation: a joint spring K and a damper set per joint from
// a damping ratio on the diagonal of M-bar (2.14), D_i = 2 zeta_i sqrt(K_i Mbar_ii(q)), so the
// stiffness can be changed without retuning the damping:
// tau_d = K (q_d - q) + D (qdot_d - qdot) + g(q).
class JointImpedanceController final : public JointTargetController {
 public:
  JointImpedanceController(const Eigen::VectorXd& q_d, const Eigen::VectorXd& stiffness,
                           const Eigen::VectorXd& damping_ratio);
  std::string name() const override { return "joint_impedance"; }
  Eigen::VectorXd CalcTorque(const ControlInput& input, const robot::RigidModel& model) override;

 private:
  Eigen::VectorXd stiffness_, damping_ratio_;
};

// tau_d from a user function (the Lua controller hook).
class FunctionController final : public JointController {
 public:
  using Function = std::function<Eigen::VectorXd(const JointSensors&)>;
  FunctionController(std::string name, Function fn) : name_(std::move(name)), fn_(std::move(fn)) {}
  std::string name() const override { return name_; }
  Eigen::VectorXd CalcTorque(const ControlInput& input, const robot::RigidModel&) override {
    return fn_(input.sensors);
  }

 private:
  std::string name_;
  Function fn_;
};

}  // namespace clampsim::control
