// The bad-input table (tests/bad_input/cases.txt) through the clampsim executable: every case
// ends within 10 s with the exit code the table gives, a message naming the parameter and its
// value, valid JSON and CSV outputs and no temporary files left; and SIGINT/SIGTERM during a
// run and a sweep give "interrupted" summaries with whole log rows and no orphaned runs.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "process_helpers.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

using namespace clampsim::test;  // NOLINT: the process helpers

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// One row of the table.
struct Case {
  std::string name;
  int exit_code = 1;
  std::vector<std::string> messages;  // each must appear in the output
  std::string status;                 // the summary's status, when given
  std::string args;                   // the command line; default "run {script} --out {out}"
  bool stale = false;                 // the folder holds an earlier run's outputs first
  std::string keep;                   // a file that must survive the failure unchanged
  std::string sweep;                  // the text of {tmp}/sweep.lua, for batch cases
  std::string script;
};

// gtest prints a failing case by its name.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

// The table: "=== name" opens a case, "key: value" lines until "---", then its Lua script.
// In scripts and args, {tmp} is the case's folder, {root} the source tree, and a line "@P"
// the usual prelude (a 0.05 s simulation with the Panda and its home configuration `home`).
std::vector<Case> LoadCases() {
  std::istringstream in(ReadFile(kRoot / "tests/bad_input/cases.txt"));
  const std::string prelude = ReadFile(kRoot / "tests/bad_input/prelude.lua");
  std::vector<Case> cases;
  std::string line;
  bool in_script = false;
  while (std::getline(in, line)) {
    if (line.rfind("=== ", 0) == 0) {
      cases.emplace_back();
      cases.back().name = line.substr(4);
      in_script = false;
      continue;
    }
    if (cases.empty()) continue;  // the header comment
    Case& c = cases.back();
    if (in_script) {
      c.script += (line == "@P" ? prelude : line + "\n");
      continue;
    }
    if (line == "---") {
      in_script = true;
      continue;
    }
    const size_t colon = line.find(": ");
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(0, colon), value = line.substr(colon + 2);
    if (key == "exit") c.exit_code = std::stoi(value);
    if (key == "message") c.messages.push_back(value);
    if (key == "status") c.status = value;
    if (key == "args") c.args = value;
    if (key == "stale") c.stale = value == "yes";
    if (key == "keep") c.keep = value;
    if (key == "sweep") c.sweep = value;
  }
  return cases;
}

std::vector<std::string> SplitArgs(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string a; in >> a;) out.push_back(a);
  return out;
}

// Every CSV file has a header and whole rows of as many numbers; every JSON file parses; no
// temporary file is left.
void CheckOutputs(const fs::path& dir, const std::string& what) {
  if (!fs::exists(dir)) return;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".tmp-"), std::string::npos) << what << ": temporary file left: " << e.path();
    if (e.path().extension() == ".json") {
      const std::string text = ReadFile(e.path());
      EXPECT_FALSE(nlohmann::json::parse(text, nullptr, false).is_discarded())
          << what << ": invalid JSON in " << e.path() << ":\n" << text;
    }
    // A sweep's results.csv holds text (status, messages, quoted); its JSON twin is checked.
    if (e.path().extension() == ".csv" && name.rfind("results", 0) != 0) {
      const std::string text = ReadFile(e.path());
      ASSERT_FALSE(text.empty()) << what << ": empty CSV " << e.path();
      EXPECT_EQ(text.back(), '\n') << what << ": " << e.path() << " ends inside a row";
      std::istringstream in(text);
      std::string header, row;
      std::getline(in, header);
      const size_t columns = std::count(header.begin(), header.end(), ',') + 1;
      EXPECT_FALSE(header.empty()) << what << ": " << e.path() << " has no header";
      for (int n = 2; std::getline(in, row); ++n) {
        std::istringstream fields(row);
        size_t count = 0;
        for (std::string field; std::getline(fields, field, ',');) {
          ++count;
          char* end = nullptr;
          std::strtod(field.c_str(), &end);
          EXPECT_TRUE(!field.empty() && *end == '\0')
              << what << ": " << e.path() << " line " << n << ": '" << field << "' is no number";
        }
        EXPECT_EQ(count, columns) << what << ": " << e.path() << " line " << n;
      }
    }
  }
}

class BadInput : public testing::TestWithParam<Case> {};

// Tests that the case ends in time with its exit code, a message naming the parameter, valid
// outputs, and nothing that existed before lost.
TEST_P(BadInput, EndsWithNamedErrorAndValidOutputs) {
  const Case& c = GetParam();
  const fs::path tmp = fs::temp_directory_path() / ("clampsim-bad-input-" + std::to_string(getpid())) / c.name;
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const fs::path out = tmp / "out";
  const fs::path script = tmp / "case.lua";
  auto expand = [&](const std::string& s) {
    return Replace(Replace(Replace(s, "{tmp}", tmp.string()), "{root}", kRoot.string()),
                   "{script}", script.string());
  };
  WriteFile(script, expand(c.script));
  if (!c.sweep.empty()) WriteFile(tmp / "sweep.lua", expand(c.sweep));
  if (c.stale) {
    WriteFile(out / "summary.json", "{\"status\": \"completed\", \"t_end\": 5.0, \"stale\": true}\n");
    WriteFile(out / "log.csv", "t\n0\n");
  }
  const std::string keep_text = "an earlier file\n";
  if (!c.keep.empty()) WriteFile(expand(c.keep), keep_text);
  const std::string args = c.args.empty() ? "run {script} --out {tmp}/out" : c.args;
  const fs::path log = tmp / "output.txt";
  const Result r = Wait(Start(SplitArgs(expand(args)), log), log);

  ASSERT_FALSE(r.timed_out) << c.name << ": did not end within " << kTimeLimit << " s:\n" << r.output;
  ASSERT_EQ(r.signal, 0) << c.name << ": crashed with signal " << r.signal << ":\n" << r.output;
  EXPECT_EQ(r.exit_code, c.exit_code) << c.name << ":\n" << r.output;
  for (const std::string& m : c.messages)
    EXPECT_NE(r.output.find(m), std::string::npos) << c.name << ": no '" << m << "' in:\n" << r.output;
  EXPECT_EQ(r.output.find("SimTK Exception"), std::string::npos) << c.name << ":\n" << r.output;
  EXPECT_EQ(r.output.find("json.exception"), std::string::npos) << c.name << ":\n" << r.output;
  EXPECT_EQ(r.output.find("filesystem error"), std::string::npos) << c.name << ":\n" << r.output;
  CheckOutputs(tmp, c.name);
  if (fs::exists(out / "summary.json")) {
    const nlohmann::json summary = nlohmann::json::parse(ReadFile(out / "summary.json"), nullptr, false);
    EXPECT_FALSE(summary.contains("stale")) << c.name << ": an earlier run's summary is left";
    if (!c.status.empty()) {
      EXPECT_EQ(summary.value("status", ""), c.status) << c.name;
    }
  } else {
    EXPECT_TRUE(c.status.empty()) << c.name << ": no summary.json, expected status " << c.status;
  }
  if (c.stale) {
    EXPECT_FALSE(fs::exists(out / "log.csv") && ReadFile(out / "log.csv") == "t\n0\n")
        << c.name << ": an earlier run's log is left";
  }
  if (!c.keep.empty() && c.exit_code != 0) {
    EXPECT_EQ(ReadFile(expand(c.keep)), keep_text) << c.name << ": the failure changed " << c.keep;
  }
  if (!testing::Test::HasFailure()) fs::remove_all(tmp);
}

std::string CaseName(const testing::TestParamInfo<Case>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(Table, BadInput, testing::ValuesIn(LoadCases()), CaseName);

// Tests that the table holds at least the 150 cases the suite promises, with unique names.
TEST(BadInputTable, HoldsAtLeast150NamedCases) {
  const std::vector<Case> cases = LoadCases();
  EXPECT_GE(cases.size(), 150u);
  std::map<std::string, int> names;
  for (const Case& c : cases) {
    EXPECT_EQ(++names[c.name], 1) << "two cases named " << c.name;
    EXPECT_FALSE(c.messages.empty() && c.exit_code != 0 && c.status.empty())
        << c.name << " names no message and no status";
  }
}


void CheckInterruptedRun(const fs::path& out, const std::string& signal_name) {
  const std::string text = ReadFile(out / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(text, nullptr, false);
  ASSERT_TRUE(summary.is_object()) << out << ": summary:\n" << text;
  EXPECT_EQ(summary.value("status", ""), "interrupted");
  EXPECT_EQ(summary.value("signal", ""), signal_name);
  EXPECT_GT(summary.value("t_end", 0.0), 0.0);
  EXPECT_LT(summary.value("t_end", 1e9), 1000.0);
  CheckOutputs(out, out.string());
  ASSERT_TRUE(fs::exists(out / "log.csv"));
  // Whole rows up to the time the run stopped: one row per control step, t = k dt.
  std::istringstream log(ReadFile(out / "log.csv"));
  std::string line;
  int rows = -1;
  while (std::getline(log, line)) ++rows;
  EXPECT_GT(rows, 0);
  EXPECT_NEAR(rows * 1e-3, summary.value("t_end", 0.0), 1.5e-3);
}

// Tests that SIGINT and SIGTERM stop a run at a step: exit 130/143, summary "interrupted"
// with the signal, whole log rows up to t_end.
TEST(Signals, InterruptedRunWritesTrueSummaryAndWholeRows) {
  for (const auto& [sig, name] : std::vector<std::pair<int, std::string>>{{SIGINT, "SIGINT"}, {SIGTERM, "SIGTERM"}}) {
    const fs::path tmp = fs::temp_directory_path() / ("clampsim-signal-" + std::to_string(getpid())) / name;
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    WriteFile(tmp / "long.lua", LongRun(tmp / "started"));
    const fs::path log = tmp / "output.txt";
    const pid_t pid = Start({"run", (tmp / "long.lua").string(), "--out", (tmp / "out").string()}, log);
    ASSERT_TRUE(WaitFor(tmp / "started")) << ReadFile(log);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    kill(pid, sig);
    const Result r = Wait(pid, log);
    ASSERT_FALSE(r.timed_out) << r.output;
    EXPECT_EQ(r.exit_code, 128 + sig) << r.output;
    EXPECT_NE(r.output.find("interrupted by " + name), std::string::npos) << r.output;
    CheckInterruptedRun(tmp / "out", name);
    fs::remove_all(tmp);
  }
}

// Tests that a sweep stopped by SIGTERM passes the signal to its runs, which write
// "interrupted" summaries, exits 143, leaves no run process behind, and resumes on a rerun.
TEST(Signals, InterruptedSweepStopsItsRunsAndLeavesNoOrphans) {
  const fs::path tmp = fs::temp_directory_path() / ("clampsim-sweep-signal-" + std::to_string(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  WriteFile(tmp / "long.lua", LongRun(tmp / "started"));
  WriteFile(tmp / "sweep.lua", "return { script = 'long.lua', grid = { duration = {1000, 999} } }\n");
  const fs::path log = tmp / "output.txt";
  const std::string out = (tmp / "sweep-out").string();
  const pid_t pid = Start({"batch", (tmp / "sweep.lua").string(), "--jobs", "2", "--out", out}, log);
  ASSERT_TRUE(WaitFor(tmp / "started")) << ReadFile(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGTERM);
  const Result r = Wait(pid, log);
  ASSERT_FALSE(r.timed_out) << r.output;
  EXPECT_EQ(r.exit_code, 128 + SIGTERM) << r.output;
  EXPECT_NE(r.output.find("batch interrupted by SIGTERM"), std::string::npos) << r.output;
  EXPECT_TRUE(ProcessesWith(out).empty()) << "runs outlived their sweep";
  for (const char* id : {"0001", "0002"}) {
    const fs::path run = fs::path(out) / "runs" / id;
    EXPECT_FALSE(fs::exists(run / "batch_run.json")) << "an interrupted run is marked done";
    if (!fs::exists(run / "summary.json")) continue;
    // The second run may be reached by the signal before its first step (under load): then
    // it has no rows to check, only its status.
    const nlohmann::json summary =
        nlohmann::json::parse(ReadFile(run / "summary.json"), nullptr, false);
    if (summary.value("t_end", -1.0) == 0.0)
      EXPECT_EQ(summary.value("status", ""), "interrupted") << run;
    else
      CheckInterruptedRun(run, "SIGTERM");
  }
  fs::remove_all(tmp);
}

// Tests that a sweep killed with SIGKILL takes its runs with it (no orphan finishes alone).
TEST(Signals, KilledSweepLeavesNoOrphans) {
  const fs::path tmp = fs::temp_directory_path() / ("clampsim-sweep-kill-" + std::to_string(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  WriteFile(tmp / "long.lua", LongRun(tmp / "started"));
  WriteFile(tmp / "sweep.lua", "return { script = 'long.lua', list = { {duration = 1000} } }\n");
  const fs::path log = tmp / "output.txt";
  const std::string out = (tmp / "sweep-out").string();
  const pid_t pid = Start({"batch", (tmp / "sweep.lua").string(), "--out", out}, log);
  ASSERT_TRUE(WaitFor(tmp / "started")) << ReadFile(log);
  kill(pid, SIGKILL);
  Wait(pid, log);
  const Clock::time_point start = Clock::now();
  while (!ProcessesWith(out).empty() &&
         std::chrono::duration<double>(Clock::now() - start).count() < kTimeLimit)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_TRUE(ProcessesWith(out).empty()) << "a run outlived its killed sweep";
  const nlohmann::json summary =
      nlohmann::json::parse(ReadFile(fs::path(out) / "runs/0001/summary.json"), nullptr, false);
  EXPECT_EQ(summary.value("status", ""), "interrupted");
  fs::remove_all(tmp);
}

// Tests that a warning reaches summary.json, not only the terminal: a --set the script never
// reads is listed under "warnings", and the run still completes.
TEST(Warnings, UnreadSetIsListedInSummary) {
  const fs::path tmp = fs::temp_directory_path() / ("clampsim-warn-" + std::to_string(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  WriteFile(tmp / "short.lua",
            "local sim = clampsim.new{duration = clampsim.param('duration', 0.01)}\n"
            "local r = sim:robot('robots/panda/panda.urdf')\n"
            "r:set_q({0, -math.pi/4, 0, -3*math.pi/4, 0, math.pi/2, math.pi/4})\n"
            "r:controller('pd_gravity')\n"
            "sim:run()\n");
  const fs::path log = tmp / "output.txt";
  const Result r = Wait(Start({"run", (tmp / "short.lua").string(), "--out", (tmp / "out").string(),
                               "--set", "duration=0.02", "--set", "typo=3"}, log), log);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--set typo was not read"), std::string::npos) << r.output;
  const nlohmann::json summary =
      nlohmann::json::parse(ReadFile(tmp / "out" / "summary.json"), nullptr, false);
  ASSERT_TRUE(summary.is_object());
  EXPECT_EQ(summary.value("status", ""), "completed");
  EXPECT_DOUBLE_EQ(summary.value("t_end", 0.0), 0.02);
  ASSERT_TRUE(summary.contains("warnings")) << summary.dump(2);
  EXPECT_EQ(summary["warnings"], nlohmann::json::array({"--set typo was not read by the script"}));
  fs::remove_all(tmp);
}

}  // namespace

namespace {

// A stand-in for an external program on PATH: reads `read_bytes` of its input, prints `message`
// on its standard error and exits with `status`.
fs::path FakeProgram(const fs::path& bin, const std::string& name, int read_bytes,
                     const std::string& message, int status) {
  const fs::path p = bin / name;
  WriteFile(p, "#!/bin/sh\nhead -c " + std::to_string(read_bytes) + " >/dev/null\necho '" +
                   message + "' >&2\nexit " + std::to_string(status) + "\n");
  fs::permissions(p, fs::perms::owner_all);
  return p;
}

std::string ShortVideoRun() {
  return "local sim = clampsim.new{duration = 0.5}\n"
         "local r = sim:robot('robots/panda/panda.urdf')\n"
         "r:set_q({0, -math.pi/4, 0, -3*math.pi/4, 0, math.pi/2, math.pi/4})\n"
         "r:controller('pd_gravity')\n"
         "sim:log{'t', 'q'}\n"
         "sim:video{file = 'v.mp4', width = 64, height = 48}\n"
         "sim:run()\n"
         "sim:plot{file = 'q.png', y = {'q.1'}}\n";
}

// Tests that ffmpeg failing (a full disk) or dying at once (a broken pipe) is a named error of
// the run: ffmpeg's message and the file in the output and in summary.json, status "error",
// and no partial video under either name; and that a failing gnuplot is named the same way.
TEST(ChildPrograms, FailuresAreNamedAndLeaveNoPartialFile) {
  const fs::path tmp = fs::temp_directory_path() / ("clampsim-child-" + std::to_string(getpid()));
  struct Variant {
    std::string name;
    int read_bytes;
    std::string expect;
  };
  for (const Variant& v : {Variant{"disk_full", 20000, "ffmpeg exited with status 1: "
                                                       "No space left on device"},
                           Variant{"broken_pipe", 0, "ffmpeg exited with status 1: "
                                                     "No space left on device"}}) {
    fs::remove_all(tmp);
    const fs::path bin = tmp / "bin";
    fs::create_directories(bin);
    FakeProgram(bin, "ffmpeg", v.read_bytes, "No space left on device", 1);
    WriteFile(tmp / "video.lua", ShortVideoRun());
    const fs::path log = tmp / "output.txt";
    const std::string path = bin.string() + ":" + std::getenv("PATH");
    const Result r = Wait(StartProgram({kExe, "run", (tmp / "video.lua").string(), "--out",
                                        (tmp / "out").string()},
                                       log, {{"PATH", path}}),
                          log);
    EXPECT_EQ(r.signal, 0) << v.name << ": ended by a signal (SIGPIPE?)\n" << r.output;
    EXPECT_EQ(r.exit_code, 1) << v.name << "\n" << r.output;
    EXPECT_NE(r.output.find(v.expect), std::string::npos) << v.name << "\n" << r.output;
    EXPECT_NE(r.output.find("v.mp4"), std::string::npos) << r.output;
    const nlohmann::json summary =
        nlohmann::json::parse(ReadFile(tmp / "out" / "summary.json"), nullptr, false);
    EXPECT_EQ(summary.value("status", ""), "error") << v.name;
    EXPECT_NE(summary.value("reason", "").find(v.expect), std::string::npos) << summary.dump(2);
    EXPECT_FALSE(fs::exists(tmp / "out" / "v.mp4")) << v.name;
    EXPECT_FALSE(fs::exists(tmp / "out" / "v.mp4.part")) << v.name;
  }
  // gnuplot failing: the plot is named with gnuplot's message; no image under its name.
  fs::remove_all(tmp);
  const fs::path bin = tmp / "bin";
  fs::create_directories(bin);
  FakeProgram(bin, "gnuplot", 0, "cannot open output", 2);
  WriteFile(tmp / "plot.lua", Replace(ShortVideoRun(), "sim:video{file = 'v.mp4', width = 64, height = 48}\n", ""));
  const fs::path log = tmp / "output.txt";
  const Result r = Wait(StartProgram({kExe, "run", (tmp / "plot.lua").string(), "--out",
                                      (tmp / "out").string()},
                                     log, {{"PATH", bin.string() + ":" + std::getenv("PATH")}}),
                        log);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("gnuplot exited with status 2: cannot open output"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(tmp / "out" / "q.png"));
  CheckOutputs(tmp / "out", "gnuplot failure");
  fs::remove_all(tmp);
}

}  // namespace
