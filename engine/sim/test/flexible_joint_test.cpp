// Physics of the flexible-joint plant through the simulation loop: energy, the analytic
// frequency of one flexible joint, the reduction to M-bar dynamics under a stiff torque loop
// (thesis 2.13-2.14), rigid mode, friction and joint-limit stops.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "control/joint_controllers.h"
#include "robot/robot_description.h"
#include "sim/simulation.h"
#include "sim/test/panda_test_support.h"

namespace clampsim::sim {
namespace {

namespace fs = std::filesystem;
using test::PandaDrive;
const std::string& kPanda = test::kPandaUrdf;
Eigen::VectorXd Home() { return test::PandaHome(); }

std::string WriteOneJointUrdf(double I_zz) {
  std::ostringstream urdf;
  urdf << R"(<robot name="one">
  <link name="base"/>
  <link name="arm">
    <inertial><origin xyz="0 0 0"/><mass value="1"/>
      <inertia ixx=")" << I_zz << R"(" iyy=")" << I_zz << R"(" izz=")" << I_zz
                      << R"(" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="j" type="continuous"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/></joint>
</robot>)";
  return test::WriteTempFile("clampsim_one_joint.urdf", urdf.str());
}

// Tests that with motor torque, gravity, damping and friction off the total energy (link and
// rotor kinetic plus spring potential) stays within 1e-6 relative over 2 s.
TEST(FlexibleJointTest, EnergyIsConservedWithoutDrivesAndDamping) {
  SimulationOptions options;
  options.duration = 2;
  options.gravity_W.setZero();
  options.accuracy = 1e-9;
  Simulation sim(options);
  robot::RobotOptions robot_options;
  robot_options.joint_limits = false;
  robot::DriveParams drive = PandaDrive(/*K_T=*/0, /*D=*/0);
  for (auto& p : drive.joints) p.K_S = 0;  // the loop's K_S taudot would dissipate energy
  sim.AddRobot(robot::LoadUrdf(kPanda), drive, robot_options);
  Eigen::VectorXd qdot(7), theta_offset(7);
  qdot << 0.4, -0.3, 0.5, 0.3, -0.6, 0.5, 0.8;
  theta_offset << 0.002, -0.003, 0.001, 0.002, -0.004, 0.003, 0.002;
  sim.SetConfiguration(Home(), qdot, /*preload=*/false);
  sim.SetMotorState(Home() + theta_offset, -qdot);
  // tau_d = 0 and K_T = K_S = 0 leave the motors unactuated: tau_m = 0.
  const double e0 = sim.energy();
  ASSERT_GT(e0, 0.1);
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    sim.Step(1);
    worst = std::max(worst, std::abs(sim.energy() - e0) / e0);
  }
  std::printf("max relative energy change over 2 s: %.3g (E0 = %.4g J)\n", worst, e0);
  EXPECT_LT(worst, 1e-6) << "E0 = " << e0 << " J";
  // The run really moved: links and motors exchanged energy through the springs.
  EXPECT_GT((sim.q() - Home()).norm(), 0.1);
}

// Tests that one free flexible joint rings at the analytic frequency sqrt(K (1/B + 1/I)).
TEST(FlexibleJointTest, SingleJointRingsAtAnalyticFrequency) {
  const double K = 200, B = 0.05, I = 0.02;
  const double omega = std::sqrt(K * (1 / B + 1 / I));
  SimulationOptions options;
  options.gravity_W.setZero();
  options.accuracy = 1e-8;
  Simulation sim(options);
  robot::DriveParams drive;
  robot::JointDriveParams p;
  p.K = K;
  p.B = B;
  drive.joints = {p};
  sim.AddRobot(robot::LoadUrdf(WriteOneJointUrdf(I)), drive, robot::RobotOptions{});
  sim.SetConfiguration(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), false);
  sim.SetMotorState(Eigen::VectorXd::Constant(1, 0.01), Eigen::VectorXd::Zero(1));
  // Zero crossings of the spring deflection theta - q, linearly interpolated.
  std::vector<double> crossings;
  double previous = 0.01;
  for (int k = 0; k < 2000; ++k) {
    sim.Step(1);
    const double x = sim.theta()(0) - sim.q()(0);
    if ((previous > 0) != (x > 0))
      crossings.push_back(sim.time() - 1e-3 * x / (x - previous));
    previous = x;
  }
  ASSERT_GE(crossings.size(), 10u);
  const double half_period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  const double measured = M_PI / half_period;
  std::printf("measured %.6g rad/s, analytic %.6g rad/s\n", measured, omega);
  EXPECT_NEAR(measured / omega, 1.0, 0.01) << "omega = " << omega << " rad/s";
}

// Integrates Mbar(q) qdd + C(q, qd) qd + g(q) = tau_d (2.13) with RK4, tau_d held per control
// period as the plant holds it.
struct MbarReference {
  const robot::RigidModel& model;
  bool use_mbar;
  Eigen::VectorXd Accel(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                        const Eigen::VectorXd& tau) const {
    const Eigen::MatrixXd M = use_mbar ? model.CalcMbar(q) : model.CalcMassMatrix(q);
    return M.ldlt().solve(tau - model.CalcCoriolisTorques(q, qd) - model.CalcGravityTorques(q));
  }
  void Step(double h, const Eigen::VectorXd& tau, Eigen::VectorXd* q, Eigen::VectorXd* qd) const {
    const Eigen::VectorXd k1q = *qd, k1v = Accel(*q, *qd, tau);
    const Eigen::VectorXd k2q = *qd + h / 2 * k1v, k2v = Accel(*q + h / 2 * k1q, k2q, tau);
    const Eigen::VectorXd k3q = *qd + h / 2 * k2v, k3v = Accel(*q + h / 2 * k2q, k3q, tau);
    const Eigen::VectorXd k4q = *qd + h * k3v, k4v = Accel(*q + h * k3q, k4q, tau);
    *q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    *qd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
};

// Tests that with a stiff internal torque loop the flexible Panda follows the rigid model with
// M-bar = M + (I + K_T)^-1 B (2.13-2.14), and clearly better than the rigid model with M.
TEST(FlexibleJointTest, StiffTorqueLoopFollowsMbarDynamics) {
  const double K_T = 20;
  SimulationOptions options;
  options.accuracy = 1e-7;
  Simulation sim(options);
  sim.AddRobot(robot::LoadUrdf(kPanda), PandaDrive(K_T, 5), robot::RobotOptions{});
  sim.SetConfiguration(Home(), Eigen::VectorXd::Zero(7), true);
  // A PD law with gravity compensation tracking a smooth move of 0.3 rad on every joint, slow
  // enough that the torque and torque-rate limits never act (both models see the same law).
  const Eigen::VectorXd goal = Home() + Eigen::VectorXd::Constant(7, 0.3);
  double t_now = 0;
  Eigen::VectorXd kp(7), kd(7);
  kp << 300, 300, 300, 300, 60, 40, 15;
  kd << 30, 30, 30, 30, 6, 4, 1.5;
  const robot::RigidModel& model = sim.model();
  auto law = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd) -> Eigen::VectorXd {
    const double x = std::min(1.0, t_now / 0.4);
    const Eigen::VectorXd q_d = Home() + x * x * x * (10 - 15 * x + 6 * x * x) * (goal - Home());
    return kp.cwiseProduct(q_d - q) - kd.cwiseProduct(qd) + model.CalcGravityTorques(q);
  };
  sim.SetController(std::make_unique<control::FunctionController>(
      "pd", [&](const control::JointSensors& s) { return law(s.q, s.qdot); }));

  const MbarReference with_mbar{model, true}, with_m{model, false};
  Eigen::VectorXd q_bar = Home(), qd_bar = Eigen::VectorXd::Zero(7);
  Eigen::VectorXd q_m = Home(), qd_m = Eigen::VectorXd::Zero(7);
  double err_mbar = 0, err_m = 0, motion = 0;
  double max_rate = 0;
  Eigen::VectorXd last_tau = sim.model().CalcGravityTorques(Home());
  for (int k = 0; k < 600; ++k) {
    t_now = k * 1e-3;
    // Each model gets the torque its own state commands, held over the period.
    const Eigen::VectorXd tau_bar = law(q_bar, qd_bar), tau_m = law(q_m, qd_m);
    for (int sub = 0; sub < 10; ++sub) {
      with_mbar.Step(1e-4, tau_bar, &q_bar, &qd_bar);
      with_m.Step(1e-4, tau_m, &q_m, &qd_m);
    }
    sim.Step(1);
    max_rate = std::max(max_rate, (sim.tau_d() - last_tau).cwiseAbs().maxCoeff() / 1e-3);
    last_tau = sim.tau_d();
    const Eigen::VectorXd q = sim.q();
    err_mbar = std::max(err_mbar, (q - q_bar).cwiseAbs().maxCoeff());
    err_m = std::max(err_m, (q - q_m).cwiseAbs().maxCoeff());
    motion = std::max(motion, (q - Home()).cwiseAbs().maxCoeff());
  }
  std::printf("max |q - q_Mbar| = %.3g rad, max |q - q_M| = %.3g rad, motion %.3g rad\n",
              err_mbar, err_m, motion);
  EXPECT_GT(motion, 0.2);
  EXPECT_LT(max_rate, 1000);  // the torque-rate limit never acted
  EXPECT_LT(err_mbar, 0.01 * motion) << "err_mbar " << err_mbar << ", err_m " << err_m;
  EXPECT_LT(err_mbar, err_m / 3) << "err_mbar " << err_mbar << ", err_m " << err_m;
}

// Tests that the rigid mode has no motor side: theta = q and the joint torque is the command.
TEST(FlexibleJointTest, RigidModeAppliesTheCommandDirectly) {
  Simulation sim(SimulationOptions{});
  robot::RobotOptions rigid;
  rigid.joints = robot::JointMode::kRigid;
  sim.AddRobot(robot::LoadUrdf(kPanda), PandaDrive(5, 5), rigid);
  sim.SetConfiguration(Home(), Eigen::VectorXd::Zero(7), true);
  sim.SetController(std::make_unique<control::PdGravityController>(
      Home(), Eigen::VectorXd::Constant(7, 100), Eigen::VectorXd::Constant(7, 10)));
  sim.Step(50);
  EXPECT_EQ(sim.theta(), sim.q());
  EXPECT_EQ(sim.tau_J(), sim.tau_d());
  EXPECT_LT((sim.q() - Home()).cwiseAbs().maxCoeff(), 1e-6);
}

// Tests that plant friction follows Gaz et al.'s sigmoid, is zero at rest and opposes motion.
TEST(FlexibleJointTest, FrictionOpposesMotionAndVanishesAtRest) {
  robot::RobotOptions options;
  options.friction = true;
  const robot::DriveParams drive = PandaDrive(5, 5);
  Eigen::VectorXd qdot(7);
  qdot << 0.5, -0.5, 1.0, -1.0, 0.2, -0.2, 2.0;
  // Read through the log to go through the public path: tau_f at t = 0.
  const fs::path out = fs::temp_directory_path() / "clampsim_friction_test";
  fs::remove_all(out);
  SimulationOptions logged;
  logged.out_dir = out.string();
  logged.duration = 0.001;
  Simulation sim(logged);
  sim.AddRobot(robot::LoadUrdf(kPanda), drive, options);
  sim.SetConfiguration(Home(), qdot, true);
  sim.Log({"tau_f"});
  sim.Run();
  std::ifstream in(out / "log.csv");
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  std::stringstream cells(row);
  for (int i = 0; i < 7; ++i) {
    std::string cell;
    std::getline(cells, cell, ',');
    const double tau_f = std::stod(cell);
    const robot::JointDriveParams& p = drive.joints[i];
    const double expected =
        -(p.friction_A / (1 + std::exp(-p.friction_alpha * (qdot(i) + p.friction_phi))) -
          p.friction_A / (1 + std::exp(-p.friction_alpha * p.friction_phi)));
    EXPECT_NEAR(tau_f, expected, 1e-12) << "joint " << i + 1;
    EXPECT_LT(tau_f * qdot(i), 0) << "joint " << i + 1;
  }
}

// Tests that a joint driven into its limit is held near it by the compliant stop.
TEST(FlexibleJointTest, JointLimitStopHoldsTheJoint) {
  SimulationOptions options;
  options.gravity_W.setZero();
  Simulation sim(options);
  sim.AddRobot(robot::LoadUrdf(kPanda), PandaDrive(5, 5), robot::RobotOptions{});
  sim.SetConfiguration(Home(), Eigen::VectorXd::Zero(7), true);
  // Push joint 4 (upper limit -0.0698 rad) upward with 40 Nm, lightly damped, for 1.5 s.
  sim.SetController(std::make_unique<control::FunctionController>(
      "push", [](const control::JointSensors& s) {
        Eigen::VectorXd tau = Eigen::VectorXd::Zero(7);
        tau(3) = 40 - 5 * s.qdot(3);
        return tau;
      }));
  sim.Step(1500);
  const double q4 = sim.q()(3);
  EXPECT_GT(q4, -0.0698);             // it reached the stop
  EXPECT_LT(q4, -0.0698 + 40 / 2e4 * 1.5);  // and the stop holds it at about tau / k
}

}  // namespace
}  // namespace clampsim::sim
