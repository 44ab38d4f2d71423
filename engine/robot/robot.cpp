#include "robot/robot.h"

#include <cmath>

#include <Simbody.h>

#include "common/error.h"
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
// the flexible coupling K (theta - q) + D (thetadot - qdot) (2.10-2.11), the torque loop
// tau_m = tau_d - K_T (tau - tau_d) - K_S taudot (2.12) acting on the rotor, the rigid-mode
// direct torque, and plant friction on the link side.
class DriveForce final : public SimTK::Force::Custom::Implementation {
 public:
  DriveForce(const SimTK::GeneralForceSubsystem& forces, const DriveParams& drive,
             const RobotOptions& options, std::vector<SimTK::MobilizedBody> links,
             std::vector<SimTK::MobilizedBody> rotors)
      : forces_(forces), drive_(drive), options_(options), links_(std::move(links)),
        rotors_(std::move(rotors)) {}

  void realizeTopology(SimTK::State& state) const override {
    tau_d_index_ = forces_.allocateDiscreteVariable(
        state, SimTK::Stage::Dynamics,
        new SimTK::Value<SimTK::Vector>(SimTK::Vector(static_cast<int>(links_.size()), 0.0)));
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

  double SpringTorque(const SimTK::State& s, int i) const {  // tau_J incl. damping
    const JointDriveParams& p = drive_.joints[i];
    return p.K * (rotors_[i].getOneQ(s, 0) - links_[i].getOneQ(s, 0)) +
           p.D * (rotors_[i].getOneU(s, 0) - links_[i].getOneU(s, 0));
  }
  double MotorTorque(const SimTK::State& s, int i) const {
    const JointDriveParams& p = drive_.joints[i];
    const double tau = p.K * (rotors_[i].getOneQ(s, 0) - links_[i].getOneQ(s, 0));
    const double tau_dot = p.K * (rotors_[i].getOneU(s, 0) - links_[i].getOneU(s, 0));
    const double tau_d = GetTauD(s)[i];
    return tau_d - p.K_T * (tau - tau_d) - p.K_S * tau_dot;  // (2.12)
  }
  double FrictionTorque(const SimTK::State& s, int i) const {
    return options_.friction ? -GazFriction(drive_.joints[i], links_[i].getOneU(s, 0)) : 0.0;
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const override {
    const SimTK::Vector& tau_d = GetTauD(s);
    for (size_t j = 0; j < links_.size(); ++j) {
      const int i = static_cast<int>(j);
      double tau_link = FrictionTorque(s, i);
      if (rotors_.empty()) {
        tau_link += tau_d[i];
      } else {
        const double spring = SpringTorque(s, i);
        tau_link += spring;
        rotors_[i].applyOneMobilityForce(s, 0, MotorTorque(s, i) - spring, mobility_forces);
      }
      links_[i].applyOneMobilityForce(s, 0, tau_link, mobility_forces);
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    double pe = 0;
    for (size_t j = 0; j < rotors_.size(); ++j) {
      const double dq = rotors_[j].getOneQ(s, 0) - links_[j].getOneQ(s, 0);
      pe += 0.5 * drive_.joints[j].K * dq * dq;
    }
    return pe;
  }

  bool dependsOnlyOnPositions() const override { return false; }

 private:
  const SimTK::GeneralForceSubsystem& forces_;
  const DriveParams drive_;
  const RobotOptions options_;
  const std::vector<SimTK::MobilizedBody> links_;
  const std::vector<SimTK::MobilizedBody> rotors_;
  mutable SimTK::DiscreteVariableIndex tau_d_index_;
};

}  // namespace

struct Robot::Impl {
  RobotDescription robot;
  DriveParams drive;
  RobotOptions options;
  SimTK::MultibodySystem* system = nullptr;
  SimTK::SimbodyMatterSubsystem* matter = nullptr;
  internal::LinkTree tree;
  std::vector<SimTK::MobilizedBody> rotors;
  const DriveForce* drive_force = nullptr;

  Eigen::VectorXd Read(const SimTK::State& s, const std::vector<SimTK::MobilizedBody>& bodies,
                       bool rate) const {
    Eigen::VectorXd v(bodies.size());
    for (size_t i = 0; i < bodies.size(); ++i)
      v(static_cast<int>(i)) = rate ? bodies[i].getOneU(s, 0) : bodies[i].getOneQ(s, 0);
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
  impl_->robot = robot;
  impl_->drive = drive;
  impl_->options = options;
  impl_->system = system;
  impl_->matter = matter;
  impl_->tree = internal::BuildLinkTree(robot, options.X_WB, matter);

  if (options.joints == JointMode::kFlexible) {
    // Spong's reduced model: each rotor spins about a Ground-fixed axis through its centre of
    // mass, so it adds only B about its axis and no gravity or gyroscopic coupling. A thin
    // disc (B/2, B/2, B) satisfies Simbody's inertia triangle inequality.
    for (int i = 0; i < n; ++i) {
      const double B = drive.joints[i].B;
      SimTK::Body::Rigid rotor(
          SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::Inertia(B / 2, B / 2, B)));
      impl_->rotors.push_back(
          SimTK::MobilizedBody::Pin(matter->updGround(), SimTK::Transform(), rotor,
                                    SimTK::Transform()));
    }
  }
  auto* drive_force =
      new DriveForce(*forces, drive, options, impl_->tree.joint_bodies, impl_->rotors);
  SimTK::Force::Custom(*forces, drive_force);
  impl_->drive_force = drive_force;

  if (options.joint_limits) {
    for (int i = 0; i < n; ++i) {
      const JointDescription& j = robot.movable_joint(i);
      if (j.type == JointType::kContinuous || j.q_max >= 1e29) continue;
      SimTK::Force::MobilityLinearStop(*forces, impl_->tree.joint_bodies[i],
                                       SimTK::MobilizerQIndex(0), drive.limit_stiffness,
                                       drive.limit_dissipation, j.q_min, j.q_max);
    }
  }
}

Robot::~Robot() = default;

const RobotDescription& Robot::description() const { return impl_->robot; }
const DriveParams& Robot::drive() const { return impl_->drive; }
const RobotOptions& Robot::options() const { return impl_->options; }
int Robot::num_dofs() const { return impl_->robot.num_dofs(); }

Eigen::VectorXd Robot::q(const SimTK::State& s) const {
  return impl_->Read(s, impl_->tree.joint_bodies, false);
}
Eigen::VectorXd Robot::qdot(const SimTK::State& s) const {
  return impl_->Read(s, impl_->tree.joint_bodies, true);
}
Eigen::VectorXd Robot::theta(const SimTK::State& s) const {
  return flexible() ? impl_->Read(s, impl_->rotors, false) : q(s);
}
Eigen::VectorXd Robot::thetadot(const SimTK::State& s) const {
  return flexible() ? impl_->Read(s, impl_->rotors, true) : qdot(s);
}
Eigen::VectorXd Robot::tau_J(const SimTK::State& s) const {
  if (!flexible()) return tau_d(s);
  Eigen::VectorXd tau(num_dofs());
  for (int i = 0; i < num_dofs(); ++i)
    tau(i) = impl_->drive.joints[i].K * (impl_->rotors[i].getOneQ(s, 0) -
                                         impl_->tree.joint_bodies[i].getOneQ(s, 0));
  return tau;
}
Eigen::VectorXd Robot::tau_m(const SimTK::State& s) const {
  if (!flexible()) return tau_d(s);
  Eigen::VectorXd tau(num_dofs());
  for (int i = 0; i < num_dofs(); ++i) tau(i) = impl_->drive_force->MotorTorque(s, i);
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
  for (int i = 0; i < num_dofs(); ++i) {
    impl_->rotors[i].setOneQ(*s, 0, q(i) + tau_J_preload(i) / impl_->drive.joints[i].K);
    impl_->rotors[i].setOneU(*s, 0, qdot(i));
  }
}

void Robot::SetMotorState(SimTK::State* s, const Eigen::VectorXd& theta,
                          const Eigen::VectorXd& thetadot) const {
  if (!flexible()) throw Error("set_theta: the robot has rigid joints, there are no motors");
  impl_->CheckSize(theta, "set_theta");
  impl_->CheckSize(thetadot, "set_theta (thetadot)");
  for (int i = 0; i < num_dofs(); ++i) {
    impl_->rotors[i].setOneQ(*s, 0, theta(i));
    impl_->rotors[i].setOneU(*s, 0, thetadot(i));
  }
}

void Robot::SetCommandedTorque(SimTK::State* s, const Eigen::VectorXd& tau_d) const {
  impl_->CheckSize(tau_d, "tau_d");
  SimTK::Vector& v = impl_->drive_force->UpdTauD(s);
  for (int i = 0; i < num_dofs(); ++i) v[i] = tau_d(i);
}

double Robot::CalcMechanicalEnergy(const SimTK::State& s) const {
  return impl_->system->calcEnergy(s);
}

}  // namespace clampsim::robot
