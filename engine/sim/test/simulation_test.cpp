// The control loop: command limits, callback timing, logging, divergence and the
// gravity-compensated hold.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/error.h"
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

std::unique_ptr<Simulation> MakePanda(SimulationOptions options = {}) {
  auto sim = std::make_unique<Simulation>(options);
  sim->AddRobot(robot::LoadUrdf(kPanda), PandaDrive(5, 5), robot::RobotOptions{});
  sim->SetConfiguration(Home(), Eigen::VectorXd::Zero(7), true);
  return sim;
}

// Tests that commands are clipped to the joint torque limits and their rate to 1000 Nm/s.
TEST(SimulationTest, CommandsRespectTorqueAndRateLimits) {
  auto sim = MakePanda();
  sim->SetController(std::make_unique<control::FunctionController>(
      "big", [](const control::JointSensors&) { return Eigen::VectorXd::Constant(7, 500.0); }));
  sim->Step(1);
  // The first command is taken as is (the springs already carry g(q)), clipped to tau_max.
  Eigen::VectorXd tau_max(7);
  tau_max << 87, 87, 87, 87, 12, 12, 12;
  EXPECT_EQ(sim->tau_d(), tau_max);
  sim->SetController(std::make_unique<control::FunctionController>(
      "zero", [](const control::JointSensors&) { return Eigen::VectorXd::Zero(7); }));
  sim->Step(1);
  // 1000 Nm/s at 1 ms: at most 1 Nm per step.
  EXPECT_TRUE(sim->tau_d().isApprox(tau_max - Eigen::VectorXd::Ones(7), 1e-12));
}

// Tests that `at` fires once at the first step at or after its time and `every` periodically.
TEST(SimulationTest, CallbacksFireAtTheirTimes) {
  SimulationOptions options;
  options.duration = 1.0;
  auto sim = MakePanda(options);
  std::vector<double> at_times, every_times;
  sim->At(0.0105, [&](Simulation& s) { at_times.push_back(s.time()); });
  sim->Every(0.1, [&](Simulation& s) { every_times.push_back(s.time()); });
  sim->Run();
  ASSERT_EQ(at_times.size(), 1u);
  EXPECT_NEAR(at_times[0], 0.011, 1e-12);
  ASSERT_EQ(every_times.size(), 9u);  // 0.1 ... 0.9; t = 1.0 is the end, no step starts there
  for (size_t i = 0; i < every_times.size(); ++i)
    EXPECT_NEAR(every_times[i], 0.1 * (i + 1), 1e-9);
  EXPECT_EQ(sim->status(), RunStatus::kCompleted);
}

// Tests that a stop request ends the run after the current step with the reason.
TEST(SimulationTest, StopEndsTheRunWithItsReason) {
  SimulationOptions options;
  options.duration = 1.0;
  auto sim = MakePanda(options);
  sim->At(0.2, [](Simulation& s) { s.Stop("enough"); });
  sim->Run();
  EXPECT_EQ(sim->status(), RunStatus::kStopped);
  EXPECT_EQ(sim->stop_reason(), "enough");
  EXPECT_NEAR(sim->time(), 0.2, 1e-12);
}

// Tests that the log expands vectors, selects components, and rejects unknown names.
TEST(SimulationTest, LogColumnsExpandAndUnknownSignalsAreErrors) {
  const fs::path out = fs::temp_directory_path() / "clampsim_log_test";
  fs::remove_all(out);
  SimulationOptions options;
  options.duration = 0.01;
  options.out_dir = out.string();
  auto sim = MakePanda(options);
  EXPECT_THROW(sim->Log({"t", "torque"}), Error);
  EXPECT_THROW(sim->Log({"q.8"}), Error);
  sim->Log({"t", "q", "tau_J.2", "x_flange"}, 0.005);
  sim->Run();
  std::ifstream in(out / "log.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,q.1,q.2,q.3,q.4,q.5,q.6,q.7,tau_J.2,x_flange.1,x_flange.2,x_flange.3");
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  EXPECT_EQ(rows.size(), 2u);  // t = 0 and 0.005
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

// Tests that a diverging run stops with a message naming the time and the quantity, and
// records it in the summary.
TEST(SimulationTest, DivergenceStopsWithTimeAndQuantity) {
  const fs::path out = fs::temp_directory_path() / "clampsim_divergence_test";
  fs::remove_all(out);
  SimulationOptions options;
  options.duration = 2;
  options.max_speed = 0.5;  // rad/s: an unrealistically low bound the robot will cross
  options.gravity_W.setZero();
  options.out_dir = out.string();
  auto sim = MakePanda(options);
  sim->SetController(std::make_unique<control::FunctionController>(
      "spin", [](const control::JointSensors&) {
        Eigen::VectorXd tau = Eigen::VectorXd::Zero(7);
        tau(0) = 20;
        return tau;
      }));
  try {
    sim->Run();
    FAIL() << "no divergence";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("simulation diverged at t = ", 0), 0u) << message;
    EXPECT_NE(message.find("s: qdot.1 = "), std::string::npos) << message;
    EXPECT_NE(message.find("rad/s exceeds the bound 0.5 rad/s"), std::string::npos) << message;
  }
  EXPECT_EQ(sim->status(), RunStatus::kDiverged);
  std::ifstream in(out / "summary.json");
  std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(summary.find("\"status\": \"diverged\""), std::string::npos);
}

// Tests that a gravity-compensated PD hold at home drifts less than 1e-4 rad over 5 s.
TEST(SimulationTest, GravityCompensatedHoldDoesNotDrift) {
  SimulationOptions options;
  options.duration = 5;
  auto sim = MakePanda(options);
  sim->SetController(std::make_unique<control::PdGravityController>(
      Home(), Eigen::VectorXd::Constant(7, 600), Eigen::VectorXd::Constant(7, 50)));
  double drift = 0;
  sim->Every(0.01, [&](Simulation& s) {
    drift = std::max(drift, (s.q() - Home()).cwiseAbs().maxCoeff());
  });
  sim->Run();
  drift = std::max(drift, (sim->q() - Home()).cwiseAbs().maxCoeff());
  std::printf("hold drift over 5 s: %.3g rad\n", drift);
  EXPECT_LT(drift, 1e-4);
}

// Tests that bad options are rejected with the parameter named.
TEST(SimulationTest, BadOptionsNameTheParameter) {
  SimulationOptions bad_dt;
  bad_dt.dt = -1;
  try {
    Simulation sim(bad_dt);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "clampsim.new: dt must be a positive number of seconds, got -1");
  }
  SimulationOptions bad_integrator;
  bad_integrator.integrator = "euler";
  EXPECT_THROW(Simulation sim(bad_integrator), Error);
}

}  // namespace
}  // namespace clampsim::sim
