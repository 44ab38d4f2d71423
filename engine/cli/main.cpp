// clampsim command line: run experiment scripts, run benchmarks, generate robot meshes.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "cli/bench.h"
#include "common/error.h"
#include "geometry/panda_meshes.h"
#include "lua/script.h"
#include "render/plot.h"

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

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= s.size()) {
    const size_t comma = s.find(',', start);
    const std::string item = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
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

  // render: the script sets up its simulation; sim:run() renders it instead of running.
  std::string scene, render_out = "snapshot.png", camera = "iso", overlays;
  int width = 800, height = 600;
  std::vector<std::string> render_sets;
  CLI::App* render = app.add_subcommand("render", "Render a scene script's set-up to PNG without running it");
  render->add_option("scene", scene, "Lua scene or experiment script")->required();
  render->add_option("--out", render_out, "Output PNG")->capture_default_str();
  render->add_option("--camera", camera, "front, side, top or iso")->capture_default_str();
  render->add_option("--width", width, "Image width, px")->capture_default_str();
  render->add_option("--height", height, "Image height, px")->capture_default_str();
  render->add_option("--overlays", overlays, "Comma-separated: zones, contacts, target, label");
  render->add_option("--set", render_sets, "Script parameter name=value (repeatable)")->take_all();

  clampsim::render::PlotSpec plot_spec;
  std::string plot_y, plot_hlines;
  CLI::App* plot = app.add_subcommand("plot", "Plot CSV columns to PNG through gnuplot");
  plot->add_option("csv", plot_spec.csv, "CSV file with a header row (e.g. a run's log.csv)")->required();
  plot->add_option("--x", plot_spec.x, "x column")->capture_default_str();
  plot->add_option("--y", plot_y, "Comma-separated y columns")->required();
  plot->add_option("--out", plot_spec.file, "Output PNG")->required();
  plot->add_option("--kind", plot_spec.kind, "lines, timeline or bars")->capture_default_str();
  plot->add_option("--title", plot_spec.title, "Title");
  plot->add_option("--xlabel", plot_spec.xlabel, "x axis label (default: the x column)");
  plot->add_option("--ylabel", plot_spec.ylabel, "y axis label");
  plot->add_option("--hlines", plot_hlines, "Comma-separated horizontal lines (e.g. f_max)");
  plot->add_option("--width", plot_spec.width, "Width, px")->capture_default_str();
  plot->add_option("--height", plot_spec.height, "Height, px")->capture_default_str();

  CLI11_PARSE(app, argc, argv);
  try {
    if (*run) return RunCommand(script, out, sets);
    if (*bench) return clampsim::cli::RunBenchmark(bench_name);
    if (*render) {
      clampsim::lua::ScriptOptions options;
      options.path = scene;
      options.out_dir = (std::filesystem::temp_directory_path() /
                         ("clampsim-render-" + std::to_string(::getpid()))).string();
      for (const std::string& s : render_sets) {
        const size_t eq = s.find('=');
        if (eq == std::string::npos || eq == 0)
          throw clampsim::Error("--set '" + s + "': expected name=value");
        options.sets[s.substr(0, eq)] = s.substr(eq + 1);
      }
      std::filesystem::remove(render_out);  // so a script that never calls sim:run() is caught
      options.render.file = render_out;
      options.render.camera = camera;
      options.render.width = width;
      options.render.height = height;
      options.render.overlays = SplitCommas(overlays);
      try {
        clampsim::lua::RunScript(options);
      } catch (...) {
        std::filesystem::remove_all(options.out_dir);
        throw;
      }
      std::filesystem::remove_all(options.out_dir);  // the unrun summary is of no use
      if (!std::filesystem::exists(render_out))
        throw clampsim::Error("render: " + scene + " never called sim:run(): nothing to render");
      std::printf("clampsim: wrote %s\n", render_out.c_str());
      return 0;
    }
    if (*plot) {
      plot_spec.y = SplitCommas(plot_y);
      for (const std::string& h : SplitCommas(plot_hlines)) {
        try {
          plot_spec.hlines.push_back(std::stod(h));
        } catch (const std::exception&) {
          throw clampsim::Error("--hlines: '" + h + "' is not a number");
        }
      }
      clampsim::render::Plot(plot_spec);
      std::printf("clampsim: wrote %s\n", plot_spec.file.c_str());
      return 0;
    }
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
