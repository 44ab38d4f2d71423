#pragma once
// A parameter sweep: a base experiment script and the runs to make of it, each a set of
// `--set name=value` overrides. A sweep file is a Lua script returning
//   { script = "scripts/x.lua",              -- the base script (as given, or next to the sweep)
//     grid = { k = {100, 200}, f_max = {50} }, -- every combination; or
//     list = { {k = 100}, {k = 200, f_max = 50} },  -- these runs, in this order
//     set = { duration = 1 },                -- fixed for every run (optional)
//     name = "k_sweep" }                     -- default: the file's name
// A grid's names are taken in sorted order, the last varying fastest. Runs are numbered
// 0001, 0002, ... in that order; the same file always gives the same numbering.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace clampsim::batch {

struct RunSpec {
  std::string id;                                // "0001", ...
  std::map<std::string, std::string> parameters; // name => value, as passed to --set
};

struct Sweep {
  std::string file;    // the sweep file
  std::string name;
  std::string script;  // the base script's path
  std::vector<RunSpec> runs;
  std::vector<std::string> swept;  // the grid's or list's parameter names, sorted
};

// Throws clampsim::Error naming the file and the field.
Sweep LoadSweep(const std::string& path);

// The sweep's grid or list parameters that its script never reads. A parameter counts as read
// when the script, or a Lua file it names ("x.lua"), names it as a quoted string (as
// clampsim.param("k", ...) does), or when it is one of the clampsim.new options that --set
// overrides (dt, duration, seed, accuracy, max_step, integrator).
std::vector<std::string> UnreadParameters(const Sweep& sweep);

// The K-th of N slices (1-based): runs i (0-based) with i mod N = K - 1. Round-robin, so a
// grid's expensive corner spreads over the shards.
std::vector<RunSpec> Shard(const std::vector<RunSpec>& runs, int k, int n);
// "K/N" => (K, N); throws unless 1 <= K <= N.
std::pair<int, int> ParseShard(const std::string& text);

// What a finished run was made of: a 64-bit FNV-1a hash (hex) of the script's bytes and the
// parameters. A rerun with the same key may reuse the run.
std::string RunKey(const std::string& script_bytes,
                   const std::map<std::string, std::string>& parameters);

}  // namespace clampsim::batch
