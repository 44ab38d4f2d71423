#include "cli/suite_command.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli/ablation_table.h"
#include "common/atomic_file.h"
#include "common/data_path.h"
#include "common/error.h"
#include "common/json_file.h"
#include "common/folder_lock.h"
#include "common/interrupt.h"
#include "render/plot.h"

extern char** environ;

namespace clampsim::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

struct ScriptRun {
  std::string name, script;  // name: the output folder's (<script>, or <script>_<variant>)
  std::string base;       // the script's name
  Json variant = nullptr; // the spec's variant entry this run is (null: the script's own run)
  Json spec;              // the spec's entry (an empty object for a script the spec lacks)
  bool ok = false;
  std::string message;    // why it failed
  double wall_s = 0;
  Clock::time_point start;  // when its process was started
  bool done = false;      // its outcome is known (run, loaded, or not runnable)
  bool announced = false; // its "..." line is printed
  bool quick = false;     // run in quick mode
  Json results = Json::object();
  std::vector<std::string> plot_errors;
};

std::string Resolve(const std::string& path) { return FindDataFile(path); }

Json ReadJson(const fs::path& path) { return TryReadJsonObject(path.string()); }

std::string Field(const Json& j, const char* name, const std::string& context) {
  if (!j.contains(name) || !j[name].is_string() || j[name].get<std::string>().empty())
    throw Error(context + ": field '" + name + "' must be a non-empty string");
  return j[name].get<std::string>();
}

// A variant's column label: its "label", else its name.
std::string VariantLabel(const Json& variant) {
  return variant.value("label", variant["name"].get<std::string>());
}

// The last line of a run's stderr that says "error", else its last line.
std::string LastErrorLine(const fs::path& path) {
  std::ifstream in(path);
  std::string line, last, last_error;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.find("error") != std::string::npos) last_error = line;
  }
  return last_error.empty() ? last : last_error;
}

// Starts `clampsim run SCRIPT --out DIR/<name>` for the run (its folder emptied first) and
// returns the process id; FinishScript reads its outcome once it has exited.
pid_t StartScript(const SuiteOptions& options, ScriptRun& run) {
  const fs::path dir = fs::path(options.out_dir) / run.name;
  fs::remove_all(dir);  // no stale CSV or PNG from an earlier run
  fs::create_directories(dir);
  std::vector<std::string> args = {options.exe, "run", run.script, "--out", dir.string()};
  auto add_sets = [&args](const Json& sets) {
    for (const auto& [name, value] : sets.items()) {
      args.push_back("--set");
      args.push_back(name + "=" + (value.is_string() ? value.get<std::string>() : value.dump()));
    }
  };
  if (options.quick && run.spec.contains("quick")) add_sets(run.spec["quick"]);
  if (run.variant.is_object()) add_sets(run.variant["set"]);  // after the quick ones
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  run.start = Clock::now();
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, options.exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error("suite: cannot start '" + options.exe + "': " + std::strerror(rc));
  return pid;
}

// The outcome of a run whose process exited with `status` (waitpid's): its wall time, results,
// and the failure message if any, recorded in DIR/<name>/suite_run.json.
void FinishScript(const SuiteOptions& options, ScriptRun& run, int status) {
  run.wall_s = std::chrono::duration<double>(Clock::now() - run.start).count();
  const fs::path dir = fs::path(options.out_dir) / run.name;
  const std::string err = (dir / "stderr.txt").string();
  const Json summary = ReadJson(dir / "summary.json");
  if (summary.is_object() && summary.contains("results") && summary["results"].is_object())
    run.results = summary["results"];
  const std::string run_status = summary.is_object() ? summary.value("status", "") : "";
  if (WIFSIGNALED(status)) {
    run.message = "killed by signal " + std::to_string(WTERMSIG(status));
  } else if (WEXITSTATUS(status) != 0 || run_status != "completed") {
    std::string reason = summary.is_object() && summary["reason"].is_string()
                             ? summary["reason"].get<std::string>() : "";
    if (reason.empty() || reason == "no robot: results only") reason = LastErrorLine(err);
    if (reason.empty()) reason = "exit status " + std::to_string(WEXITSTATUS(status));
    run.message = reason.substr(0, reason.find('\n'));  // the message, not the traceback
  }
  run.ok = run.message.empty();
  WriteFileAtomically((dir / "suite_run.json").string(),
                      Json{{"ok", run.ok}, {"message", run.message}, {"wall_time_s", run.wall_s},
                           {"quick", options.quick}}.dump(1) + "\n",
                      "suite");
}

// The wall time of the run's previous outcome in its folder (suite_run.json), or -1.
double PreviousWallTime(const SuiteOptions& options, const ScriptRun& run) {
  const Json marker = ReadJson(fs::path(options.out_dir) / run.name / "suite_run.json");
  if (!marker.is_object() || !marker.contains("wall_time_s") || !marker["wall_time_s"].is_number())
    return -1;
  const double t = marker["wall_time_s"].get<double>();
  return std::isfinite(t) && t >= 0 ? t : -1;
}

// --report-only: the outcome of an earlier run from its folder.
void LoadRun(const SuiteOptions& options, ScriptRun& run) {
  const fs::path dir = fs::path(options.out_dir) / run.name;
  const Json marker = ReadJson(dir / "suite_run.json");
  if (!marker.is_object()) {
    run.message = "not run (no " + (dir / "suite_run.json").string() + ")";
    return;
  }
  run.ok = marker.value("ok", false);
  run.message = marker.value("message", std::string());
  if (!run.ok && run.message.empty()) run.message = "unknown";
  run.wall_s = marker.value("wall_time_s", 0.0);
  run.quick = marker.value("quick", false);
  const Json summary = ReadJson(dir / "summary.json");
  if (summary.is_object() && summary.contains("results") && summary["results"].is_object())
    run.results = summary["results"];
}

// [lo, hi] with null for an open end.
render::Range JsonRange(const Json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 2) throw Error(what + ": expected [lo, hi]");
  auto end = [&](const Json& v) {
    if (v.is_null()) return std::nan("");
    if (!v.is_number()) throw Error(what + ": expected numbers or null");
    return v.get<double>();
  };
  return {end(j[0]), end(j[1])};
}

// A panel of a spec's plot: y, y2, kind, title, ylabel, y2label, hlines (numbers or
// [value, "label"]), yrange, y2range, logy, weight.
void ReadPanel(const Json& p, const std::string& what, render::PlotPanel* panel) {
  if (p.contains("y"))
    for (const Json& y : p["y"]) panel->y.push_back(y.get<std::string>());
  if (p.contains("y2"))
    for (const Json& y : p["y2"]) panel->y2.push_back(y.get<std::string>());
  panel->kind = p.value("kind", panel->kind);
  panel->title = p.value("title", panel->title);
  panel->ylabel = p.value("ylabel", panel->ylabel);
  panel->y2label = p.value("y2label", panel->y2label);
  if (p.contains("hlines")) {
    for (const Json& h : p["hlines"]) {
      if (h.is_number()) {
        panel->hlines.push_back({h.get<double>(), ""});
      } else if (h.is_array() && h.size() == 2 && h[0].is_number() && h[1].is_string()) {
        panel->hlines.push_back({h[0].get<double>(), h[1].get<std::string>()});
      } else {
        throw Error(what + ": hlines are numbers or [value, \"label\"]");
      }
    }
  }
  if (p.contains("yrange")) panel->yrange = JsonRange(p["yrange"], what + " yrange");
  if (p.contains("y2range")) panel->y2range = JsonRange(p["y2range"], what + " y2range");
  panel->logy = p.value("logy", false);
  panel->weight = p.value("weight", 1.0);
}

// A variant's log names some columns differently (e.g. the contact of a human's thorax for the
// box chest's): its "columns" map renames the plots' y columns.
void RenameColumns(const Json& variant, render::PlotPanel* panel) {
  if (!variant.is_object() || !variant.contains("columns")) return;
  const Json& columns = variant["columns"];
  for (std::vector<std::string>* ys : {&panel->y, &panel->y2})
    for (std::string& y : *ys)
      if (columns.contains(y)) y = columns[y].get<std::string>();
}

void DrawPlots(const SuiteOptions& options, ScriptRun& run) {
  if (!run.ok || !run.spec.contains("figures")) return;
  const fs::path dir = fs::path(options.out_dir) / run.name;
  for (const Json& figure : run.spec["figures"]) {
    if (!figure.contains("plot")) continue;
    const Json& p = figure["plot"];
    render::PlotSpec spec;
    try {
      const std::string what = run.name + " plot";
      spec.csv = (dir / Field(p, "csv", what)).string();
      spec.file = (dir / Field(p, "file", what)).string();
      spec.x = p.value("x", std::string("t"));
      spec.xlabel = p.value("xlabel", std::string());
      if (p.contains("xrange")) spec.xrange = JsonRange(p["xrange"], what + " xrange");
      spec.logx = p.value("logx", false);
      if (p.contains("width")) spec.width = p["width"].get<int>();
      if (p.contains("height")) spec.height = p["height"].get<int>();
      ReadPanel(p, what, &spec);
      RenameColumns(run.variant, &spec);
      spec.title = p.value("title", std::string());
      if (run.variant.is_object()) spec.title += " (" + VariantLabel(run.variant) + ")";
      if (p.contains("subplots")) {
        for (const Json& sub : p["subplots"]) {
          render::PlotPanel panel;
          ReadPanel(sub, what + " subplot", &panel);
          RenameColumns(run.variant, &panel);
          spec.subplots.push_back(panel);
        }
      }
      render::Plot(spec);
    } catch (const std::exception& e) {
      run.plot_errors.push_back(e.what());
    }
  }
}

// A cell: no pipes or line breaks, never empty.
std::string Cell(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out.empty() ? "n/a (empty)" : out;
}

std::string Format(double v, const Json& row) {
  char buf[64];
  if (row.contains("digits")) {
    std::snprintf(buf, sizeof buf, "%.*f", row["digits"].get<int>(), v);
  } else {
    std::snprintf(buf, sizeof buf, "%.4g", v);
  }
  return buf;
}

// Ours: the run's results[key] (divided by results[per] if given) times scale.
std::string OurValue(const ScriptRun& run, const Json& row, bool quick) {
  if (!run.ok) return "failed: " + run.message;
  auto lookup = [&](const std::string& key, double* v) -> std::string {
    if (!run.results.contains(key))
      return "n/a (" + key + " not recorded" + (quick ? "; quick mode runs fewer cases" : "") + ")";
    const Json& x = run.results[key];
    if (x.is_null()) return "never";  // an event that did not happen (recorded as nil)
    if (!x.is_number()) return "n/a (" + key + " is " + x.dump() + ")";
    *v = x.get<double>();
    return "";
  };
  double v = 0, den = 1;
  std::string missing = lookup(row["key"].get<std::string>(), &v);
  if (missing.empty() && row.contains("per")) missing = lookup(row["per"].get<std::string>(), &den);
  if (!missing.empty()) return missing;
  const double value = v / den * row.value("scale", 1.0);
  if (!std::isfinite(value)) return "n/a (not finite)";
  return Format(value, row);
}

// A figure's "ours" cell for one run: the linked PNG, a file the script wrote, or why not.
std::string FigureCell(const SuiteOptions& options, const ScriptRun& run, const Json& figure) {
  if (!run.ok) return "failed: " + run.message;
  if (figure.contains("plot")) {
    const std::string file = figure["plot"]["file"].get<std::string>();
    if (fs::exists(fs::path(options.out_dir) / run.name / file))
      return "[![" + file + "](" + run.name + "/" + file + ")](" + run.name + "/" + file + ")";
    return "failed: " + (run.plot_errors.empty() ? file + " not written" : run.plot_errors.front());
  }
  // A file the script wrote: an image (a snapshot) shows, anything else is linked.
  const std::string file = figure["file"].get<std::string>();
  const std::string link = run.name + "/" + file;
  if (!fs::exists(fs::path(options.out_dir) / run.name / file)) return "failed: " + file + " not written";
  return fs::path(file).extension() == ".png" ? "[![" + file + "](" + link + ")](" + link + ")"
                                              : "[" + file + "](" + link + ")";
}

std::string MachineLine() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return model + ", " + std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " cores online";
}

void WriteReport(const SuiteOptions& options, const Json& spec, const std::vector<ScriptRun>& runs,
                 double total_s) {
  const fs::path path = fs::path(options.out_dir) / "REPORT.md";
  std::ostringstream md;  // written whole, through a temporary file, at the end
  char buf[64];
  md << "# Thesis evaluation: the thesis' values next to ours\n\n";
  md << "Written by `clampsim suite" << (options.quick ? " --quick" : "") << "` on "
     << MachineLine() << "; " << (options.quick ? "quick mode (short versions)" : "full runs")
     << ". The thesis ran on an Intel Core i7-2600 (4 x 3.4 GHz), its experiments on a real Panda; "
     << "here everything is simulated. Each script's output (CSV, summary.json, PNG, stdout.txt, "
     << "stderr.txt) is in its folder next to this file.\n\n";
  if (spec.contains("preamble")) md << spec["preamble"].get<std::string>() << "\n\n";
  md << "## Runs\n\n| script | section | status | wall time s |\n|---|---|---|---|\n";
  for (const ScriptRun& run : runs) {
    std::snprintf(buf, sizeof buf, "%.1f", run.wall_s);
    std::string section = run.spec.value("section", std::string("n/a (not in report_spec.json)"));
    if (run.variant.is_object()) section += " (" + VariantLabel(run.variant) + ")";
    md << "| [" << run.name << "](" << run.name << "/) | " << Cell(section) << " | "
       << Cell(run.ok ? "ok" : "failed: " + run.message) << " | " << buf << " |\n";
  }
  std::snprintf(buf, sizeof buf, "%.1f", total_s);
  md << "\nTotal wall time: " << buf << " s"
     << (options.report_only ? " (the sum of the scripts' times; report rewritten with --report-only)" : "")
     << ".\n";
  for (const ScriptRun& run : runs) {
    if (run.variant.is_object()) continue;  // in its script's section, as a column
    // The script's own run, then its variants' runs: one "ours" column each.
    std::vector<const ScriptRun*> columns = {&run};
    for (const ScriptRun& other : runs)
      if (other.variant.is_object() && other.base == run.name) columns.push_back(&other);
    std::string ours_header = "ours", dashes;
    if (columns.size() > 1) {
      ours_header = "ours (" + run.spec.value("label", std::string("default")) + ")";
      for (size_t k = 1; k < columns.size(); ++k) {
        ours_header += " | ours (" + VariantLabel(columns[k]->variant) + ")";
        dashes += "---|";
      }
    }
    md << "\n## " << run.spec.value("section", run.name) << " (`" << run.name << ".lua`)\n\n";
    if (run.spec.contains("note")) md << run.spec["note"].get<std::string>() << "\n\n";
    if (run.spec.contains("rows")) {
      md << "| quantity | thesis | source | " << ours_header << " | unit | comment |\n|---|---|---|---|"
         << dashes << "---|---|\n";
      for (const Json& row : run.spec["rows"]) {
        md << "| " << Cell(row["quantity"]) << " | " << Cell(row["thesis"]) << " | " << Cell(row["source"]);
        for (const ScriptRun* c : columns) md << " | " << Cell(OurValue(*c, row, options.quick));
        // A variant's own comment on the row (why it differs from the thesis, or not).
        std::string comment = row["comment"].get<std::string>();
        for (size_t k = 1; k < columns.size(); ++k) {
          const std::string v = columns[k]->variant["name"].get<std::string>();
          if (row.contains("variant_comments") && row["variant_comments"].contains(v))
            comment += "; " + VariantLabel(columns[k]->variant) + ": " +
                       row["variant_comments"][v].get<std::string>();
        }
        md << " | " << Cell(row["unit"]) << " | " << Cell(comment) << " |\n";
      }
    } else {
      md << "No rows: the script is not in report_spec.json.\n";
    }
    if (run.spec.contains("ablations")) {
      const std::vector<std::string> models = run.spec["models"].get<std::vector<std::string>>();
      for (const Json& ablation : run.spec["ablations"]) {
        if (!run.ok) {
          md << "\n**Ablation: " << ablation["title"].get<std::string>() << "**: failed: " << Cell(run.message)
             << "\n";
        } else {
          md << AblationMarkdown(ablation, models, run.results);
        }
      }
    }
    if (run.spec.contains("figures")) {
      md << "\n| figure | thesis | " << ours_header << " | comment |\n|---|---|---|" << dashes << "---|\n";
      for (const Json& figure : run.spec["figures"]) {
        md << "| " << Cell(figure["figure"]) << " | " << Cell(figure["thesis"]);
        for (const ScriptRun* c : columns) md << " | " << Cell(FigureCell(options, *c, figure));
        md << " | " << Cell(figure["comment"]) << " |\n";
      }
    }
  }
  if (spec.contains("ours")) {
    md << "\n## Values that are ours, not the thesis'\n\n";
    for (const Json& item : spec["ours"]) md << "- " << item.get<std::string>() << "\n";
  }
  if (spec.contains("not_covered")) {
    md << "\n## Not covered\n\n";
    for (const Json& item : spec["not_covered"]) md << "- " << item.get<std::string>() << "\n";
  }
  WriteFileAtomically(path.string(), md.str(), "suite");
}

void CheckSpec(const Json& spec, const std::string& file) {
  if (!spec.is_object() || !spec.contains("scripts") || !spec["scripts"].is_array())
    throw Error(file + ": expected an object with a 'scripts' array");
  for (const Json& s : spec["scripts"]) {
    const std::string name = Field(s, "name", file + ": a script");
    const std::string ctx = file + ": script '" + name + "'";
    Field(s, "section", ctx);
    if (s.contains("quick") && !s["quick"].is_object()) throw Error(ctx + ": 'quick' must be an object");
    if (s.contains("label")) Field(s, "label", ctx);
    std::set<std::string> variants;
    for (const Json& v : s.value("variants", Json::array())) {
      const std::string vname = Field(v, "name", ctx + ": a variant");
      const std::string vctx = ctx + ", variant '" + vname + "'";
      if (vname.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
        throw Error(vctx + ": a variant's name is lower-case letters, digits and '_' (it names a folder)");
      if (!variants.insert(vname).second) throw Error(vctx + ": named twice");
      if (!v.contains("set") || !v["set"].is_object() || v["set"].empty())
        throw Error(vctx + ": 'set' must be an object of the script's --set parameters");
      if (v.contains("label")) Field(v, "label", vctx);
      if (v.contains("columns")) {
        if (!v["columns"].is_object()) throw Error(vctx + ": 'columns' must be an object");
        for (const auto& [from, to] : v["columns"].items())
          if (!to.is_string()) throw Error(vctx + ": column '" + from + "' must map to a string");
      }
    }
    for (const Json& row : s.value("rows", Json::array())) {
      const std::string rctx = ctx + ", row '" + row.value("quantity", std::string("?")) + "'";
      for (const char* f : {"quantity", "thesis", "source", "key", "unit", "comment"}) Field(row, f, rctx);
      if (row.contains("per")) Field(row, "per", rctx);
      if (row.contains("variant_comments")) {
        if (!row["variant_comments"].is_object()) throw Error(rctx + ": 'variant_comments' must be an object");
        for (const auto& [v, text] : row["variant_comments"].items())
          if (!variants.count(v) || !text.is_string())
            throw Error(rctx + ": variant_comments '" + v + "' must name a variant and hold a string");
      }
    }
    if (s.contains("ablations")) {
      if (!s["ablations"].is_array()) throw Error(ctx + ": 'ablations' must be an array");
      if (!s.contains("models") || !s["models"].is_array())
        throw Error(ctx + ": 'ablations' need 'models', the array of the script's plant models");
      std::vector<std::string> models;
      for (const Json& m : s["models"]) {
        if (!m.is_string()) throw Error(ctx + ": 'models' must hold strings");
        models.push_back(m.get<std::string>());
      }
      for (const Json& a : s["ablations"]) CheckAblationSpec(a, models, ctx + ": ablation");
    }
    for (const Json& figure : s.value("figures", Json::array())) {
      const std::string fctx = ctx + ", figure '" + figure.value("figure", std::string("?")) + "'";
      for (const char* f : {"figure", "thesis", "comment"}) Field(figure, f, fctx);
      if (figure.contains("plot")) {
        Field(figure["plot"], "csv", fctx + " plot");
        Field(figure["plot"], "file", fctx + " plot");
        const Json& p = figure["plot"];
        const bool panels = p.contains("subplots") && p["subplots"].is_array();
        if (!panels && (!p.contains("y") || !p["y"].is_array()))
          throw Error(fctx + " plot: 'y' must be an array of column names (or give 'subplots')");
        if (panels)
          for (const Json& sub : p["subplots"])
            if (!sub.contains("y") || !sub["y"].is_array())
              throw Error(fctx + " plot: each subplot needs a 'y' array of column names");
      } else {
        Field(figure, "file", fctx);
      }
    }
  }
}

}  // namespace

int DefaultSuiteJobs() {
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

int ParseSuiteJobs(const std::string& text) {
  // Digits only (no sign, blank or fraction), at most 4 of them, and not 0.
  const bool digits = !text.empty() && text.size() <= 4 &&
                      text.find_first_not_of("0123456789") == std::string::npos;
  const int n = digits ? std::stoi(text) : 0;
  if (n < 1)
    throw Error("suite --jobs: expected an integer from 1 to 9999 (scripts run at a time), got '" + text + "'");
  return n;
}

int RunSuite(const SuiteOptions& options) {
  const std::string scripts_dir = Resolve(options.scripts_dir.empty() ? "scripts/thesis" : options.scripts_dir);
  if (!fs::is_directory(scripts_dir)) throw Error("suite: no scripts folder '" + scripts_dir + "'");
  const std::string spec_file =
      options.spec.empty() ? (fs::path(scripts_dir) / "report_spec.json").string() : Resolve(options.spec);
  const Json spec = ReadJsonObject(spec_file, "suite: report spec");
  CheckSpec(spec, spec_file);
  // One suite at a time in a folder: a second one would overwrite the first one's runs.
  CreateParentFolder((fs::path(options.out_dir) / "REPORT.md").string(), "suite --out");
  const std::shared_ptr<FolderLock> lock = FolderLock::Acquire(options.out_dir, "suite --out");
  if (!lock->took_over().empty())
    std::fprintf(stderr, "clampsim suite: warning: took over the lock of %s in %s, a suite that "
                 "ended without releasing it\n", lock->took_over().c_str(), options.out_dir.c_str());

  // The spec's scripts in its order, then any other script of the folder (so a new one runs
  // and shows up in the report even before it has rows).
  std::vector<ScriptRun> runs;
  std::set<std::string> named;
  for (const Json& s : spec["scripts"]) {
    ScriptRun run;
    run.name = s["name"].get<std::string>();
    run.script = (fs::path(scripts_dir) / (run.name + ".lua")).string();
    run.base = run.name;
    run.spec = s;
    named.insert(run.name);
    runs.push_back(run);
    for (const Json& v : s.value("variants", Json::array())) {  // e.g. chest_clamp_human
      ScriptRun variant = run;
      variant.name = run.name + "_" + v["name"].get<std::string>();
      variant.variant = v;
      runs.push_back(variant);
    }
  }
  std::vector<std::string> others;
  for (const auto& entry : fs::directory_iterator(scripts_dir))
    if (entry.is_regular_file() && entry.path().extension() == ".lua" &&
        !named.count(entry.path().stem().string()))
      others.push_back(entry.path().stem().string());
  std::sort(others.begin(), others.end());
  for (const std::string& name : others) {
    ScriptRun run;
    run.name = name;
    run.script = (fs::path(scripts_dir) / (name + ".lua")).string();
    run.base = name;
    run.spec = Json::object();
    runs.push_back(run);
  }
  if (!options.only.empty()) {
    for (const std::string& name : options.only)
      if (std::none_of(runs.begin(), runs.end(), [&](const ScriptRun& r) { return r.base == name; }))
        throw Error("--only: no thesis script '" + name + "' in " + scripts_dir);
    runs.erase(std::remove_if(runs.begin(), runs.end(), [&](const ScriptRun& r) {  // variants follow
                 return std::find(options.only.begin(), options.only.end(), r.base) == options.only.end();
               }), runs.end());
  }

  if (options.jobs < 1) throw Error("suite: --jobs must be >= 1, got " + std::to_string(options.jobs));
  fs::create_directories(options.out_dir);
  // The order runs start in: the spec's with one job; with more, the longest expected first
  // (the previous run's wall times, read before any folder is emptied; a run without one
  // counts as longest, keeping the spec's order among them), so the long ones overlap.
  std::vector<size_t> order(runs.size());
  for (size_t i = 0; i < runs.size(); ++i) order[i] = i;
  if (options.jobs > 1 && !options.report_only) {
    std::vector<double> expected(runs.size());
    for (size_t i = 0; i < runs.size(); ++i) {
      const double t = PreviousWallTime(options, runs[i]);
      expected[i] = t < 0 ? INFINITY : t;
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return expected[a] > expected[b]; });
  }

  const Clock::time_point start = Clock::now();
  int failed = 0;
  // A run's lines: "[i/n] name ..." (as it starts with one job, else when its turn to print
  // comes) and its outcome, printed in the spec's order whatever order the runs end in.
  auto announce = [&](size_t i) {
    if (runs[i].announced) return;
    runs[i].announced = true;
    std::printf("clampsim suite: [%zu/%zu] %s ...\n", i + 1, runs.size(), runs[i].name.c_str());
    std::fflush(stdout);
  };
  size_t printed = 0;  // runs[0, printed) have their lines out
  auto print_done = [&] {
    for (; printed < runs.size() && runs[printed].done; ++printed) {
      const ScriptRun& run = runs[printed];
      announce(printed);
      failed += !run.ok || !run.plot_errors.empty();
      std::printf("clampsim suite: [%zu/%zu] %s %s in %.1f s%s%s\n", printed + 1, runs.size(),
                  run.name.c_str(), run.ok ? "ok" : "FAILED", run.wall_s, run.ok ? "" : ": ",
                  run.message.c_str());
      for (const std::string& e : run.plot_errors) std::printf("  plot failed: %s\n", e.c_str());
      std::fflush(stdout);
    }
  };
  std::map<pid_t, size_t> running;  // process id -> index into runs
  size_t next = 0;                  // into order
  auto fill_slots = [&] {  // starts runs while slots are free; those that need no process end here
    while (next < order.size() && running.size() < static_cast<size_t>(options.jobs)) {
      const size_t i = order[next++];
      ScriptRun& run = runs[i];
      if (options.report_only) {
        LoadRun(options, run);
        DrawPlots(options, run);
        run.done = true;
      } else if (!fs::exists(run.script)) {
        run.message = "no script " + run.script;
        run.done = true;
      } else {
        if (options.jobs == 1) announce(i);
        running.emplace(StartScript(options, run), i);
      }
    }
  };
  try {
    while (next < order.size() || !running.empty()) {
      fill_slots();
      print_done();
      if (running.empty()) continue;
      ThrowIfInterrupted();  // the handler below stops the runs; each writes its summary
      int status = 0;
      const pid_t pid = waitpid(-1, &status, WNOHANG);
      if (pid == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        continue;
      }
      if (pid < 0) {
        if (errno == EINTR) continue;
        throw Error(std::string("suite: waiting for the runs: ") + std::strerror(errno));
      }
      const auto it = running.find(pid);
      if (it == running.end()) continue;  // not one of the runs
      ScriptRun& run = runs[it->second];
      running.erase(it);
      FinishScript(options, run, status);
      if (options.jobs > 1) fill_slots();  // before drawing this one's figures: no slot idles
      DrawPlots(options, run);
      run.done = true;
      print_done();
    }
  } catch (...) {  // interrupted, or a run could not start or be waited for: stop the others
    // The runs get the signal the suite got (their summaries name it), else SIGTERM.
    for (const auto& [pid, i] : running) kill(pid, PendingSignal() ? PendingSignal() : SIGTERM);
    for (const auto& [pid, i] : running) {
      int status = 0;
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    }
    throw;
  }
  double total_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (options.report_only) {  // the runs' own times
    total_s = 0;
    for (const ScriptRun& run : runs) total_s += run.wall_s;
  }
  SuiteOptions report_options = options;
  for (const ScriptRun& run : runs) report_options.quick = report_options.quick || run.quick;
  WriteReport(report_options, spec, runs, total_s);
  std::printf("clampsim suite: %zu runs, %d failed, total wall time %.1f s; wrote %s/REPORT.md\n",
              runs.size(), failed, total_s, options.out_dir.c_str());
  return failed ? 1 : 0;
}

}  // namespace clampsim::cli
