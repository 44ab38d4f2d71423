#pragma once
// `clampsim test FILE`: runs a regression script (tests/regression/*.lua), checks its
// clampsim.expect_* assertions and its golden summary values, and reports every failure with
// the value, the bound and the run's output folder.
#include <map>
#include <string>

namespace clampsim::cli {

struct TestOptions {
  std::string script;
  std::string out;                          // default: out/test/<script name>
  std::string golden;                       // default: <script dir>/goldens/<script name>.json
  bool update_goldens = false;              // rewrite the golden values from this run
  bool force = false;                       // ... even when a check failed
  std::map<std::string, std::string> sets;  // --set name=value
};

// Golden file: {"results": {"<key>": {"value": v, "tolerance": abs, "rel_tolerance": rel}},
// "ignore": ["<key>", ...], "include": ["<key>", ...]}. A key passes when |x - v| <= abs +
// rel |v|. --update-goldens refuses to write when an expectation failed (unless `force`) and
// never writes a wall-clock key (IsWallClockKey) unless "include" lists it. Returns the
// process exit code: 0 when every check passes.
int RunRegressionTest(const TestOptions& options);

// Whether a results key measures wall time rather than physics: its last dotted component is
// rtf, wall_time_s, wall_s, render_s, tree_load_s or cpu_s, ends in _us, _ms or _ns, or is a
// speedup (a ratio of timings). Durations of the simulated run (lead_s, t_flag) are physics.
bool IsWallClockKey(const std::string& key);

}  // namespace clampsim::cli
