// The integrator choices of SimulationOptions: each one, stepped as the control loop steps it
// (1 ms periods, a reinitialize at each), against the closed form of a mass on a spring; the
// option checks and their messages.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"
#include "sim/integrator.h"
#include "sim/simulation.h"

namespace clampsim::sim {
namespace {

// The largest |x - x0 cos(w t)| over `duration` of a 1 kg slider on a k = 1e4 N/m spring
// (w = 100 rad/s), released from x0 = 0.01 m, stepped in control periods of options.dt.
double MaxSpringError(const SimulationOptions& options, double duration, long* steps = nullptr) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const SimTK::Body::Rigid body(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(1)));
  SimTK::MobilizedBody::Slider slider(matter.Ground(), SimTK::Transform(), body,
                                      SimTK::Transform());
  const double k = 1e4, x0 = 0.01, w = std::sqrt(k);
  SimTK::Force::MobilityLinearSpring spring(forces, slider, SimTK::MobilizerQIndex(0), k, 0);
  SimTK::State state = system.realizeTopology();
  slider.setOneQ(state, 0, x0);
  std::unique_ptr<SimTK::Integrator> integrator = MakeIntegrator(options, system);
  integrator->initialize(state);
  double error = 0;
  const long n = std::lround(duration / options.dt);
  for (long step = 0; step < n; ++step) {
    integrator->reinitialize(SimTK::Stage::Dynamics, false);  // as Simulation::Integrate does
    const double t_next = static_cast<double>(step + 1) * options.dt;
    while (integrator->getTime() < t_next) integrator->stepTo(t_next);
    const double t = integrator->getTime();
    error = std::max(error, std::abs(slider.getOneQ(integrator->getState(), 0) - x0 * std::cos(w * t)));
  }
  if (steps) *steps = integrator->getNumStepsTaken();
  return error;
}

SimulationOptions With(const std::string& name, double accuracy, double substeps = 1) {
  SimulationOptions o;
  o.integrator = name;
  o.accuracy = accuracy;
  o.substeps = substeps;
  return o;
}

// Tests that the Runge-Kutta integrators follow the closed form to about their accuracy
// (relative to the 1 cm amplitude) over 8 periods of the spring, and that SemiExplicitEuler2,
// first order under a local error estimate, comes closer as its accuracy is tightened (its
// global error is far above the accuracy: 13% of the amplitude at 1e-3, 2.6% at 1e-5).
TEST(IntegratorTest, ErrorControlledIntegratorsFollowTheClosedForm) {
  double se2_error[2] = {0, 0};
  for (const char* name : {"rkm", "rk3", "rkf", "se2"}) {
    for (const int i : {0, 1}) {
      const double accuracy = i == 0 ? 1e-3 : 1e-5;
      long steps = 0;
      const double error = MaxSpringError(With(name, accuracy), 0.5, &steps);
      std::printf("%s at %g: max |x - x_exact| = %.3g m in %ld steps\n", name, accuracy, error,
                  steps);
      EXPECT_GE(steps, 500) << name;  // at least one step per control period
      if (std::string(name) == "se2") {
        se2_error[i] = error;
        EXPECT_LT(error, 0.2 * 0.01) << name << " at accuracy " << accuracy;
      } else {
        // Local error control lets the global error grow over the 8 periods: allow 20x.
        EXPECT_LT(error, 20 * accuracy * 0.01) << name << " at accuracy " << accuracy;
      }
    }
  }
  EXPECT_LT(se2_error[1], se2_error[0] / 4);
}

// Tests that the fixed step follows the closed form, and that ten substeps per control period
// bring the error down by about ten (semi-explicit Euler is first order).
TEST(IntegratorTest, FixedStepErrorFallsWithSubsteps) {
  long steps1 = 0, steps10 = 0;
  const double e1 = MaxSpringError(With("fixed", 1e-3, 1), 0.5, &steps1);
  const double e10 = MaxSpringError(With("fixed", 1e-3, 10), 0.5, &steps10);
  std::printf("fixed: 1 substep %.3g m (%ld steps), 10 substeps %.3g m (%ld steps)\n", e1,
              steps1, e10, steps10);
  EXPECT_EQ(steps1, 500);
  EXPECT_EQ(steps10, 5000);
  // h w = 0.1 at one substep: a phase error of about 0.05 rad per period, ~ 4 mm after 8.
  EXPECT_LT(e1, 0.01);
  EXPECT_LT(e10, e1 / 5);
  EXPECT_GT(e10, e1 / 20);
}

// A body of mass 1 kg whose mass is a solid ball of radius r about a centre at p_BC.
SimTK::Body::Rigid BallBody(double r, const SimTK::Vec3& p_BC) {
  const SimTK::Inertia I_c = SimTK::UnitInertia::sphere(r) * 1.0;  // 2/5 m r^2 per axis
  return SimTK::Body::Rigid(SimTK::MassProperties(1, p_BC, I_c.shiftFromMassCenter(p_BC, 1)));
}

// The sphere taken for a ball's mass: sqrt(trace I_c / m) = sqrt(6/5) r.
double MassRadius(double r) { return std::sqrt(1.2) * r; }

// Tests the reach weights against their closed forms: a slider weighs 1 wherever its mass
// is; a pin weighs the distance of the farthest mass it carries from its axis plus that
// mass's radius, including a child's; a ball joint's rotations weigh as pins about their axes;
// a body spinning about its own centre weighs its radius, and one with no reach the floor.
TEST(IntegratorTest, ReachWeightsAreTheSpeedOfTheFarthestMassMoved) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  const double r = 0.02, L1 = 0.3, L2 = 0.2, Lb = 0.4;
  // A slider along x with its mass 0.5 m off to the side.
  SimTK::MobilizedBody::Slider slider(matter.Ground(), SimTK::Transform(SimTK::Vec3(5, 0, 0)),
                                      BallBody(r, SimTK::Vec3(0, 0.5, 0)), SimTK::Transform());
  // Two pins about z: the first's mass at L1 along x, the second's joint at 2 L1 with its
  // mass L2 farther, both at the start pose (q = 0).
  SimTK::MobilizedBody::Pin pin1(matter.Ground(), SimTK::Transform(SimTK::Vec3(0, 5, 0)),
                                 BallBody(r, SimTK::Vec3(L1, 0, 0)), SimTK::Transform());
  SimTK::MobilizedBody::Pin pin2(pin1, SimTK::Transform(SimTK::Vec3(2 * L1, 0, 0)),
                                 BallBody(r, SimTK::Vec3(L2, 0, 0)), SimTK::Transform());
  // A ball joint with its mass at Lb.
  SimTK::MobilizedBody::Ball ball(matter.Ground(), SimTK::Transform(SimTK::Vec3(0, -5, 0)),
                                  BallBody(r, SimTK::Vec3(0, 0, Lb)), SimTK::Transform());
  // A pin through its own mass centre, and one whose mass is a 10 um ball on its axis.
  SimTK::MobilizedBody::Pin spin(matter.Ground(), SimTK::Transform(SimTK::Vec3(0, 0, 5)),
                                 BallBody(r, SimTK::Vec3(0)), SimTK::Transform());
  SimTK::MobilizedBody::Pin tiny(matter.Ground(), SimTK::Transform(SimTK::Vec3(0, 0, -5)),
                                 BallBody(1e-5, SimTK::Vec3(0)), SimTK::Transform());
  SimTK::State state = system.realizeTopology();
  system.realize(state, SimTK::Stage::Position);
  const SimTK::Vector w = CalcReachUWeights(matter, state);
  ASSERT_EQ(w.size(), 8);  // the ball has three u's (and four q's)
  auto at = [&](const SimTK::MobilizedBody& b, int j = 0) { return w[b.getFirstUIndex(state) + j]; };
  EXPECT_NEAR(at(slider), 1.0, 1e-12);
  EXPECT_NEAR(at(pin1), 2 * L1 + L2 + MassRadius(r), 1e-12);
  EXPECT_NEAR(at(pin2), L2 + MassRadius(r), 1e-12);
  // About x and y the ball's mass swings at Lb; about z, its axis, it only spins.
  EXPECT_NEAR(at(ball, 0), Lb + MassRadius(r), 1e-12);
  EXPECT_NEAR(at(ball, 1), Lb + MassRadius(r), 1e-12);
  EXPECT_NEAR(at(ball, 2), MassRadius(r), 1e-12);
  EXPECT_NEAR(at(spin), MassRadius(r), 1e-12);
  EXPECT_EQ(at(tiny), kMinUnitWeight);
}

// The largest tip error, m, of a pendulum of length L under gravity (500 rad/s)^2 L (the same
// swing in angle for every L, a light hand on a stiff contact) released at kAmplitude, in 1 ms control periods for 0.5 s, against
// a tight run; *steps: the steps taken. The integrator starts as Simulation starts it.
constexpr double kAmplitude = 0.002;  // rad: at most 1 rad/s, where errors count absolutely
double PendulumTipError(double L, long* steps) {
  auto run = [&](const SimulationOptions& options, long* n_steps) {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    SimTK::Force::Gravity gravity(forces, matter, -SimTK::YAxis, 2.5e5 * L);
    SimTK::MobilizedBody::Pin pin(matter.Ground(), SimTK::Transform(),
                                  BallBody(1e-3 * L, SimTK::Vec3(0, -L, 0)), SimTK::Transform());
    SimTK::State state = system.realizeTopology();
    pin.setOneQ(state, 0, kAmplitude);
    std::unique_ptr<SimTK::Integrator> integrator = MakeIntegrator(options, system);
    InitializeWithReachWeights(integrator.get(), system, &state);
    std::vector<double> angle;
    for (long step = 0; step < 500; ++step) {
      integrator->reinitialize(SimTK::Stage::Dynamics, false);
      const double t_next = static_cast<double>(step + 1) * options.dt;
      while (integrator->getTime() < t_next) integrator->stepTo(t_next);
      angle.push_back(pin.getOneQ(integrator->getState(), 0));
    }
    if (n_steps) *n_steps = integrator->getNumStepsTaken();
    return angle;
  };
  const std::vector<double> angle = run(With("rk3", 1e-3), steps);
  const std::vector<double> exact = run(With("rkm", 1e-10), nullptr);
  double error = 0;
  for (size_t k = 0; k < angle.size(); ++k)
    error = std::max(error, 2 * L * std::abs(std::sin(0.5 * (angle[k] - exact[k]))));
  return error;
}

// Tests that the accuracy means a length: a pendulum a tenth as long, swinging the same
// angles, is held to about the same tip error in metres, so it takes fewer steps, and both tips stay
// within 20 x accuracy of their length (as the spring above: local control, global error).
// Under Simbody's unit weights both would take the same steps and the short one's tip would
// be held ten times tighter.
TEST(IntegratorTest, ReachWeightsHoldTheErrorInLengthUnits) {
  long steps_long = 0, steps_short = 0;
  const double e_long = PendulumTipError(1.0, &steps_long);
  const double e_short = PendulumTipError(0.1, &steps_short);
  std::printf("1 m pendulum: tip error %.3g m in %ld steps; 0.1 m: %.3g m in %ld steps\n",
              e_long, steps_long, e_short, steps_short);
  EXPECT_LT(steps_short, 0.8 * steps_long);
  EXPECT_LT(e_long, 20 * 1e-3 * 1.0);
  EXPECT_LT(e_short, 20 * 1e-3 * 0.1);
  EXPECT_GT(e_short, e_long / 3);  // not held ten times tighter
}

// Tests that unknown names list the valid ones and that substeps are checked.
TEST(IntegratorTest, BadChoicesNameTheOptionAndTheValidValues) {
  try {
    CheckIntegratorOptions(With("euler", 1e-3));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "clampsim.new: unknown integrator 'euler' (known: rkm, rk3, rkf, se2, fixed)");
  }
  for (const double bad : {0.0, -1.0, 2.5, std::nan(""), 1e7}) {
    try {
      CheckIntegratorOptions(With("fixed", 1e-3, bad));
      FAIL() << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("substeps = "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("must be an integer in [1, 1e+06]"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(CheckIntegratorOptions(With("rkm", 1e-3, 4)), Error);
  EXPECT_NO_THROW(CheckIntegratorOptions(With("fixed", 1e-3, 4)));
  EXPECT_THROW(Simulation sim(With("fixed", 1e-3, 0)), Error);
}

}  // namespace
}  // namespace clampsim::sim
