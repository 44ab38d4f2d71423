// The clamp monitor's signals: danger.<link>, clamp.<cached|d_min|d_max|fmax_link>.<link>, and
// per step clamp.danger (flagged links), clamp.fmax, clamp.checks[.<outcome>], clamp.time_us.
#include "common/error.h"
#include "sim/signals.h"
#include "sim/simulation.h"

namespace clampsim::sim {

SignalProvider ClampSignals() {
  SignalProvider p;
  p.patterns = {"danger.<link>", "clamp.<danger|fmax|checks[.<outcome>]|time_us>",
                "clamp.<cached|d_min|d_max|fmax_link>.<link>"};
  p.bases = {"danger", "clamp"};
  p.resolve = [](const Simulation& sim, const std::string& name) {
    const size_t dot = name.find('.');
    const std::string base = name.substr(0, dot);
    const ClampMonitor* m = sim.clamp_monitor();
    if (!m)
      throw Error("sim:log: '" + name + "' needs the clamp monitor (call sim:clamp_monitor first)");
    const std::string rest = dot == std::string::npos ? "" : name.substr(dot + 1);
    const size_t second = rest.find('.');
    const std::string field = base == "danger" ? "danger" : rest.substr(0, second);
    const std::string arg = base == "danger"                ? rest
                            : second == std::string::npos ? ""
                                                          : rest.substr(second + 1);
    Signal s;
    s.columns = {name};
    if (field == "danger" || field == "cached" || field == "d_min" || field == "d_max" ||
        field == "fmax_link") {
      if (field == "danger" && base == "clamp" && arg.empty()) {
        s.fill = [m](const Simulation&, double* o) {
          double n = 0;
          for (const auto& l : m->links()) n += l.danger;
          o[0] = n;
        };
      } else {
        const int link = m->FindLink(arg, "sim:log: '" + name + "'");
        s.fill = [m, link, field](const Simulation&, double* o) {
          const LinkClampState& l = m->links()[link];
          o[0] = field == "danger"   ? l.danger
                 : field == "cached" ? l.cached
                 : field == "d_min"  ? l.d_min
                 : field == "d_max"  ? l.d_max
                                     : l.limits.f_max;
        };
      }
    } else if (field == "fmax" && arg.empty()) {
      s.fill = [m](const Simulation&, double* o) { o[0] = m->f_max(); };
    } else if (field == "time_us" && arg.empty()) {
      s.fill = [m](const Simulation&, double* o) { o[0] = m->time_us(); };
    } else if (field == "checks") {
      int outcome = -1;
      for (int k = 0; k < clamp::kNumEocOutcomes; ++k)
        if (arg == clamp::EocOutcomeName(k)) outcome = k;
      if (!arg.empty() && outcome < 0)
        throw Error("sim:log: '" + name + "': unknown outcome '" + arg +
                    "' (known: none, direction, link_normals, env_normals, d_min, d_max)");
      s.fill = [m, outcome](const Simulation&, double* o) {
        o[0] = static_cast<double>(outcome < 0 ? m->counts().total()
                                               : m->counts().by_outcome[outcome]);
      };
    } else {
      throw Error("sim:log: unknown clamp signal '" + name +
                  "' (known: danger.<link>, clamp.danger, clamp.fmax, clamp.checks[.<outcome>], "
                  "clamp.time_us, clamp.<cached|d_min|d_max|fmax_link>.<link>)");
    }
    return s;
  };
  return p;
}

}  // namespace clampsim::sim
