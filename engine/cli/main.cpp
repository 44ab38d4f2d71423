// clampsim command line: run experiment scripts, sweeps of them (batch, merge), regression
// tests (test) and the thesis suite (suite), run benchmarks, generate robot meshes.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "batch/results.h"
#include "batch/runner.h"
#include "batch/sweep.h"
#include "cli/bench.h"
#include "cli/obbtree_command.h"
#include "cli/regression_test.h"
#include "cli/suite_command.h"
#include "clamp/obb_tree_cache.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "geometry/panda_meshes.h"
#include "lua/script.h"
#include "render/plot.h"
#include "render/renderer.h"
#include "sim/run_guard.h"

#ifndef CLAMPSIM_VERSION
#define CLAMPSIM_VERSION "0.0.0"
#endif

namespace {

// --set name=value ... of run, test and render.
std::map<std::string, std::string> ParseSets(const std::vector<std::string>& sets) {
  std::map<std::string, std::string> out;
  for (const std::string& s : sets) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw clampsim::Error("--set '" + s + "': expected name=value");
    out[s.substr(0, eq)] = s.substr(eq + 1);
  }
  return out;
}

// The files of `dir` (not its subfolders) written since `since`, sorted: "log.csv,
// summary.json, ..." (at most 6 named, then "and N more").
std::string WrittenFiles(const std::string& dir, std::filesystem::file_time_type since) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    std::error_code e2;
    const std::string name = entry.path().filename().string();
    if (!name.empty() && name[0] != '.' && entry.is_regular_file(e2) &&
        entry.last_write_time(e2) >= since)
      names.push_back(name);  // hidden files (the folder's lock) are not outputs
  }
  std::sort(names.begin(), names.end());
  std::string out;
  for (size_t i = 0; i < names.size() && i < 6; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > 6) out += " and " + std::to_string(names.size() - 6) + " more";
  return out;
}

int RunCommand(const std::string& script, const std::string& out,
               const std::vector<std::string>& sets) {
  clampsim::lua::ScriptOptions options;
  options.path = script;
  options.out_dir = out;
  options.sets = ParseSets(sets);
  // One progress line on a terminal only: never when piped or under CI.
  options.progress = isatty(fileno(stderr)) && std::getenv("CI") == nullptr;
  // File times can be coarser than the clock (a few ms): a second of slack, so that a file
  // written right at the start counts, and only a run less than a second earlier could show.
  const auto started = std::filesystem::file_time_type::clock::now() - std::chrono::seconds(1);
  const clampsim::lua::ScriptOutcome outcome = clampsim::lua::RunScript(options);
  for (const std::string& name : outcome.unused_sets)
    std::fprintf(stderr, "clampsim: warning: --set %s was not read by the script\n", name.c_str());
  // A script whose every simulation has out = "" writes nothing: said, not silent.
  if (!outcome.out_dirs.empty() &&
      std::all_of(outcome.out_dirs.begin(), outcome.out_dirs.end(),
                  [](const std::string& d) { return d.empty(); }))
    std::printf("clampsim: nothing written: no simulation of %s has an output folder (out = \"\")\n",
                script.c_str());
  for (const std::string& dir : outcome.out_dirs) {
    if (dir.empty()) continue;
    const std::string written = WrittenFiles(dir, started);
    if (!written.empty()) std::printf("clampsim: output in %s (%s)\n", dir.c_str(), written.c_str());
  }
  for (const std::string& table : outcome.iso_tables) std::printf("%s", table.c_str());
  if (outcome.signal) {
    std::fflush(stdout);
    std::fprintf(stderr, "clampsim: interrupted by %s; the outputs say so\n",
                 clampsim::SignalName(outcome.signal).c_str());
    return clampsim::SignalExitCode(outcome.signal);
  }
  // clampsim.expect_* also count in a plain run: a failed one fails the command.
  int failed = 0;
  for (const clampsim::lua::Expectation& e : outcome.expectations) {
    if (e.pass) continue;
    std::fprintf(stderr, "clampsim: expectation failed: %s\n", e.Describe().c_str());
    ++failed;
  }
  return failed ? 1 : 0;
}

// The executable the sweep's runs start: this one.
std::string SelfPath(const char* argv0) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(argv0) : self.string();
}

int BatchCommand(const std::string& sweep_file, const std::string& out, int jobs,
                 const std::string& shard, bool allow_unused, const char* argv0) {
  const clampsim::batch::Sweep sweep = clampsim::batch::LoadSweep(sweep_file);
  clampsim::batch::BatchOptions options;
  options.exe = SelfPath(argv0);
  options.out_dir = out.empty() ? (std::filesystem::path("out") / sweep.name).string() : out;
  options.jobs = jobs;
  options.allow_unused = allow_unused;
  if (!shard.empty()) std::tie(options.shard_k, options.shard_n) = clampsim::batch::ParseShard(shard);
  options.progress_bar = isatty(fileno(stderr)) && std::getenv("CI") == nullptr;
  const clampsim::batch::BatchOutcome outcome = clampsim::batch::RunBatch(sweep, options);
  if (outcome.signal) return clampsim::SignalExitCode(outcome.signal);
  return outcome.failed ? 1 : 0;
}

int MergeCommand(const std::vector<std::string>& dirs, std::string out) {
  std::vector<std::string> missing;
  const clampsim::batch::ResultsFile merged = clampsim::batch::MergeResults(dirs, &missing);
  if (out.empty()) out = dirs.front();
  clampsim::batch::WriteResults(out, "results", merged.header, merged.rows);
  size_t failed = 0;
  for (const auto& row : merged.rows) failed += row.status != "ok";
  std::printf("clampsim merge: %zu of %zu runs, %zu failed; wrote %s/results.csv and .json\n",
              merged.rows.size(), merged.header.runs_total, failed, out.c_str());
  for (const std::string& m : missing)
    std::fprintf(stderr, "clampsim merge: shard %s is missing\n", m.c_str());
  if (merged.rows.size() < merged.header.runs_total)
    std::fprintf(stderr, "clampsim merge: %zu runs are missing\n",
                 merged.header.runs_total - merged.rows.size());
  return (failed || !missing.empty() || merged.rows.size() < merged.header.runs_total) ? 1 : 0;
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

// "65,130=2 F_qs": horizontal lines, each VALUE or VALUE=LABEL.
std::vector<clampsim::render::HLine> ParseHLines(const std::string& text, const std::string& what) {
  std::vector<clampsim::render::HLine> out;
  for (const std::string& item : SplitCommas(text)) {
    const size_t eq = item.find('=');
    clampsim::render::HLine h;
    const std::string value = item.substr(0, eq);
    try {
      size_t used = 0;
      h.value = std::stod(value, &used);
      if (used != value.size() || !std::isfinite(h.value)) throw std::invalid_argument(value);
    } catch (const std::exception&) {
      throw clampsim::Error(what + ": '" + value + "' is not a number");
    }
    if (eq != std::string::npos) h.label = item.substr(eq + 1);
    out.push_back(h);
  }
  return out;
}

// --subplot 'y=A,B|y2=C|ylabel=L|yrange=0,1|hlines=65=f_max|kind=lines|logy=1|weight=2'.
clampsim::render::PlotPanel ParsePanel(const std::string& text) {
  clampsim::render::PlotPanel p;
  const std::string what = "--subplot '" + text + "'";
  size_t start = 0;
  while (start <= text.size()) {
    const size_t semi = text.find('|', start);
    const std::string field = text.substr(start, semi == std::string::npos ? std::string::npos : semi - start);
    start = semi == std::string::npos ? text.size() + 1 : semi + 1;
    if (field.empty()) continue;
    const size_t eq = field.find('=');
    if (eq == std::string::npos) throw clampsim::Error(what + ": '" + field + "' is not key=value");
    const std::string key = field.substr(0, eq), value = field.substr(eq + 1);
    if (key == "y") {
      p.y = SplitCommas(value);
    } else if (key == "y2") {
      p.y2 = SplitCommas(value);
    } else if (key == "ylabel") {
      p.ylabel = value;
    } else if (key == "y2label") {
      p.y2label = value;
    } else if (key == "title") {
      p.title = value;
    } else if (key == "kind") {
      p.kind = value;
    } else if (key == "yrange") {
      p.yrange = clampsim::render::ParseRange(value, what + " yrange");
    } else if (key == "y2range") {
      p.y2range = clampsim::render::ParseRange(value, what + " y2range");
    } else if (key == "hlines") {
      p.hlines = ParseHLines(value, what + " hlines");
    } else if (key == "logy") {
      p.logy = value == "1" || value == "true";
    } else if (key == "weight") {
      try {
        p.weight = std::stod(value);
      } catch (const std::exception&) {
        throw clampsim::Error(what + ": weight '" + value + "' is not a number");
      }
    } else {
      throw clampsim::Error(what + ": unknown key '" + key +
                            "' (known: y, y2, ylabel, y2label, title, kind, yrange, y2range, "
                            "hlines, logy, weight)");
    }
  }
  return p;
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

  std::string sweep_file, batch_out, shard;
  int jobs = 1;
  CLI::App* batch = app.add_subcommand("batch", "Run a parameter sweep, one process per run");
  batch->add_option("sweep", sweep_file, "Sweep file (Lua, returns {script, grid | list, set})")->required();
  batch->add_option("--jobs,-j", jobs, "Runs at a time")->capture_default_str();
  batch->add_option("--shard", shard, "Run only the K-th of N slices, K/N (e.g. 2/4)");
  batch->add_option("--out", batch_out, "Sweep folder (default out/<sweep name>)");
  bool allow_unused = false;
  batch->add_flag("--allow-unused", allow_unused,
                  "Run even when a swept parameter is never read by the script");

  std::vector<std::string> merge_dirs;
  std::string merge_out;
  CLI::App* merge = app.add_subcommand("merge", "Join sharded sweep results into results.csv/json");
  merge->add_option("dirs", merge_dirs, "Sweep folders holding results-K-of-N.json")->required();
  merge->add_option("--out", merge_out, "Output folder (default: the first folder)");

  clampsim::cli::TestOptions test_options;
  std::vector<std::string> test_sets;
  CLI::App* test = app.add_subcommand("test", "Run a regression script: expectations and goldens");
  test->add_option("script", test_options.script, "Regression script (tests/regression/*.lua)")->required();
  test->add_option("--out", test_options.out, "Output folder (default out/test/<name>)");
  test->add_option("--golden", test_options.golden, "Golden file (default <dir>/goldens/<name>.json)");
  test->add_flag("--update-goldens", test_options.update_goldens,
                 "Rewrite the golden values from this run (refused when a check failed)");
  test->add_flag("--force", test_options.force,
                 "With --update-goldens: write them even though a check failed");
  test->add_option("--set", test_sets, "Script parameter name=value (repeatable)")->take_all();

  clampsim::cli::SuiteOptions suite_options;
  std::string suite_only, suite_jobs;
  CLI::App* suite = app.add_subcommand("suite", "Run every thesis script and write REPORT.md");
  suite->add_option("--out", suite_options.out_dir, "Output folder")->capture_default_str();
  suite->add_flag("--quick", suite_options.quick, "Short versions (the spec's quick sets)");
  suite->add_flag("--report-only", suite_options.report_only,
                  "Run nothing: rewrite REPORT.md (and the plots) from the last run's folders");
  suite->add_option("--only", suite_only, "Comma-separated script names (e.g. table_2_2,obb_distance)");
  suite->add_option("--scripts", suite_options.scripts_dir, "Scripts folder (default scripts/thesis)");
  suite->add_option("--spec", suite_options.spec, "Report spec (default <scripts>/report_spec.json)");
  CLI::Option* suite_jobs_option = suite->add_option("--jobs,-j", suite_jobs,
                    "Scripts run at a time (default: the number of cores, " +
                        std::to_string(clampsim::cli::DefaultSuiteJobs()) + " here)");

  std::string bench_name;
  CLI::App* bench = app.add_subcommand("bench", "List benchmarks, or run one by name");
  bench->add_option("name", bench_name, "Benchmark to run");

  clampsim::cli::ObbTreeCommandOptions obbtree_options;
  bool obbtree_location_only = false, obbtree_no_cache = false;
  obbtree_options.cache_dir = clampsim::clamp::DefaultObbTreeCacheDir();
  CLI::App* obbtree = app.add_subcommand("obbtree", "Build or load a mesh's OBB tree and print its inspection");
  obbtree->add_option("mesh", obbtree_options.mesh, "Mesh file (STL, OBJ, DAE) or box:LX,LY,LZ")->required();
  obbtree->add_option("--depth", obbtree_options.params.depth, "Levels")->capture_default_str();
  obbtree->add_option("--r-fine", obbtree_options.params.r_fine, "Sampling radius, m")->capture_default_str();
  obbtree->add_option("--r-coarse", obbtree_options.params.r_coarse, "Seed sampling radius, m")->capture_default_str();
  obbtree->add_option("--importance", obbtree_options.params.importance, "Normal weight, m")->capture_default_str();
  obbtree->add_flag("--location-only", obbtree_location_only, "Cluster by location only (importance 0)");
  obbtree->add_option("--seed", obbtree_options.params.seed, "Sampling and k-means seed")->capture_default_str();
  obbtree->add_option("--max-samples", obbtree_options.max_samples, "Pre-partition into trees of at most N samples (0: one tree)")->capture_default_str();
  obbtree->add_option("--cache", obbtree_options.cache_dir, "Cache folder")->capture_default_str();
  obbtree->add_flag("--no-cache", obbtree_no_cache, "Build without the cache");
  obbtree->add_flag("--json", obbtree_options.json, "Print one JSON object");

  std::string mesh_dir = "robots/panda/meshes";
  CLI::App* meshes = app.add_subcommand("make-meshes", "Write the Panda's link meshes (STL)");
  meshes->add_option("--out", mesh_dir, "Output folder")->capture_default_str();

  // render: the script sets up its simulation; sim:run() renders it instead of running.
  std::string scene, render_out = "snapshot.png", camera = "auto", overlays, video;
  int width = 800, height = 600;
  double fps = 30, speed = 1;
  std::vector<std::string> render_sets;
  CLI::App* render = app.add_subcommand("render", "Render a scene script's set-up to PNG without running it");
  render->add_option("scene", scene, "Lua scene or experiment script")->required();
  render->add_option("--out", render_out, "Output PNG")->capture_default_str();
  render->add_option("--camera", camera, "auto, closeup, front, side, top or iso")->capture_default_str();
  render->add_option("--video", video, "Run the script and record it to this MP4 (ffmpeg)");
  render->add_option("--fps", fps, "Video frames per second")->capture_default_str();
  render->add_option("--speed", speed, "Simulated seconds per video second")->capture_default_str();
  render->add_option("--width", width, "Image width, px")->capture_default_str();
  render->add_option("--height", height, "Image height, px")->capture_default_str();
  render->add_option("--overlays", overlays, "Comma-separated: zones, contacts, target, label, clamp");
  render->add_option("--set", render_sets, "Script parameter name=value (repeatable)")->take_all();

  clampsim::render::PlotSpec plot_spec;
  std::string plot_y, plot_y2, plot_hlines, plot_xrange, plot_yrange, plot_y2range;
  std::vector<std::string> plot_subplots;
  CLI::App* plot = app.add_subcommand("plot", "Plot CSV columns to PNG through gnuplot");
  plot->add_option("csv", plot_spec.csv, "CSV file with a header row (e.g. a run's log.csv)")->required();
  plot->add_option("--x", plot_spec.x, "x column")->capture_default_str();
  plot->add_option("--y", plot_y, "Comma-separated y columns (or give --subplot)");
  plot->add_option("--y2", plot_y2, "Comma-separated columns on a second axis on the right");
  plot->add_option("--out", plot_spec.file, "Output PNG")->required();
  plot->add_option("--kind", plot_spec.kind, "lines, timeline or bars")->capture_default_str();
  plot->add_option("--title", plot_spec.title, "Title");
  plot->add_option("--xlabel", plot_spec.xlabel, "x axis label (default: the x column)");
  plot->add_option("--ylabel", plot_spec.ylabel, "y axis label");
  plot->add_option("--y2label", plot_spec.y2label, "Second y axis label");
  plot->add_option("--hlines", plot_hlines,
                   "Comma-separated horizontal lines, each VALUE or VALUE=LABEL (e.g. 65=f_max head)");
  plot->add_option("--xrange", plot_xrange, "x range LO,HI (an empty end is open)");
  plot->add_option("--yrange", plot_yrange, "y range LO,HI");
  plot->add_option("--y2range", plot_y2range, "Second y axis range LO,HI");
  plot->add_option("--group", plot_spec.group,
                   "Column whose values split the rows into curves, e.g. a sweep parameter");
  plot->add_flag("--markers", plot_spec.markers, "A marker at every point");
  plot->add_flag("--logx", plot_spec.logx, "Log scale on x");
  plot->add_flag("--logy", plot_spec.logy, "Log scale on y");
  plot->add_option("--subplot", plot_subplots,
                   "A stacked panel, top first (repeatable): 'y=A,B|y2=C|ylabel=L|y2label=L|"
                   "yrange=LO,HI|y2range=LO,HI|hlines=V=LABEL,...|kind=K|logy=1|weight=W'")
      ->take_all();
  plot->add_option("--width", plot_spec.width, "Width, px")->capture_default_str();
  plot->add_option("--height", plot_spec.height, "Height, px")->capture_default_str();

  CLI11_PARSE(app, argc, argv);
  // Interrupt signals stop a command in whole outputs (common/interrupt.h). A sweep or the
  // suite stops its runs first, so it gives itself longer than they have.
  if (*run || *test || *render || *obbtree || *plot) clampsim::InstallInterruptHandlers();
  if (*batch || *suite) clampsim::InstallInterruptHandlers(clampsim::kParentInterruptGrace);
  try {
    if (*run) return RunCommand(script, out, sets);
    if (*bench) return clampsim::cli::RunBenchmark(bench_name);
    if (*obbtree) {
      if (obbtree_location_only) obbtree_options.params.importance = 0.0;
      if (obbtree_no_cache) obbtree_options.cache_dir.clear();
      return clampsim::cli::RunObbTreeCommand(obbtree_options);
    }
    if (*batch) return BatchCommand(sweep_file, batch_out, jobs, shard, allow_unused, argv[0]);
    if (*merge) return MergeCommand(merge_dirs, merge_out);
    if (*suite) {
      suite_options.exe = SelfPath(argv[0]);
      suite_options.only = SplitCommas(suite_only);
      suite_options.jobs = suite_jobs_option->count() == 0 ? clampsim::cli::DefaultSuiteJobs()
                                              : clampsim::cli::ParseSuiteJobs(suite_jobs);
      return clampsim::cli::RunSuite(suite_options);
    }
    if (*test) {
      test_options.sets = ParseSets(test_sets);
      return clampsim::cli::RunRegressionTest(test_options);
    }
    if (*render) {
      clampsim::lua::ScriptOptions options;
      options.path = scene;
      options.out_dir = (std::filesystem::temp_directory_path() /
                         ("clampsim-render-" + std::to_string(::getpid()))).string();
      options.sets = ParseSets(render_sets);
      const bool record = !video.empty();
      if (record) {
        if (width % 2 || height % 2)
          throw clampsim::Error("--video: --width and --height must be even, got " +
                                std::to_string(width) + "x" + std::to_string(height));
        if (!(fps >= 1 && fps <= 240)) throw clampsim::Error("--fps must lie in [1, 240]");
        if (!(speed > 0) || !std::isfinite(speed)) throw clampsim::Error("--speed must be > 0");
      }
      if (width <= 0 || width > 16384 || height <= 0 || height > 16384) {
        throw clampsim::Error("render: --width " + std::to_string(width) + " --height " +
                              std::to_string(height) + ": each must be in [1, 16384] px");
      }
      const std::vector<std::string> cameras = clampsim::render::CameraNames();
      if (std::find(cameras.begin(), cameras.end(), camera) == cameras.end()) {
        std::string known;
        for (const std::string& c : cameras) known += (known.empty() ? "" : ", ") + c;
        throw clampsim::Error("render: --camera '" + camera + "': expected one of " + known);
      }
      // Rendered to a new temporary file, renamed over the image or video only on success: a
      // failure never removes an earlier one, and a script that never calls sim:run() is caught.
      const std::string product = record ? video : render_out;
      clampsim::CreateParentFolder(product, record ? "render --video" : "render --out");
      const std::string temporary =
          clampsim::TemporaryPathFor(product) + (record ? ".mp4" : ".png");
      std::filesystem::remove(temporary);
      if (!record) options.render.file = temporary;
      options.render.video = record ? std::filesystem::absolute(temporary).string() : "";
      options.render.fps = fps;
      options.render.speed = speed;
      options.render.camera = camera;
      options.render.width = width;
      options.render.height = height;
      options.render.overlays = SplitCommas(overlays);
      int signal = 0;
      try {
        signal = clampsim::lua::RunScript(options).signal;
      } catch (...) {
        std::filesystem::remove_all(options.out_dir);
        std::filesystem::remove(temporary);
        throw;
      }
      std::filesystem::remove_all(options.out_dir);  // the unrun summary is of no use
      if (signal) {  // nothing partial takes the image's or the video's name
        std::filesystem::remove(temporary);
        std::fprintf(stderr, "clampsim: render interrupted by %s; %s not written\n",
                     clampsim::SignalName(signal).c_str(), product.c_str());
        return clampsim::SignalExitCode(signal);
      }
      if (!std::filesystem::exists(temporary))
        throw clampsim::Error("render: " + scene + " never called sim:run(): nothing to render");
      clampsim::CommitTemporary(temporary, product, "render");
      std::printf("clampsim: wrote %s\n", product.c_str());
      return 0;
    }
    if (*plot) {
      plot_spec.y = SplitCommas(plot_y);
      plot_spec.y2 = SplitCommas(plot_y2);
      plot_spec.hlines = ParseHLines(plot_hlines, "--hlines");
      if (!plot_xrange.empty()) plot_spec.xrange = clampsim::render::ParseRange(plot_xrange, "--xrange");
      if (!plot_yrange.empty()) plot_spec.yrange = clampsim::render::ParseRange(plot_yrange, "--yrange");
      if (!plot_y2range.empty())
        plot_spec.y2range = clampsim::render::ParseRange(plot_y2range, "--y2range");
      for (const std::string& sub : plot_subplots) plot_spec.subplots.push_back(ParsePanel(sub));
      if (!plot_spec.subplots.empty() && !(plot_spec.y.empty() && plot_spec.y2.empty()))
        throw clampsim::Error("--subplot: give the y columns per panel, not with --y or --y2");
      if (plot_spec.subplots.empty() && plot_spec.y.empty())
        throw clampsim::Error("plot: give --y COLUMNS or --subplot PANEL");
      clampsim::render::Plot(plot_spec);
      std::printf("clampsim: wrote %s\n", plot_spec.file.c_str());
      return 0;
    }
    if (*meshes) {
      for (const std::string& path : clampsim::geometry::WritePandaMeshes(mesh_dir))
        std::printf("wrote %s\n", path.c_str());
      return 0;
    }
  } catch (const clampsim::Interrupted& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "clampsim: %s\n", e.what());
    return clampsim::SignalExitCode(e.signal());
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "clampsim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
