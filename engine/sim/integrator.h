#pragma once
// The integrator that advances the plant between control instants, chosen by
// SimulationOptions::integrator (and substeps). Internal to engine/sim (it names Simbody types).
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

// The most substeps per control period `fixed` accepts (1 ns steps at the default 1 ms).
constexpr double kMaxSubsteps = 1e6;

// Throws Error naming the option and its value: an unknown integrator (listing the known ones),
// substeps not an integer in [1, kMaxSubsteps], or substeps != 1 with an error-controlled one.
void CheckIntegratorOptions(const SimulationOptions& options);

// A configured integrator for `system`: rkm, rk3, rkf, se2 under error control at the options'
// accuracy and largest step; fixed, SemiExplicitEuler at dt / substeps. No interpolation (each
// control instant is landed on exactly).
std::unique_ptr<SimTK::Integrator> MakeIntegrator(const SimulationOptions& options,
                                                  const SimTK::MultibodySystem& system);

// The error control's weight of every generalized speed (Simbody's u weights, 1 / the u's unit
// change): the speed, in m/s, that a unit u gives the farthest mass of everything it moves.
// Simbody weighs every u by 1, so a rotation's error counts rad/s as m/s whatever it moves: a
// hand's wrist was judged as if the hand were a metre long. Here the error of a u is the
// velocity error it causes where the bodies it moves are, so `accuracy` is one relative
// error in length units for all of them (Simbody's State::getUWeights documents the weights
// this way). A mobility's bodies are its own body and all its descendants; each is taken as
// its mass centre with a sphere of radius sqrt(trace I_c / m) about it (its radius of
// gyration's size, 1.1 r for a solid ball of radius r), so for a unit u with body velocity
// (w, v) at the body's origin Bo the weight is the largest |v + w x (p_C - p_Bo)| + |w| r_C,
// at least kMinUnitWeight. A translation weighs 1. `state` must be realized to Position; the
// weights are its pose's (Simulation's: the start's).
constexpr double kMinUnitWeight = 1e-3;  // m/s per unit u: a mobility moving (almost) no mass
SimTK::Vector CalcReachUWeights(const SimTK::SimbodyMatterSubsystem& matter,
                                const SimTK::State& state);

// Starts `integrator` from *state with the reach weights of its pose (realizes it to
// Position and sets its u weights first). Simulation starts its integrator this way.
void InitializeWithReachWeights(SimTK::Integrator* integrator,
                                const SimTK::MultibodySystem& system, SimTK::State* state);

}  // namespace clampsim::sim
