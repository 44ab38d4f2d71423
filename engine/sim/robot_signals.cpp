// The robot's signals: time, joint and motor state, torques, targets, energy, flange position.
#include <cmath>

#include "common/error.h"
#include "sim/signals.h"
#include "sim/simulation.h"

namespace clampsim::sim {
namespace {

using Getter = std::function<Eigen::VectorXd(const Simulation&)>;

// q_d(t) of the controller, NaN without a joint target.
Eigen::VectorXd Target(const Simulation& sim) {
  Eigen::VectorXd q_d;
  if (const control::JointController* c = sim.controller()) q_d = c->target(sim.time());
  if (q_d.size() == 0) q_d = Eigen::VectorXd::Constant(sim.robot().num_dofs(), std::nan(""));
  return q_d;
}

// (name of a robot signal, robot size) => its getter and width; empty getter if unknown.
std::pair<Getter, int> Find(const std::string& base, int n) {
  if (base == "t") return {[](const Simulation& s) { return Eigen::VectorXd::Constant(1, s.time()); }, 1};
  if (base == "q") return {[](const Simulation& s) { return s.q(); }, n};
  if (base == "qdot") return {[](const Simulation& s) { return s.qdot(); }, n};
  if (base == "theta") return {[](const Simulation& s) { return s.theta(); }, n};
  if (base == "thetadot") return {[](const Simulation& s) { return s.thetadot(); }, n};
  if (base == "tau_J") return {[](const Simulation& s) { return s.tau_J(); }, n};
  if (base == "tau_d") return {[](const Simulation& s) { return s.command(); }, n};
  if (base == "tau_m") return {[](const Simulation& s) { return s.tau_m(); }, n};
  if (base == "tau_f") return {[](const Simulation& s) { return s.tau_friction(); }, n};
  if (base == "q_d") return {Target, n};
  if (base == "e") return {[](const Simulation& s) -> Eigen::VectorXd { return Target(s) - s.q(); }, n};
  if (base == "energy")
    return {[](const Simulation& s) { return Eigen::VectorXd::Constant(1, s.energy()); }, 1};
  if (base == "x_flange") {
    return {[](const Simulation& s) -> Eigen::VectorXd {
              const int link = static_cast<int>(s.robot().description().links.size()) - 1;
              return s.LinkPose(link).translation();
            },
            3};
  }
  return {nullptr, 0};
}

}  // namespace

SignalProvider RobotSignals() {
  SignalProvider p;
  p.patterns = {"t", "q", "qdot", "theta", "thetadot", "tau_J", "tau_d", "tau_m", "tau_f",
                "q_d", "e", "energy", "x_flange"};
  p.bases = p.patterns;
  p.resolve = [](const Simulation& sim, const std::string& name) {
    const std::string base = name.substr(0, name.find('.'));
    const auto [get, width] = Find(base, sim.robot().num_dofs());
    // A column of NaN says nothing: a controller without a joint target cannot give q_d or e.
    if (base == "q_d" || base == "e") {
      const control::JointController* c = sim.controller();
      if (c && c->target(sim.time()).size() == 0)
        throw Error("sim:log: '" + name + "': the controller has no joint target q_d (a "
                    "Cartesian or torque controller); log what it publishes as ctl.<signal>");
    }
    const std::optional<int> component = ParseComponent(name, width);
    Signal s;
    if (component) {
      const int i = *component;
      s.columns = {name};
      s.fill = [get = get, i](const Simulation& at, double* o) { o[0] = get(at)(i); };
    } else {
      if (width == 1) s.columns = {base};
      for (int i = 1; width > 1 && i <= width; ++i) s.columns.push_back(base + "." + std::to_string(i));
      s.fill = [get = get](const Simulation& at, double* o) {
        const Eigen::VectorXd v = get(at);
        for (int i = 0; i < v.size(); ++i) o[i] = v(i);
      };
    }
    return s;
  };
  return p;
}

}  // namespace clampsim::sim
