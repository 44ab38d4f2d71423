// `clampsim bench integrators`: the integrator choices for stiff compliant contact, measured in
// a bare loop before the simulator offers them. The flexible Panda's flange presses into the
// thesis' wall (the contact module's force element, 1e6 N/m parts) under joint impedance at
// 1 kHz; each variant's wall time, integrator steps and errors against a tight reference
// (RungeKuttaMerson, accuracy 1e-8, steps <= 10 us). Variants: RungeKuttaMerson and
// SemiExplicitEuler2 under error control, with the control step's reinitialize as the
// simulator does it and with the last predicted step size handed over to the next interval;
// SemiExplicitEuler at a fixed step with 1, 2 and 4 substeps per control step.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Simbody.h>

#include "common/data_path.h"
#include "cli/bench.h"
#include "contact/contact_model.h"
#include "lua/drive_params_file.h"
#include "robot/robot.h"
#include "robot/robot_description.h"

namespace clampsim::cli {
namespace {

namespace fs = std::filesystem;

std::string Data(const std::string& relative) {
  return FindDataFile(relative);
}

struct Variant {
  std::string name;
  std::string method;   // rkm, se2, fixed
  double accuracy = 1e-3;
  double max_step = 1e-3;
  bool hint = false;    // hand the predicted step size to the next control interval
  int substeps = 1;     // fixed: steps per control period
};

struct Outcome {
  double wall = 0;
  long steps = 0;
  std::vector<Eigen::VectorXd> q;  // per control step
  std::vector<double> force;       // contact normal force per control step, N
  std::string failure;
};

Outcome RunVariant(const Variant& v, double duration) {
  const robot::RobotDescription description = robot::LoadUrdf(Data("robots/panda/panda.urdf"));
  const robot::DriveParams drive =
      lua::LoadDriveParams(Data("robots/panda/flexible.lua"), description);
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::Force::Gravity gravity(forces, matter, SimTK::Vec3(0, 0, -9.81));
  const robot::Robot plant(description, drive, robot::RobotOptions{}, &system, &matter, &forces);
  contact::EnvironmentPart wall;
  wall.name = "wall";
  wall.shape = contact::Shape::Box(0.1, 1.6, 1.6);
  wall.X_WP.translation() << 0.6, 0, 0.8;
  wall.material.stiffness = 1e6;
  wall.material.dissipation = 0.5;
  const contact::ContactModel contacts(plant, {wall}, {}, contact::ContactOptions{}, matter, &forces);
  SimTK::State state = system.realizeTopology();
  const int n = 7;
  const double pi = std::acos(-1.0);
  Eigen::VectorXd home(n), press(n), K(n);
  home << 0, -pi / 4, 0, -3 * pi / 4, 0, pi / 2, pi / 4;
  press << 0, 0.2, 0, -1.6, 0, 1.8, pi / 4;
  K << 600, 600, 600, 600, 250, 150, 50;
  auto gravity_at = [&](const SimTK::State& s) {
    system.realize(s, SimTK::Stage::Position);
    SimTK::Vector f;
    matter.multiplyBySystemJacobianTranspose(s, gravity.getBodyForces(s), f);
    return SimTK::Vector(-f);
  };
  {
    SimTK::State s0 = state;
    for (int i = 0; i < n; ++i)
      matter.getMobilizedBody(SimTK::MobilizedBodyIndex(1 + i)).setOneQ(s0, 0, home(i));
    const SimTK::Vector g = gravity_at(s0);
    Eigen::VectorXd preload(n);
    for (int i = 0; i < n; ++i) preload(i) = g[i];
    plant.SetConfiguration(&state, home, Eigen::VectorXd::Zero(n), preload);
  }
  std::unique_ptr<SimTK::Integrator> integ;
  if (v.method == "rkm") {
    integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
  } else if (v.method == "se2") {
    integ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
  } else {
    integ = std::make_unique<SimTK::SemiExplicitEulerIntegrator>(system, 1e-3 / v.substeps);
  }
  if (v.method != "fixed") {
    integ->setAccuracy(v.accuracy);
    integ->setMaximumStepSize(v.max_step);
  }
  integ->setAllowInterpolation(false);
  integ->initialize(state);
  Outcome out;
  const auto start = std::chrono::steady_clock::now();
  const long steps = std::lround(duration / 1e-3);
  SimTK::Matrix M;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    SimTK::State& s = integ->updAdvancedState();
    const double x = std::clamp((t - 0.2) / 2.0, 0.0, 1.0);
    const double progress = x * x * x * (10 - 15 * x + 6 * x * x);
    const double rate = x <= 0 || x >= 1 ? 0 : (30 * x * x - 60 * x * x * x + 30 * x * x * x * x) / 2.0;
    const SimTK::Vector g = gravity_at(s);
    matter.calcM(s, M);
    Eigen::VectorXd tau(n);
    const Eigen::VectorXd q = plant.q(s);
    for (int i = 0; i < n; ++i) {
      const double qd = matter.getMobilizedBody(SimTK::MobilizedBodyIndex(1 + i)).getOneU(s, 0);
      const double mbar = M(i, i) + drive.joints[i].B / (1 + drive.joints[i].K_T);
      const double D = 2 * std::sqrt(K(i) * mbar);
      tau(i) = K(i) * (home(i) + progress * (press(i) - home(i)) - q(i)) +
               D * (rate * (press(i) - home(i)) - qd) + g[i];
    }
    out.q.push_back(q);
    system.realize(s, SimTK::Stage::Velocity);
    double f = 0;
    for (const auto& c : contacts.CalcContacts(s)) f += c.normal_force;
    out.force.push_back(f);
    plant.SetCommandedTorque(&s, tau);
    const double h = integ->getPredictedNextStepSize();
    if (v.hint && h > 0) integ->setInitialStepSize(std::min(h, v.max_step));
    integ->reinitialize(SimTK::Stage::Dynamics, false);
    const double t_next = static_cast<double>(k + 1) * 1e-3;
    try {
      while (integ->getTime() < t_next) integ->stepTo(t_next);
    } catch (const std::exception& e) {
      out.failure = "at t = " + std::to_string(t) + " s: " + e.what();
      break;
    }
  }
  out.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.steps = integ->getNumStepsTaken();
  return out;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int RunIntegratorBenchmark() {
  const double duration = 3.0;
  const std::vector<Variant> variants = {
      {"rkm 1e-3 (simulator today)", "rkm", 1e-3, 1e-3, false, 1},
      {"rkm 1e-3, step size carried", "rkm", 1e-3, 1e-3, true, 1},
      {"rkm 1e-2, step size carried", "rkm", 1e-2, 1e-3, true, 1},
      {"se2 1e-3", "se2", 1e-3, 1e-3, false, 1},
      {"se2 1e-3, step size carried", "se2", 1e-3, 1e-3, true, 1},
      {"se2 1e-2, step size carried", "se2", 1e-2, 1e-3, true, 1},
      {"fixed semi-explicit Euler, 1 substep", "fixed", 0, 0, false, 1},
      {"fixed semi-explicit Euler, 4 substeps", "fixed", 0, 0, false, 4},
      {"fixed semi-explicit Euler, 10 substeps", "fixed", 0, 0, false, 10},
  };
  const Outcome ref = RunVariant({"reference", "rkm", 1e-8, 1e-5, false, 1}, duration);
  double peak_ref = 0, steady_ref = 0;
  int n_steady = 0;
  for (size_t k = 0; k < ref.force.size(); ++k) {
    peak_ref = std::max(peak_ref, ref.force[k]);
    if (k * 1e-3 >= duration - 0.5) steady_ref += ref.force[k], ++n_steady;
  }
  steady_ref /= std::max(n_steady, 1);
  std::printf("benchmark integrators: bare loop, flexible Panda, flange pressed into the wall\n");
  std::printf("(contact module, 1e6 N/m), joint impedance at 1 kHz, %.0f s; errors against\n", duration);
  std::printf("RungeKuttaMerson at 1e-8, steps <= 10 us (peak %.2f N, steady %.2f N, %ld steps);\n",
              peak_ref, steady_ref, ref.steps);
  std::printf("wall time: median of 3 interleaved runs\n\n");
  std::printf("%-40s %9s %8s %9s %9s %10s\n", "variant", "RTF", "steps", "peak %", "steady %",
              "max dq rad");
  std::vector<std::vector<double>> walls(variants.size());
  std::vector<Outcome> outcomes(variants.size());
  for (int r = 0; r < 3; ++r)
    for (size_t i = 0; i < variants.size(); ++i) {
      outcomes[i] = RunVariant(variants[i], duration);
      walls[i].push_back(outcomes[i].wall);
    }
  for (size_t i = 0; i < variants.size(); ++i) {
    const Outcome& o = outcomes[i];
    if (!o.failure.empty()) {
      std::printf("%-40s failed %s\n", variants[i].name.c_str(), o.failure.c_str());
      continue;
    }
    double peak = 0, steady = 0, dq = 0;
    int ns = 0;
    for (size_t k = 0; k < o.force.size(); ++k) {
      peak = std::max(peak, o.force[k]);
      if (k * 1e-3 >= duration - 0.5) steady += o.force[k], ++ns;
      dq = std::max(dq, (o.q[k] - ref.q[k]).cwiseAbs().maxCoeff());
    }
    steady /= std::max(ns, 1);
    std::printf("%-40s %9.2f %8ld %9.3f %9.3f %10.2e\n", variants[i].name.c_str(),
                duration / Median(walls[i]), o.steps, 100 * std::abs(peak - peak_ref) / peak_ref,
                100 * std::abs(steady - steady_ref) / steady_ref, dq);
  }
  return 0;
}

}  // namespace clampsim::cli
