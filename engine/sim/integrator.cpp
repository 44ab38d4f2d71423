#include "sim/integrator.h"

#include "common/error.h"
#include "sim/simulation.h"

namespace clampsim::sim {

const std::vector<std::string>& IntegratorNames() {
  static const std::vector<std::string> names = {"rkm", "rk3", "rkf"};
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

std::unique_ptr<SimTK::Integrator> MakeIntegrator(const SimulationOptions& options,
                                                  const SimTK::MultibodySystem& system) {
  CheckIntegratorName(options.integrator);
  std::unique_ptr<SimTK::Integrator> integrator;
  if (options.integrator == "rkf")
    integrator = std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(system);
  else if (options.integrator == "rk3")
    integrator = std::make_unique<SimTK::RungeKutta3Integrator>(system);
  else
    integrator = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
  integrator->setAccuracy(options.accuracy);
  integrator->setAllowInterpolation(false);  // land exactly on each control instant
  integrator->setMaximumStepSize(options.max_step > 0 ? options.max_step : options.dt);
  return integrator;
}

}  // namespace clampsim::sim
