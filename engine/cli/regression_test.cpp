#include "cli/regression_test.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/json_file.h"
#include "common/interrupt.h"
#include "lua/script.h"

namespace clampsim::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// A golden entry's number `field`: finite, and >= 0 unless `signed_ok`; the error names the
// file, the key and the field.
double GoldenNumber(const Json& entry, const char* field, double fallback, bool signed_ok,
                    const std::string& path, const std::string& key) {
  if (!entry.is_object())
    throw Error("golden '" + path + "': results." + key + " must be an object {value = ...}");
  if (!entry.contains(field)) {
    if (std::string(field) == "value")
      throw Error("golden '" + path + "': results." + key + " has no 'value'");
    return fallback;
  }
  const Json& v = entry[field];
  if (!v.is_number())
    throw Error("golden '" + path + "': results." + key + "." + field + " = " + v.dump() +
                " must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x) || (!signed_ok && x < 0))
    throw Error("golden '" + path + "': results." + key + "." + field + " = " + v.dump() +
                " must be a finite number" + (signed_ok ? "" : " >= 0"));
  return x;
}

std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

// New golden keys start tight: a deterministic run reproduces its figures exactly on one
// machine; loosen a key by hand where another compiler or libm may differ.
double DefaultTolerance(double v) { return std::max(1e-6 * std::abs(v), 1e-9); }

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

bool IsWallClockKey(const std::string& key) {
  // The last dotted component names the quantity ("clamp.set_1.mean_us" -> "mean_us").
  const size_t dot = key.rfind('.');
  const std::string name = dot == std::string::npos ? key : key.substr(dot + 1);
  if (name == "rtf" || name == "wall_time_s" || name == "wall_s" || name == "render_s" ||
      name == "tree_load_s" || name == "cpu_s")
    return true;
  for (const char* unit : {"_us", "_ms", "_ns"})
    if (EndsWith(name, unit)) return true;
  // Ratios of two timings and real-time factors are clock readings too.
  return name.rfind("speedup", 0) == 0 || EndsWith(name, "_rtf");
}

namespace {

}  // namespace

int RunRegressionTest(const TestOptions& options) {
  const std::string stem = fs::path(options.script).stem().string();
  lua::ScriptOptions run;
  run.path = options.script;
  run.out_dir = options.out.empty() ? (fs::path("out") / "test" / stem).string() : options.out;
  run.sets = options.sets;
  const std::string golden_path =
      options.golden.empty()
          ? (fs::path(options.script).parent_path() / "goldens" / (stem + ".json")).string()
          : options.golden;

  std::printf("clampsim test: %s\n", options.script.c_str());
  std::fflush(stdout);
  const lua::ScriptOutcome outcome = lua::RunScript(run);  // a script error throws
  const std::string logs = outcome.out_dirs.empty() ? run.out_dir : outcome.out_dirs.front();
  if (outcome.signal) {  // neither a pass nor a failure of the checks: no verdict
    std::fprintf(stderr, "clampsim test: %s interrupted by %s: no verdict; logs in %s\n",
                 options.script.c_str(), SignalName(outcome.signal).c_str(), logs.c_str());
    return SignalExitCode(outcome.signal);
  }
  int checks = 0;
  std::vector<std::string> failures;
  for (const lua::Expectation& e : outcome.expectations) {
    ++checks;
    std::printf("  %-4s %s\n", e.pass ? "ok" : "FAIL", e.Describe().c_str());
    if (!e.pass) failures.push_back(e.Describe());
  }

  // Golden values against the first simulation's summary.json results.
  const fs::path summary_path = fs::path(logs) / "summary.json";
  Json results = Json::object();
  if (fs::exists(summary_path)) {
    const Json summary = ReadJsonObject(summary_path.string(), "summary");
    results = summary.value("results", Json::object());
    // A run that did not complete (stopped early, never run) is not a pass, whatever it recorded.
    const std::string status = summary.value("status", "");
    ++checks;
    const std::string check = "the run completed (status " + status + ": " +
                              summary.value("reason", "") + ")";
    std::printf("  %-4s %s\n", status == "completed" ? "ok" : "FAIL", check.c_str());
    if (status != "completed") failures.push_back(check);
  }
  const bool has_golden = fs::exists(golden_path);
  if (options.update_goldens && !failures.empty() && !options.force) {
    std::fprintf(stderr,
                 "clampsim test: FAIL %s: %zu of %d checks failed; goldens not written "
                 "(fix the run, or pass --force to write them anyway)\n",
                 options.script.c_str(), failures.size(), checks);
    for (const std::string& f : failures) std::fprintf(stderr, "  %s\n", f.c_str());
    std::fprintf(stderr, "  logs: %s (summary.json)\n", logs.c_str());
    return 1;
  }
  // A missing golden file is the same with and without --golden: a note, no golden checks.
  if (options.update_goldens) {
    Json old = has_golden ? ReadJsonObject(golden_path, "golden") : Json::object();
    const Json old_results = old.value("results", Json::object());
    const std::set<std::string> ignore = old.value("ignore", std::set<std::string>{});
    const std::set<std::string> include = old.value("include", std::set<std::string>{});
    Json golden = old.is_object() ? old : Json::object();  // keeps a comment, say
    golden["script"] = options.script;
    golden["ignore"] = ignore;
    if (!include.empty()) golden["include"] = include;
    golden["results"] = Json::object();
    std::vector<std::string> clock_keys;
    for (const auto& [key, value] : results.items()) {
      if (ignore.count(key) || !value.is_number()) continue;
      // Goldens hold physics: wall-clock figures only when the golden file includes them.
      if (IsWallClockKey(key) && !include.count(key)) {
        clock_keys.push_back(key);
        continue;
      }
      const double v = value.get<double>();
      Json entry = old_results.value(key, Json::object());
      entry["value"] = v;
      if (!entry.contains("tolerance")) entry["tolerance"] = DefaultTolerance(v);
      golden["results"][key] = entry;
    }
    for (const auto& [key, entry] : old_results.items())
      if (!golden["results"].contains(key))
        std::printf("  note: golden %s dropped (%s)\n", key.c_str(),
                    IsWallClockKey(key) && !include.count(key)
                        ? "it measures wall time; list it under \"include\" to keep it"
                        : "the run no longer records it");
    if (!clock_keys.empty()) {
      std::string list;
      for (const std::string& k : clock_keys) list += (list.empty() ? "" : ", ") + k;
      std::printf("  note: not written, they measure wall time: %s\n", list.c_str());
    }
    WriteFileAtomically(golden_path, golden.dump(2) + "\n", "golden");
    std::printf("  wrote %s (%zu values)\n", golden_path.c_str(), golden["results"].size());
  } else if (has_golden) {
    const Json golden = ReadJsonObject(golden_path, "golden");
    const Json golden_results = golden.value("results", Json::object());  // outlives the loop
    const std::set<std::string> include = golden.value("include", std::set<std::string>{});
    for (const auto& [key, entry] : golden_results.items()) {
      if (IsWallClockKey(key) && !include.count(key)) {
        std::printf("  note: golden %s skipped: it measures wall time (list it under \"include\" "
                    "to check it)\n", key.c_str());
        continue;
      }
      ++checks;
      const double g = GoldenNumber(entry, "value", 0, true, golden_path, key);
      const double tol = GoldenNumber(entry, "tolerance", 0, false, golden_path, key) +
                         GoldenNumber(entry, "rel_tolerance", 0, false, golden_path, key) * std::abs(g);
      std::string line;
      bool pass = false;
      if (!results.contains(key) || !results[key].is_number()) {
        line = "golden " + key + ": not recorded by the run (golden " + Num(g) + ")";
      } else {
        const double x = results[key].get<double>();
        pass = std::abs(x - g) <= tol;
        line = "golden " + key + ": " + Num(x) + " vs golden " + Num(g) + ", |diff| " +
               Num(std::abs(x - g)) + (pass ? " <= " : " > ") + "tolerance " + Num(tol);
      }
      std::printf("  %-4s %s\n", pass ? "ok" : "FAIL", line.c_str());
      if (!pass) failures.push_back(line);
    }
  } else {
    std::printf("  note: no golden file %s (make one with --update-goldens)\n", golden_path.c_str());
  }
  for (const std::string& table : outcome.iso_tables) std::printf("%s", table.c_str());
  std::fflush(stdout);
  if (checks == 0 && !options.update_goldens) {
    std::fprintf(stderr, "clampsim test: FAIL %s: no checks (no expect_* and no golden file)\n",
                 options.script.c_str());
    return 1;
  }
  if (!failures.empty()) {
    std::fprintf(stderr, "clampsim test: FAIL %s: %zu of %d checks failed\n", options.script.c_str(),
                 failures.size(), checks);
    for (const std::string& f : failures) std::fprintf(stderr, "  %s\n", f.c_str());
    std::fprintf(stderr, "  logs: %s (log.csv, summary.json)\n", logs.c_str());
    return 1;
  }
  std::printf("clampsim test: PASS %s (%d checks; logs in %s)\n", options.script.c_str(), checks,
              logs.c_str());
  return 0;
}

}  // namespace clampsim::cli
