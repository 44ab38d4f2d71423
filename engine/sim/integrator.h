#pragma once
// The error-controlled integrator that advances the plant between control instants, chosen by
// SimulationOptions::integrator. Internal to engine/sim (it names Simbody types).
#include <memory>
#include <string>
#include <vector>

#include <Simbody.h>

namespace clampsim::sim {

struct SimulationOptions;

// The integrator names SimulationOptions::integrator accepts, in the order they are listed.
const std::vector<std::string>& IntegratorNames();

// Throws Error naming the option and the known names when `name` is not one of them.
void CheckIntegratorName(const std::string& name);

// A configured integrator for `system`: the options' accuracy and largest step, no
// interpolation (each control instant is landed on exactly).
std::unique_ptr<SimTK::Integrator> MakeIntegrator(const SimulationOptions& options,
                                                  const SimTK::MultibodySystem& system);

}  // namespace clampsim::sim
