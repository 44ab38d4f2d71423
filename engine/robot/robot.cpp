#include "robot/robot.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Simbody.h>

#include "common/error.h"
#include "common/format.h"
#include "robot/simbody_builder.h"

namespace clampsim::robot {
namespace {

// Gaz et al. 2019 friction torque, zero at rest (panda.md):
// tau_f = A / (1 + exp(-alpha (qdot + phi))) - A / (1 + exp(-alpha phi)).
double GazFriction(const JointDriveParams& p, double qdot) {
  return p.friction_A / (1 + std::exp(-p.friction_alpha * (qdot + p.friction_phi))) -
         p.friction_A / (1 + std::exp(-p.friction_alpha * p.friction_phi));
}

// All joint-level forces of the drive in one element, evaluated at every integrator stage:
// the flexible coupling K (theta - q) + D (thetadot - qdot) (2.10), the rotor dynamics
// B thetaddot = tau_m - tau_spring (2.11) with the torque loop
// tau_m = tau_d - K_T (tau - tau_d) - K_S taudot (2.12), the rigid-mode direct torque, plant
// friction on the link side, and compliant joint-limit stops.
//
// Spong's reduced model has the rotors spin about axes fixed in the link before them, with no
// gyroscopic coupling: each rotor is a 1-DOF inertia B. Its angle and rate are therefore kept as
// continuous auxiliary states (Simbody z) of this force rather than as extra bodies: the same
// dynamics, integrated by the same error-controlled integrator, without growing the multibody
// tree (rotor bodies cost about 28% of a dynamics evaluation of the Panda).
class DriveForce final : public SimTK::Force::Custom::Implementation {
 public:
  DriveForce(const SimTK::GeneralForceSubsystem& forces, const RobotDescription& robot,
             const DriveParams& drive, const RobotOptions& options,
             std::vector<SimTK::MobilizedBody> links)
      : forces_(forces), drive_(drive), options_(options), links_(std::move(links)),
        n_(static_cast<int>(links_.size())), q_min_(n_), q_max_(n_) {
    for (int i = 0; i < n_; ++i) {
      const JointDescription& j = robot.movable_joint(i);
      const bool limited = options.joint_limits && j.type != JointType::kContinuous &&
                           j.q_max < 1e29;
      q_min_[i] = limited ? j.q_min : -SimTK::Infinity;
      q_max_[i] = limited ? j.q_max : SimTK::Infinity;
    }
  }

  bool flexible() const { return options_.joints == JointMode::kFlexible; }

  void realizeTopology(SimTK::State& state) const override {
    tau_d_index_ = forces_.allocateDiscreteVariable(
        state, SimTK::Stage::Dynamics, new SimTK::Value<SimTK::Vector>(SimTK::Vector(n_, 0.0)));
    if (flexible()) z_index_ = forces_.allocateZ(state, SimTK::Vector(2 * n_, 0.0));
  }

  const SimTK::Vector& GetTauD(const SimTK::State& s) const {
    return SimTK::Value<SimTK::Vector>::downcast(forces_.getDiscreteVariable(s, tau_d_index_))
        .get();
  }
  SimTK::Vector& UpdTauD(SimTK::State* s) const {
    return SimTK::Value<SimTK::Vector>::updDowncast(
               forces_.updDiscreteVariable(*s, tau_d_index_))
        .upd();
  }
  // Rotor angle theta_i and rate thetadot_i: z = [theta; thetadot].
  double Theta(const SimTK::State& s, int i) const { return forces_.getZ(s)[z_index_ + i]; }
  double ThetaDot(const SimTK::State& s, int i) const {
    return forces_.getZ(s)[z_index_ + n_ + i];
  }
  void SetRotor(SimTK::State* s, int i, double theta, double thetadot) const {
    SimTK::Vector& z = forces_.updZ(*s);
    z[z_index_ + i] = theta;
    z[z_index_ + n_ + i] = thetadot;
  }

  double JointTorque(const SimTK::State& s, int i) const {  // tau_J = K (theta - q)
    return drive_.joints[i].K * (Theta(s, i) - links_[i].getOneQ(s, 0));
  }
  double SpringTorque(const SimTK::State& s, int i) const {
    const JointDriveParams& p = drive_.joints[i];
    return JointTorque(s, i) + p.D * (ThetaDot(s, i) - links_[i].getOneU(s, 0));
  }
  double MotorTorque(const SimTK::State& s, int i, double tau_d) const {
    const JointDriveParams& p = drive_.joints[i];
    const double tau = JointTorque(s, i);
    const double tau_dot = p.K * (ThetaDot(s, i) - links_[i].getOneU(s, 0));
    return tau_d - p.K_T * (tau - tau_d) - p.K_S * tau_dot;  // (2.12)
  }
  double FrictionTorque(const SimTK::State& s, int i) const {
    return options_.friction ? -GazFriction(drive_.joints[i], links_[i].getOneU(s, 0)) : 0.0;
  }
  // Hunt-Crossley style stop: k x (1 + c xdot) into the stop, never pulling.
  double LimitTorque(double q, double qdot, int i) const {
    if (q > q_max_[i]) {
      const double x = q - q_max_[i];
      return -drive_.limit_stiffness * x * std::max(0.0, 1 + drive_.limit_dissipation * qdot);
    }
    if (q < q_min_[i]) {
      const double x = q_min_[i] - q;
      return drive_.limit_stiffness * x * std::max(0.0, 1 - drive_.limit_dissipation * qdot);
    }
    return 0;
  }

  // A new control step starts at time t: its work bound starts from zero.
  void StartControlStep(const SimTK::State& s) const {
    evaluations_ = 0;
    in_step_ = true;
    step_time_ = s.getTime();
    step_start_state_ = StateValues(s);
  }

  // q, qdot, theta, thetadot of every joint (theta = q in rigid mode), for the rates below.
  std::vector<double> StateValues(const SimTK::State& s) const {
    std::vector<double> v(4 * n_);
    for (int i = 0; i < n_; ++i) {
      v[i] = links_[i].getOneQ(s, 0);
      v[n_ + i] = links_[i].getOneU(s, 0);
      v[2 * n_ + i] = flexible() ? Theta(s, i) : v[i];
      v[3 * n_ + i] = flexible() ? ThetaDot(s, i) : v[n_ + i];
    }
    return v;
  }

  // Counts one evaluation against the control step's bound; throws StepBudgetError (naming the
  // time, the work done and the fastest-changing state) once the step exceeds it.
  void CountEvaluation(const SimTK::State& s) const {
    if (!in_step_) return;
    const double period = options_.control_period;
    if (period > 0 && !(s.getTime() >= step_time_ && s.getTime() < step_time_ + period * (1 - 1e-9)))
      return;  // between steps: sensors, logs, callbacks at t_k + dt
    if (!budget_failure_.empty()) throw StepBudgetError(budget_failure_);  // a retried step
    if (evaluations_++ == 0) step_start_ = std::chrono::steady_clock::now();
    const double max_evaluations = kEvaluationsPerStep * options_.max_integrator_steps;
    std::string what;
    if (evaluations_ > max_evaluations) {
      what = "the control step needed more than " + FormatExact(options_.max_integrator_steps) +
             " integrator steps (" + FormatExact(static_cast<double>(evaluations_)) +
             " force evaluations)";
    } else if (std::isfinite(options_.max_step_wall_time)) {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start_).count();
      if (wall > options_.max_step_wall_time) {
        what = "the control step took more than " + FormatExact(options_.max_step_wall_time) +
               " s of wall time (" + FormatExact(static_cast<double>(evaluations_)) +
               " force evaluations, about " +
               FormatExact(std::ceil(static_cast<double>(evaluations_) / kEvaluationsPerStep)) +
               " integrator steps)";
      }
    }
    if (what.empty()) return;
    // The fastest-changing state: the largest mean rate of change since the step began.
    const std::vector<double> now = StateValues(s);
    const double elapsed = std::max(s.getTime() - step_time_, 1e-300);
    const char* names[] = {"q", "qdot", "theta", "thetadot"};
    const char* units[] = {"rad/s", "rad/s^2", "rad/s", "rad/s^2"};
    std::string fastest = "none", unit;
    double rate = -1;
    for (size_t k = 0; k < now.size() && k < step_start_state_.size(); ++k) {
      const double r = std::abs(now[k] - step_start_state_[k]) / elapsed;
      if (!(r <= rate)) {  // NaN counts as fastest
        rate = r;
        fastest = std::string(names[k / n_]) + "." + std::to_string(k % n_ + 1);
        unit = units[k / n_];
      }
    }
    budget_failure_ = "simulation diverged at t = " + FormatExact(step_time_) + " s: " + what +
                          " (integrated to t = " + FormatExact(s.getTime()) +
                          " s); fastest-changing state: " + fastest + ", changing at " +
                          FormatExact(rate) + " " + unit +
                          " (bounds: max_integrator_steps, max_step_wall_time)";
    throw StepBudgetError(budget_failure_);
  }

  // (q, u, z, tau_d) => link mobility forces
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const override {
    CountEvaluation(s);
    const SimTK::Vector& tau_d = GetTauD(s);
    for (int i = 0; i < n_; ++i) {
      const double q = links_[i].getOneQ(s, 0), qdot = links_[i].getOneU(s, 0);
      double tau = FrictionTorque(s, i) + LimitTorque(q, qdot, i);
      tau += flexible() ? SpringTorque(s, i) : tau_d[i];
      links_[i].applyOneMobilityForce(s, 0, tau, mobility_forces);
    }
  }

  // (q, u, z, tau_d) => zdot: the rotors' equations (2.11, 2.12).
  void realizeAcceleration(const SimTK::State& s) const override {
    if (!flexible()) return;
    const SimTK::Vector& tau_d = GetTauD(s);
    SimTK::Vector& zdot = forces_.updZDot(s);
    for (int i = 0; i < n_; ++i) {
      zdot[z_index_ + i] = ThetaDot(s, i);
      zdot[z_index_ + n_ + i] =
          (MotorTorque(s, i, tau_d[i]) - SpringTorque(s, i)) / drive_.joints[i].B;
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    double pe = 0;
    for (int i = 0; i < n_; ++i) {
      const double q = links_[i].getOneQ(s, 0);
      if (flexible()) {
        const double dq = Theta(s, i) - q;
        pe += 0.5 * drive_.joints[i].K * dq * dq;
      }
      const double x = q > q_max_[i] ? q - q_max_[i] : q < q_min_[i] ? q_min_[i] - q : 0.0;
      pe += 0.5 * drive_.limit_stiffness * x * x;
    }
    return pe;
  }

  double RotorKineticEnergy(const SimTK::State& s) const {
    double ke = 0;
    if (!flexible()) return ke;
    for (int i = 0; i < n_; ++i) ke += 0.5 * drive_.joints[i].B * ThetaDot(s, i) * ThetaDot(s, i);
    return ke;
  }

  bool dependsOnlyOnPositions() const override { return false; }

 private:
  const SimTK::GeneralForceSubsystem& forces_;
  const DriveParams drive_;
  const RobotOptions options_;
  const std::vector<SimTK::MobilizedBody> links_;
  const int n_;
  std::vector<double> q_min_, q_max_;
  mutable SimTK::DiscreteVariableIndex tau_d_index_;
  mutable SimTK::ZIndex z_index_;
  // The work bound of the current control step (StartControlStep, CountEvaluation).
  mutable int64_t evaluations_ = 0;
  mutable bool in_step_ = false;
  mutable double step_time_ = 0;
  mutable std::chrono::steady_clock::time_point step_start_ = std::chrono::steady_clock::now();
  mutable std::vector<double> step_start_state_;
  // Set once a control step exceeded its bound: the integrator may retry the failed step and
  // report its own failure instead, so the cause is kept here (Robot::step_budget_failure).
  mutable std::string budget_failure_;

 public:
  const std::string& budget_failure() const { return budget_failure_; }
};

}  // namespace

struct Robot::Impl {
  RobotDescription robot;
  DriveParams drive;
  RobotOptions options;
  SimTK::MultibodySystem* system = nullptr;
  SimTK::SimbodyMatterSubsystem* matter = nullptr;
  internal::LinkTree tree;
  const DriveForce* drive_force = nullptr;

  Eigen::VectorXd ReadLinks(const SimTK::State& s, bool rate) const {
    const int n = robot.num_dofs();
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i)
      v(i) = rate ? tree.joint_bodies[i].getOneU(s, 0) : tree.joint_bodies[i].getOneQ(s, 0);
    return v;
  }
  Eigen::VectorXd ReadRotors(const SimTK::State& s, bool rate) const {
    const int n = robot.num_dofs();
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i)
      v(i) = rate ? drive_force->ThetaDot(s, i) : drive_force->Theta(s, i);
    return v;
  }
  void CheckSize(const Eigen::VectorXd& v, const char* what) const {
    if (v.size() != robot.num_dofs()) {
      throw Error(std::string(what) + ": robot '" + robot.name + "' has " +
                  std::to_string(robot.num_dofs()) + " joints, got " +
                  std::to_string(v.size()) + " values");
    }
  }
};

Robot::Robot(const RobotDescription& robot, const DriveParams& drive, const RobotOptions& options,
             SimTK::MultibodySystem* system, SimTK::SimbodyMatterSubsystem* matter,
             SimTK::GeneralForceSubsystem* forces)
    : impl_(std::make_unique<Impl>()) {
  const int n = robot.num_dofs();
  if (static_cast<int>(drive.joints.size()) != n) {
    throw Error("drive parameters" + (drive.source.empty() ? "" : " '" + drive.source + "'") +
                " give " + std::to_string(drive.joints.size()) + " joints, robot '" +
                robot.name + "' has " + std::to_string(n));
  }
  // A NaN, zero or negative bound must not switch the divergence check off.
  if (!(options.max_integrator_steps >= 1) || !std::isfinite(options.max_integrator_steps))
    throw Error("max_integrator_steps = " + FormatExact(options.max_integrator_steps) +
                " must be a finite number >= 1");
  if (!(options.control_period >= 0) || !std::isfinite(options.control_period))
    throw Error("control_period = " + FormatExact(options.control_period) + " s must be >= 0");
  if (!(options.max_step_wall_time > 0))  // infinite: off
    throw Error("max_step_wall_time = " + FormatExact(options.max_step_wall_time) + " s must be > 0");
  impl_->robot = robot;
  impl_->drive = drive;
  impl_->options = options;
  impl_->system = system;
  impl_->matter = matter;
  impl_->tree = internal::BuildLinkTree(robot, options.X_WB, matter);

  for (int i = 0; i < n; ++i) {
    const JointDriveParams& p = drive.joints[i];
    if (options.joints == JointMode::kFlexible && !(p.K > 0 && p.B > 0)) {
      throw Error("drive parameters '" + drive.source + "': joint '" +
                  robot.movable_joint(i).name + "' needs K > 0 and B > 0 for flexible joints");
    }
  }
  auto* drive_force =
      new DriveForce(*forces, robot, drive, options, impl_->tree.joint_bodies);
  SimTK::Force::Custom(*forces, drive_force);
  impl_->drive_force = drive_force;
}

Robot::~Robot() = default;

const RobotDescription& Robot::description() const { return impl_->robot; }
const DriveParams& Robot::drive() const { return impl_->drive; }
const RobotOptions& Robot::options() const { return impl_->options; }
int Robot::num_dofs() const { return impl_->robot.num_dofs(); }

Eigen::VectorXd Robot::q(const SimTK::State& s) const { return impl_->ReadLinks(s, false); }
Eigen::VectorXd Robot::qdot(const SimTK::State& s) const { return impl_->ReadLinks(s, true); }
Eigen::VectorXd Robot::theta(const SimTK::State& s) const {
  return flexible() ? impl_->ReadRotors(s, false) : q(s);
}
Eigen::VectorXd Robot::thetadot(const SimTK::State& s) const {
  return flexible() ? impl_->ReadRotors(s, true) : qdot(s);
}
Eigen::VectorXd Robot::tau_J(const SimTK::State& s) const {
  if (!flexible()) return tau_d(s);
  Eigen::VectorXd tau(num_dofs());
  for (int i = 0; i < num_dofs(); ++i) tau(i) = impl_->drive_force->JointTorque(s, i);
  return tau;
}
Eigen::VectorXd Robot::tau_m(const SimTK::State& s) const {
  if (!flexible()) return tau_d(s);
  const SimTK::Vector& tau_d = impl_->drive_force->GetTauD(s);
  Eigen::VectorXd tau(num_dofs());
  for (int i = 0; i < num_dofs(); ++i) tau(i) = impl_->drive_force->MotorTorque(s, i, tau_d[i]);
  return tau;
}
Eigen::VectorXd Robot::tau_d(const SimTK::State& s) const {
  const SimTK::Vector& v = impl_->drive_force->GetTauD(s);
  return Eigen::Map<const Eigen::VectorXd>(&v[0], v.size());
}
Eigen::VectorXd Robot::tau_friction(const SimTK::State& s) const {
  Eigen::VectorXd tau(num_dofs());
  for (int i = 0; i < num_dofs(); ++i) tau(i) = impl_->drive_force->FrictionTorque(s, i);
  return tau;
}

Eigen::Isometry3d Robot::CalcLinkPose(const SimTK::State& s, int link) const {
  const internal::LinkFrame& f = impl_->tree.link_frames.at(link);
  return internal::ToIsometry(
      impl_->matter->getMobilizedBody(f.body).getBodyTransform(s) * f.X_BL);
}

void Robot::SetConfiguration(SimTK::State* s, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& qdot,
                             const Eigen::VectorXd& tau_J_preload) const {
  impl_->CheckSize(q, "set_q");
  impl_->CheckSize(qdot, "set_q (qdot)");
  for (int i = 0; i < num_dofs(); ++i) {
    impl_->tree.joint_bodies[i].setOneQ(*s, 0, q(i));
    impl_->tree.joint_bodies[i].setOneU(*s, 0, qdot(i));
  }
  if (!flexible()) return;
  impl_->CheckSize(tau_J_preload, "set_q (preload)");
  for (int i = 0; i < num_dofs(); ++i)
    impl_->drive_force->SetRotor(s, i, q(i) + tau_J_preload(i) / impl_->drive.joints[i].K,
                                 qdot(i));
}

void Robot::SetMotorState(SimTK::State* s, const Eigen::VectorXd& theta,
                          const Eigen::VectorXd& thetadot) const {
  if (!flexible()) throw Error("set_theta: the robot has rigid joints, there are no motors");
  impl_->CheckSize(theta, "set_theta");
  impl_->CheckSize(thetadot, "set_theta (thetadot)");
  for (int i = 0; i < num_dofs(); ++i) impl_->drive_force->SetRotor(s, i, theta(i), thetadot(i));
}

const std::string& Robot::step_budget_failure() const {
  return impl_->drive_force->budget_failure();
}

void Robot::SetCommandedTorque(SimTK::State* s, const Eigen::VectorXd& tau_d) const {
  impl_->CheckSize(tau_d, "tau_d");
  SimTK::Vector& v = impl_->drive_force->UpdTauD(s);
  for (int i = 0; i < num_dofs(); ++i) v[i] = tau_d(i);
  // The simulation commands a torque once per control step, before integrating it.
  impl_->drive_force->StartControlStep(*s);
}

double Robot::CalcMechanicalEnergy(const SimTK::State& s) const {
  return impl_->system->calcEnergy(s) + impl_->drive_force->RotorKineticEnergy(s);
}

}  // namespace clampsim::robot

namespace clampsim::robot {

LinkBody GetLinkBody(const Robot& robot, int link) {
  const internal::LinkFrame& f = robot.impl_->tree.link_frames.at(link);
  return {f.body, f.X_BL};
}

}  // namespace clampsim::robot
