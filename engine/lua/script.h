#pragma once
// Runs a Lua experiment script with the `clampsim` module loaded. Every simulation the script
// created gets its summary.json and flushed log even when the script fails, with the reason.
#include <map>
#include <string>
#include <vector>

#include "lua/render_request.h"

namespace clampsim::lua {

struct ScriptOptions {
  std::string path;
  std::string out_dir;                      // overrides clampsim.new{out = ...} when set
  std::map<std::string, std::string> sets;  // --set name=value
  bool progress = false;                    // progress line on stderr
  RenderRequest render;                     // set: sim:run() renders the set-up instead
};

// One clampsim.expect_* check a script made (a scripted regression test).
struct Expectation {
  std::string kind;   // le, ge, near, before, true
  std::string name;   // the script's name for the quantity
  std::string where;  // script:line
  double value = 0, bound = 0, tolerance = 0;  // before: value = t_a, bound = t_b
  bool pass = true;
  std::string Describe() const;  // "expect_le peak_force: 152.3 > bound 150 (script.lua:12)"
};

struct ScriptOutcome {
  std::vector<std::string> out_dirs;        // one per simulation the script created
  std::vector<std::string> unused_sets;     // --set names the script never read
  std::vector<Expectation> expectations;    // in the order the script made them
  std::vector<std::string> iso_tables;      // per simulation with body parts: its ISO/TS 15066 table
  int signal = 0;  // SIGINT/SIGTERM that interrupted the script (its summaries say so), or 0
};

// Throws clampsim::Error with the script's file, line and a traceback when the script fails
// (unless an interrupt signal ended it: then outcome.signal says which). os.exit(code) writes
// every simulation's outputs (status "exited") and ends the process with the code.
ScriptOutcome RunScript(const ScriptOptions& options);

}  // namespace clampsim::lua
