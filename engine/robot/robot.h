#pragma once
// The simulated robot (the plant): links from a RobotDescription in a Simbody system, with
// flexible joints (thesis 2.10-2.11: one rotor inertia B per joint, coupled to its link by a
// torsional spring K; rotor angle and rate are continuous Simbody z states) or rigid ones (2.9),
// the internal torque loop (2.12), compliant joint-limit stops and optional joint friction. It reads its signals from a Simbody State and holds the commanded joint torque
// tau_d in a discrete state variable, so a step's command is part of the State.
#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/error.h"
#include "robot/drive_params.h"
#include "robot/robot_description.h"

namespace SimTK {
class State;
class MultibodySystem;
class SimbodyMatterSubsystem;
class GeneralForceSubsystem;
}  // namespace SimTK

namespace clampsim::robot {

class Robot;
struct LinkBody;
LinkBody GetLinkBody(const Robot& robot, int link);  // simbody_frames.h

enum class JointMode { kFlexible, kRigid };

struct RobotOptions {
  JointMode joints = JointMode::kFlexible;
  bool friction = false;           // Gaz et al. joint friction in the plant
  bool joint_limits = true;        // compliant stops at the URDF limits
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // base pose in the world
  // Work bound of one control step (from one SetCommandedTorque to the next): a step needing
  // more integrator steps ends the run as diverged instead of hanging. Counted as drive-force
  // evaluations, kEvaluationsPerStep per integrator step (the most any offered Runge-Kutta
  // method takes, RungeKuttaFeldberg's 6 stages), so the bound, and a run's ending, are the same
  // on every machine. A wall-time bound is available for interactive use but off by default
  // (infinite): with it, a loaded machine could end a run that an idle one completes.
  // 1e4 steps of 0.1 us within a 1 ms control step: a step size no experiment here needs
  // (error-controlled runs take 1-50 steps per control step), and a bound a diverging run
  // reaches in about a second.
  double max_integrator_steps = 1e4;
  double max_step_wall_time = std::numeric_limits<double>::infinity();  // s
  // The control period, s: only evaluations inside [t_k, t_k + control_period) count, and the
  // clock starts at the first of them, so slow work between steps (callbacks, tree builds)
  // never counts. 0: every evaluation after SetCommandedTorque counts.
  double control_period = 0;
};

constexpr int kEvaluationsPerStep = 6;

// The error a control step that exceeds its work bound throws; its message starts with
// "simulation diverged at t = ".
class StepBudgetError : public Error {
 public:
  using Error::Error;
};

class Robot {
 public:
  // Adds bodies and forces to the given system; call before the system's realizeTopology().
  Robot(const RobotDescription& robot, const DriveParams& drive, const RobotOptions& options,
        SimTK::MultibodySystem* system, SimTK::SimbodyMatterSubsystem* matter,
        SimTK::GeneralForceSubsystem* forces);
  ~Robot();
  Robot(const Robot&) = delete;
  Robot& operator=(const Robot&) = delete;

  const RobotDescription& description() const;
  const DriveParams& drive() const;
  const RobotOptions& options() const;
  int num_dofs() const;
  bool flexible() const { return options().joints == JointMode::kFlexible; }

  // Signals, all n-vectors in q order. In rigid mode theta = q and tau_J = tau_d.
  Eigen::VectorXd q(const SimTK::State& s) const;
  Eigen::VectorXd qdot(const SimTK::State& s) const;
  Eigen::VectorXd theta(const SimTK::State& s) const;
  Eigen::VectorXd thetadot(const SimTK::State& s) const;
  Eigen::VectorXd tau_J(const SimTK::State& s) const;    // K (theta - q)  (2.10)
  Eigen::VectorXd tau_m(const SimTK::State& s) const;    // motor torque of the loop (2.12)
  Eigen::VectorXd tau_d(const SimTK::State& s) const;    // command held over the step
  Eigen::VectorXd tau_friction(const SimTK::State& s) const;  // friction acting on the links
  Eigen::Isometry3d CalcLinkPose(const SimTK::State& s, int link) const;  // X_WL; Position

  // Sets link angles and rates; the motors are placed so that the springs carry tau_J_preload
  // (pass g(q) to start in static equilibrium), and their rates equal the links'.
  void SetConfiguration(SimTK::State* s, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                        const Eigen::VectorXd& tau_J_preload) const;
  void SetMotorState(SimTK::State* s, const Eigen::VectorXd& theta,
                     const Eigen::VectorXd& thetadot) const;
  void SetCommandedTorque(SimTK::State* s, const Eigen::VectorXd& tau_d) const;
  // The StepBudgetError message once a control step exceeded its work bound, else empty.
  const std::string& step_budget_failure() const;

  // Kinetic energy of links and rotors plus all potential energy (springs, gravity, stops).
  double CalcMechanicalEnergy(const SimTK::State& s) const;

 private:
  friend LinkBody GetLinkBody(const Robot& robot, int link);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clampsim::robot
