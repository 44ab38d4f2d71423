#include "sim/integrator.h"

#include <cmath>

#include "common/error.h"
#include "common/format.h"
#include "sim/simulation.h"

namespace clampsim::sim {

const std::vector<std::string>& IntegratorNames() {
  static const std::vector<std::string> names = {"rkm", "rk3", "rkf", "se2", "fixed"};
  return names;
}

void CheckIntegratorName(const std::string& name) {
  std::string known;
  for (const std::string& n : IntegratorNames()) {
    if (n == name) return;
    known += (known.empty() ? "" : ", ") + n;
  }
  throw Error("clampsim.new: unknown integrator '" + name + "' (known: " + known + ")");
}

void CheckIntegratorOptions(const SimulationOptions& options) {
  CheckIntegratorName(options.integrator);
  const double n = options.substeps;
  if (!(n >= 1 && n <= kMaxSubsteps) || n != std::floor(n))
    throw Error("clampsim.new: substeps = " + FormatExact(n) + " must be an integer in [1, " +
                FormatExact(kMaxSubsteps) + "]");
  if (options.integrator != "fixed" && n != 1)
    throw Error("clampsim.new: substeps = " + FormatExact(n) +
                " applies only to integrator = 'fixed' (integrator is '" + options.integrator +
                "')");
}

std::unique_ptr<SimTK::Integrator> MakeIntegrator(const SimulationOptions& options,
                                                  const SimTK::MultibodySystem& system) {
  CheckIntegratorOptions(options);
  const std::string& name = options.integrator;
  std::unique_ptr<SimTK::Integrator> integrator;
  if (name == "fixed") {
    // No error control: `substeps` equal steps per control period; the last one lands on the
    // control instant (Simbody stretches it by up to 0.1% or shortens it by up to 5% rather
    // than add a sliver of a step).
    integrator = std::make_unique<SimTK::SemiExplicitEulerIntegrator>(
        system, options.dt / options.substeps);
  } else {
    if (name == "rkf")
      integrator = std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(system);
    else if (name == "rk3")
      integrator = std::make_unique<SimTK::RungeKutta3Integrator>(system);
    else if (name == "se2")
      integrator = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
    else
      integrator = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
    integrator->setAccuracy(options.accuracy);
    integrator->setMaximumStepSize(options.max_step > 0 ? options.max_step : options.dt);
  }
  integrator->setAllowInterpolation(false);  // land exactly on each control instant
  return integrator;
}

SimTK::Vector CalcReachUWeights(const SimTK::SimbodyMatterSubsystem& matter,
                                const SimTK::State& state) {
  SimTK::Vector weights(state.getNU(), 1.0);
  const int n = matter.getNumBodies();
  // Each body's mass centre in Ground and the radius of the sphere taken for its mass.
  std::vector<SimTK::Vec3> p_GC(n);
  std::vector<double> radius(n, 0.0);
  for (SimTK::MobilizedBodyIndex c(1); c < n; ++c) {
    const SimTK::MobilizedBody& body = matter.getMobilizedBody(c);
    const SimTK::MassProperties& mp = body.getBodyMassProperties(state);
    p_GC[c] = body.findStationLocationInGround(state, mp.getMassCenter());
    if (mp.getMass() > 0) {
      const SimTK::Inertia I_c = mp.calcCentralInertia();
      radius[c] = std::sqrt(std::max(0.0, I_c.getMoments().sum() / mp.getMass()));
    }
  }
  auto carries = [&](SimTK::MobilizedBodyIndex b, SimTK::MobilizedBodyIndex c) {
    for (; c != SimTK::GroundIndex; c = matter.getMobilizedBody(c).getParentMobilizedBody()
                                            .getMobilizedBodyIndex())
      if (c == b) return true;
    return false;
  };
  for (SimTK::MobilizedBodyIndex b(1); b < n; ++b) {
    const SimTK::MobilizedBody& body = matter.getMobilizedBody(b);
    const SimTK::Vec3 p_GB = body.getBodyOriginLocation(state);
    const int nu = body.getNumU(state);
    for (int j = 0; j < nu; ++j) {
      const SimTK::SpatialVec H = body.getHCol(state, SimTK::MobilizerUIndex(j));
      const SimTK::Vec3& w = H[0];
      const SimTK::Vec3& v = H[1];
      double weight = 0;
      for (SimTK::MobilizedBodyIndex c(1); c < n; ++c) {
        if (!carries(b, c)) continue;
        weight = std::max(weight, (v + w % (p_GC[c] - p_GB)).norm() + w.norm() * radius[c]);
      }
      weights[body.getFirstUIndex(state) + j] = std::max(weight, kMinUnitWeight);
    }
  }
  return weights;
}

void InitializeWithReachWeights(SimTK::Integrator* integrator,
                                const SimTK::MultibodySystem& system, SimTK::State* state) {
  system.realize(*state, SimTK::Stage::Position);
  state->updUWeights() = CalcReachUWeights(system.getMatterSubsystem(), *state);
  integrator->initialize(*state);
}

}  // namespace clampsim::sim
