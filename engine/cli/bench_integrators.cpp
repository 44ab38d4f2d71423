// `clampsim bench integrators`: the integrator choices of SimulationOptions::integrator for
// stiff compliant contact and for free motion, in a bare loop. The flexible Panda's flange
// presses into the thesis' wall (the contact module's force element, 1e6 N/m parts) under joint
// impedance at 1 kHz, and the same motion with no wall; each variant's wall time, integrator
// steps and errors against a tight reference of the same scene (RungeKuttaMerson, accuracy
// 1e-8, steps <= 10 us). Variants: RungeKuttaMerson and SemiExplicitEuler2 under error control,
// with the control step's reinitialize as the simulator does it and with the last predicted
// step size handed over to the next interval; SemiExplicitEuler at a fixed step with 1, 4 and
// 10 substeps per control step. Friction is the regularized model (engine/contact/README.md).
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
#include "sim/integrator.h"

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

// One run of variant `v`; `with_wall` false: the same motion in free space.
Outcome RunVariant(const Variant& v, double duration, bool with_wall) {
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
  std::vector<contact::EnvironmentPart> parts;
  if (with_wall) parts.push_back(wall);
  // Regularized friction: the stiff case these integrators are compared on (with stiction,
  // the default, the loop would also call ContactModel::UpdateStiction after every step).
  contact::ContactOptions contact_options;
  contact_options.friction_model = contact::FrictionModel::kRegularized;
  const contact::ContactModel contacts(plant, parts, {}, contact_options, matter, &forces);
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
  } else if (v.method == "rk3") {
    integ = std::make_unique<SimTK::RungeKutta3Integrator>(system);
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
  sim::InitializeWithReachWeights(integ.get(), system, &state);  // as Simulation starts it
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

struct Errors {
  double peak_pct = 0, steady_pct = 0, dq = 0;
};

// Peak and steady (last 0.5 s) contact force and the largest |q - q_ref| of `o` against `ref`.
Errors Compare(const Outcome& o, const Outcome& ref, double duration) {
  auto peak_steady = [&](const Outcome& x, double* peak, double* steady) {
    int n = 0;
    *peak = *steady = 0;
    for (size_t k = 0; k < x.force.size(); ++k) {
      *peak = std::max(*peak, x.force[k]);
      if (k * 1e-3 >= duration - 0.5) *steady += x.force[k], ++n;
    }
    *steady /= std::max(n, 1);
  };
  double peak, steady, peak_ref, steady_ref;
  peak_steady(o, &peak, &steady);
  peak_steady(ref, &peak_ref, &steady_ref);
  Errors e;
  if (peak_ref > 0) e.peak_pct = 100 * std::abs(peak - peak_ref) / peak_ref;
  if (steady_ref > 0) e.steady_pct = 100 * std::abs(steady - steady_ref) / steady_ref;
  for (size_t k = 0; k < std::min(o.q.size(), ref.q.size()); ++k)
    e.dq = std::max(e.dq, (o.q[k] - ref.q[k]).cwiseAbs().maxCoeff());
  return e;
}

}  // namespace

int RunIntegratorBenchmark() {
  const double duration = 3.0;
  const std::vector<Variant> variants = {
      {"rk3 1e-3 (the default)", "rk3", 1e-3, 1e-3, false, 1},
      {"rkm 1e-3 (the default before)", "rkm", 1e-3, 1e-3, false, 1},
      {"rkm 1e-3, step size carried", "rkm", 1e-3, 1e-3, true, 1},
      {"rkm 1e-2, step size carried", "rkm", 1e-2, 1e-3, true, 1},
      {"se2 1e-3", "se2", 1e-3, 1e-3, false, 1},
      {"se2 1e-3, step size carried", "se2", 1e-3, 1e-3, true, 1},
      {"se2 1e-2, step size carried", "se2", 1e-2, 1e-3, true, 1},
      {"fixed semi-explicit Euler, 1 substep", "fixed", 0, 0, false, 1},
      {"fixed semi-explicit Euler, 4 substeps", "fixed", 0, 0, false, 4},
      {"fixed semi-explicit Euler, 10 substeps", "fixed", 0, 0, false, 10},
  };
  const Variant reference{"reference", "rkm", 1e-8, 1e-5, false, 1};
  const Outcome ref = RunVariant(reference, duration, true);
  const Outcome ref_free = RunVariant(reference, duration, false);
  const size_t n = variants.size();
  std::vector<std::vector<double>> walls(n), walls_free(n);
  std::vector<Outcome> outcomes(n), outcomes_free(n);
  for (int r = 0; r < 3; ++r)  // interleaved: spreads the noise of a shared machine evenly
    for (size_t i = 0; i < n; ++i) {
      outcomes[i] = RunVariant(variants[i], duration, true);
      walls[i].push_back(outcomes[i].wall);
      outcomes_free[i] = RunVariant(variants[i], duration, false);
      walls_free[i].push_back(outcomes_free[i].wall);
    }
  double peak_ref = 0;
  for (double f : ref.force) peak_ref = std::max(peak_ref, f);
  std::printf("benchmark integrators: bare loop, flexible Panda, flange pressed into the wall\n");
  std::printf("(contact module, 1e6 N/m) and the same motion without the wall, joint impedance at\n");
  std::printf("1 kHz, %.0f s; errors against RungeKuttaMerson at 1e-8, steps <= 10 us, of the same\n",
              duration);
  std::printf("scene (contact: peak %.2f N, %ld steps; free: %ld steps); RTF: median of 3\n",
              peak_ref, ref.steps, ref_free.steps);
  std::printf("interleaved runs\n\n");
  std::printf("%-40s %7s %7s %8s %9s %10s | %7s %7s %10s\n", "variant", "RTF", "steps", "peak %",
              "steady %", "max dq rad", "free RTF", "steps", "max dq rad");
  std::vector<double> rtf(n, 0), rtf_free(n, 0);
  std::vector<Errors> errors(n), errors_free(n);
  for (size_t i = 0; i < n; ++i) {
    const Outcome& o = outcomes[i];
    if (!o.failure.empty() || !outcomes_free[i].failure.empty()) {
      std::printf("%-40s failed %s%s\n", variants[i].name.c_str(), o.failure.c_str(),
                  outcomes_free[i].failure.c_str());
      continue;
    }
    rtf[i] = duration / Median(walls[i]);
    rtf_free[i] = duration / Median(walls_free[i]);
    errors[i] = Compare(o, ref, duration);
    errors_free[i] = Compare(outcomes_free[i], ref_free, duration);
    std::printf("%-40s %7.2f %7ld %8.3f %9.3f %10.2e | %7.2f %7ld %10.2e\n",
                variants[i].name.c_str(), rtf[i], o.steps, errors[i].peak_pct,
                errors[i].steady_pct, errors[i].dq, rtf_free[i], outcomes_free[i].steps,
                errors_free[i].dq);
  }
  // Indices into `variants` of the headline figures.
  const size_t rk3 = 0, rkm = 1, rkm_carried = 2, se2 = 4;
  std::printf("\nrtf_contact_rk3: %.2f\n", rtf[rk3]);
  std::printf("rtf_contact_rkm: %.2f\n", rtf[rkm]);
  std::printf("rtf_contact_se2: %.2f\n", rtf[se2]);
  std::printf("se2_speedup_contact: %.2f\n", rtf[rkm] > 0 ? rtf[se2] / rtf[rkm] : 0.0);
  std::printf("se2_peak_err_pct: %.3f\n", errors[se2].peak_pct);
  std::printf("se2_steady_err_pct: %.3f\n", errors[se2].steady_pct);
  std::printf("rk3_peak_err_pct: %.3f\n", errors[rk3].peak_pct);
  std::printf("rk3_steady_err_pct: %.3f\n", errors[rk3].steady_pct);
  std::printf("rtf_free_rk3: %.2f\n", rtf_free[rk3]);
  std::printf("rtf_free_rkm: %.2f\n", rtf_free[rkm]);
  std::printf("rtf_free_se2: %.2f\n", rtf_free[se2]);
  std::printf("q_err_free_rk3_rad: %.3g\n", errors_free[rk3].dq);
  std::printf("q_err_free_rkm_rad: %.3g\n", errors_free[rkm].dq);
  std::printf("q_err_free_se2_rad: %.3g\n", errors_free[se2].dq);
  std::printf("carried_steps_ratio: %.4f\n",
              static_cast<double>(outcomes[rkm_carried].steps) / std::max(outcomes[rkm].steps, 1L));
  return 0;
}

}  // namespace clampsim::cli
