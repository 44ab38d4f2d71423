// The controller's signals: ctl.<signal> or ctl.<signal>.<i>, as the controller publishes them.
#include <cmath>

#include "common/error.h"
#include "sim/signals.h"
#include "sim/simulation.h"

namespace clampsim::sim {

SignalProvider ControllerSignals() {
  SignalProvider p;
  p.patterns = {"ctl.<signal> (the controller's)"};
  p.bases = {"ctl"};
  p.resolve = [](const Simulation& sim, const std::string& name) {
    const size_t dot = name.find('.');
    std::string signal = dot == std::string::npos ? "" : name.substr(dot + 1);
    int index = -1;
    const size_t last = signal.rfind('.');
    if (last != std::string::npos && last + 1 < signal.size() && signal.size() - last < 10 &&
        signal.find_first_not_of("0123456789", last + 1) == std::string::npos) {
      index = std::stoi(signal.substr(last + 1)) - 1;
      signal = signal.substr(0, last);
    }
    int width = 0;
    std::string known;
    if (const control::JointController* c = sim.controller()) {
      for (const auto& [n_sig, w] : c->SignalList()) {
        if (n_sig == signal) width = w;
        known += (known.empty() ? "" : ", ") + n_sig;
      }
    }
    if (width == 0)
      throw Error("sim:log: '" + name + "': the controller publishes no signal '" + signal +
                  "' (known: " + (known.empty() ? "none" : known) + ")");
    if (index >= width || index < -1)
      throw Error("sim:log: '" + name + "' has no such component (1 to " +
                  std::to_string(width) + ")");
    Signal s;
    if (index >= 0) {
      s.columns = {name};
    } else if (width == 1) {
      s.columns = {name};
    } else {
      for (int i = 1; i <= width; ++i) s.columns.push_back(name + "." + std::to_string(i));
    }
    // The controller running when the row is written (a script may have replaced the one the
    // log was set up with; then its values are NaN unless it publishes the same signal).
    s.fill = [signal, width, index](const Simulation& at, double* o) {
      Eigen::VectorXd v;
      if (const control::JointController* c = at.controller()) v = c->SignalValue(signal);
      if (v.size() != width) v = Eigen::VectorXd::Constant(width, std::nan(""));
      if (index >= 0) {
        o[0] = v(index);
      } else {
        for (int i = 0; i < width; ++i) o[i] = v(i);
      }
    };
    return s;
  };
  return p;
}

}  // namespace clampsim::sim
