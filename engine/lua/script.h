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

struct ScriptOutcome {
  std::vector<std::string> out_dirs;        // one per simulation the script created
  std::vector<std::string> unused_sets;     // --set names the script never read
};

// Throws clampsim::Error with the script's file, line and a traceback when the script fails.
ScriptOutcome RunScript(const ScriptOptions& options);

}  // namespace clampsim::lua
