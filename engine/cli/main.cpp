// clampsim command line: run experiment scripts, run benchmarks, generate robot meshes.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "cli/bench.h"
#include "common/error.h"
#include "geometry/panda_meshes.h"
#include "lua/script.h"

#ifndef CLAMPSIM_VERSION
#define CLAMPSIM_VERSION "0.0.0"
#endif

namespace {

int RunCommand(const std::string& script, const std::string& out,
               const std::vector<std::string>& sets) {
  clampsim::lua::ScriptOptions options;
  options.path = script;
  options.out_dir = out;
  for (const std::string& s : sets) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw clampsim::Error("--set '" + s + "': expected name=value");
    options.sets[s.substr(0, eq)] = s.substr(eq + 1);
  }
  // One progress line on a terminal only: never when piped or under CI.
  options.progress = isatty(fileno(stderr)) && std::getenv("CI") == nullptr;
  const clampsim::lua::ScriptOutcome outcome = clampsim::lua::RunScript(options);
  for (const std::string& name : outcome.unused_sets)
    std::fprintf(stderr, "clampsim: warning: --set %s was not read by the script\n", name.c_str());
  for (const std::string& dir : outcome.out_dirs)
    std::printf("clampsim: output in %s (log.csv, summary.json)\n", dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"clampsim: flexible-joint robot simulation for human clamping research"};
  app.set_version_flag("--version", std::string("clampsim ") + CLAMPSIM_VERSION);
  app.require_subcommand(1);

  std::string script, out;
  std::vector<std::string> sets;
  CLI::App* run = app.add_subcommand("run", "Run a Lua experiment script");
  run->add_option("script", script, "Lua experiment script")->required();
  run->add_option("--out", out, "Output folder (overrides the script's `out`)");
  run->add_option("--set", sets, "Script parameter name=value (repeatable)")->take_all();

  std::string bench_name;
  CLI::App* bench = app.add_subcommand("bench", "List benchmarks, or run one by name");
  bench->add_option("name", bench_name, "Benchmark to run");

  std::string mesh_dir = "robots/panda/meshes";
  CLI::App* meshes = app.add_subcommand("make-meshes", "Write the Panda's link meshes (STL)");
  meshes->add_option("--out", mesh_dir, "Output folder")->capture_default_str();

  CLI11_PARSE(app, argc, argv);
  try {
    if (*run) return RunCommand(script, out, sets);
    if (*bench) return clampsim::cli::RunBenchmark(bench_name);
    if (*meshes) {
      for (const std::string& path : clampsim::geometry::WritePandaMeshes(mesh_dir))
        std::printf("wrote %s\n", path.c_str());
      return 0;
    }
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "clampsim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
