// The signal matrix: every long-running command (run, test, batch, render --video, the clamp
// oracle, suite, an OBB-tree build) under SIGINT, SIGTERM, SIGHUP, two SIGTERMs 10 ms apart and `timeout 2`. Each
// must end within 1 s of the signal with the exit code 128 + signal, whole log rows, a summary
// that names the ending, and no file left under a temporary name. Under SIGKILL a run leaves
// whole rows and a summary that says "running". And an output folder in use is refused.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "process_helpers.h"

namespace {

using namespace clampsim::test;  // NOLINT: the process helpers

constexpr double kEndWithin = 1.0;  // s after the signal (the issue's bound)


// The clamp oracle over more configurations than a day has seconds.
std::string OracleRun(const fs::path& started) {
  return "local out = clampsim.new{}\n"
         "local sim = clampsim.new{dt = 1e-3, duration = 0, out = ''}\n"
         "sim:robot('robots/panda/panda.urdf', {joints = 'flexible'})\n"
         "sim:environment('environments/thesis_shapes.lua')\n"
         "sim:zone{name = 'cell', box = {center = {0.5, 0, 0.5}, size = {3, 3, 3}},\n"
         "         items = {'m_hand'}}\n"
         "sim:clamp_monitor{depth = 4, r_fine = 0.02, r_coarse = 0.06, env_r_fine = 0.03,\n"
         "                  env_r_coarse = 0.09}\n"
         "io.open('" + started.string() + "', 'w'):close()\n"
         "sim:clamp_oracle{configurations = 1e8, seed = 1}\n";
}

struct Command {
  std::string name;
  // The command line, given the case's folder; the script is {dir}/script.lua.
  std::vector<std::string> (*args)(const fs::path& dir);
  // The script, which marks `started`; none: the command has started after kStartup.
  std::string (*script)(const fs::path& started);
  // The run folder whose summary.json must name the ending ("" for none: render's message).
  std::string run_dir;
};

std::vector<std::string> RunArgs(const fs::path& d) {
  return {"run", (d / "script.lua").string(), "--out", (d / "out").string()};
}
std::vector<std::string> TestArgs(const fs::path& d) {
  return {"test", (d / "script.lua").string(), "--out", (d / "out").string()};
}
std::vector<std::string> BatchArgs(const fs::path& d) {
  WriteFile(d / "sweep.lua", "return { script = 'script.lua', list = { {duration = 1000} } }\n");
  return {"batch", (d / "sweep.lua").string(), "--out", (d / "out").string()};
}
std::vector<std::string> VideoArgs(const fs::path& d) {
  return {"render", (d / "script.lua").string(), "--video", (d / "out" / "v.mp4").string(),
          "--width", "160", "--height", "120"};
}
// A fine OBB tree of a Panda link, uncached: minutes of sampling and clustering.
std::vector<std::string> ObbTreeArgs(const fs::path&) {
  return {"obbtree", "robots/panda/meshes/panda_link7.stl", "--r-fine", "0.0003", "--no-cache"};
}
constexpr auto kStartup = std::chrono::milliseconds(700);
std::vector<std::string> SuiteArgs(const fs::path& d) {
  WriteFile(d / "scripts" / "long.lua", ReadFile(d / "script.lua"));
  WriteFile(d / "scripts" / "report_spec.json",
            R"({"scripts": [{"name": "long", "section": "Signals"}]})");
  return {"suite", "--scripts", (d / "scripts").string(), "--out", (d / "out").string(),
          "--jobs", "1"};
}

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"run", RunArgs, LongRun, "out"},
      {"test", TestArgs, LongRun, "out"},
      {"batch", BatchArgs, LongRun, "out/runs/0001"},
      {"render_video", VideoArgs, LongRun, ""},
      {"oracle", RunArgs, OracleRun, "out"},
      {"suite", SuiteArgs, LongRun, "out/long"},
      {"obbtree", ObbTreeArgs, nullptr, ""},
  };
  return commands;
}

struct Delivery {
  std::string name;
  int signal;     // the one the summary names
  bool twice;     // a second one 10 ms later
  bool timeout;   // through `timeout 2` (SIGTERM to the process, then to its group)
};

const std::vector<Delivery> kDeliveries = {
    {"SIGINT", SIGINT, false, false},   {"SIGTERM", SIGTERM, false, false},
    {"SIGHUP", SIGHUP, false, false},   {"SIGTERM_twice", SIGTERM, true, false},
    {"timeout_2", SIGTERM, false, true},
};

std::string SignalText(int s) {
  return s == SIGINT ? "SIGINT" : s == SIGTERM ? "SIGTERM" : s == SIGHUP ? "SIGHUP" : "?";
}

// No temporary or partial file anywhere under `dir`; every CSV ends in a whole row of as many
// fields as its header.
void CheckFiles(const fs::path& dir, const std::string& what) {
  if (!fs::exists(dir)) return;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".tmp-"), std::string::npos) << what << ": temporary file " << e.path();
    EXPECT_NE(e.path().extension(), ".part") << what << ": partial file " << e.path();
    if (e.path().extension() != ".csv" || name.rfind("results", 0) == 0) continue;
    const std::string text = ReadFile(e.path());
    ASSERT_FALSE(text.empty()) << what << ": empty " << e.path();
    EXPECT_EQ(text.back(), '\n') << what << ": " << e.path() << " ends inside a row";
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    const auto fields = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
    const auto header = fields(line);
    int rows = 0;
    while (std::getline(in, line)) {
      ++rows;
      if (fields(line) != header) {
        ADD_FAILURE() << what << ": " << e.path() << " row " << rows << " is not whole";
        break;
      }
    }
  }
}

nlohmann::json Summary(const fs::path& run) {
  return nlohmann::json::parse(ReadFile(run / "summary.json"), nullptr, false);
}

class SignalMatrix : public testing::TestWithParam<std::tuple<size_t, size_t>> {};

// Tests that the command ends within 1 s of the signal in whole outputs that name the signal.
TEST_P(SignalMatrix, EndsInWholeOutputsNamingTheSignal) {
  const Command& c = Commands()[std::get<0>(GetParam())];
  const Delivery& d = kDeliveries[std::get<1>(GetParam())];
  const fs::path dir = fs::temp_directory_path() /
                       ("clampsim-signals-" + std::to_string(getpid())) / (c.name + "-" + d.name);
  fs::remove_all(dir);
  fs::create_directories(dir / "out");
  if (c.script) WriteFile(dir / "script.lua", c.script(dir / "started"));
  const fs::path log = dir / "output.txt";
  std::vector<std::string> argv = c.args(dir);
  argv.insert(argv.begin(), kExe);
  if (d.timeout) argv.insert(argv.begin(), {"timeout", "2"});
  const Clock::time_point start = Clock::now();
  const pid_t pid = StartProgram(argv, log);
  Clock::time_point signalled;
  if (d.timeout) {
    // timeout signals 2 s after its start, wherever the command is by then (a slow machine,
    // or a sanitizer build, may still be starting it): it must end within 1 s of that.
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) == 0 &&
           std::chrono::duration<double>(Clock::now() - start).count() < kTimeLimit)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const double waited = std::chrono::duration<double>(Clock::now() - start).count();
    EXPECT_LT(waited, 2.0 + kEndWithin) << "did not end after timeout's signal";
    EXPECT_TRUE(WIFEXITED(status)) << "ended by a signal, without its outputs";
    EXPECT_EQ(WEXITSTATUS(status), 124) << ReadFile(log);  // timeout: the command timed out
  } else {
    if (c.script)
      ASSERT_TRUE(WaitFor(dir / "started")) << ReadFile(log);
    else
      std::this_thread::sleep_for(kStartup);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    kill(pid, d.signal);
    signalled = Clock::now();
    if (d.twice) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      kill(pid, d.signal);
    }
    const Result r = Wait(pid, log);
    const double took = std::chrono::duration<double>(Clock::now() - signalled).count();
    ASSERT_FALSE(r.timed_out) << r.output;
    EXPECT_LT(took, kEndWithin) << c.name << " took " << took << " s to end";
    EXPECT_EQ(r.signal, 0) << "ended by signal " << r.signal << ", without its outputs";
    EXPECT_EQ(r.exit_code, 128 + d.signal) << r.output;
    EXPECT_NE(r.output.find("interrupted by " + SignalText(d.signal)), std::string::npos)
        << r.output;
    // Each of these commands stops by itself; the watchdog is for steps that cannot.
    EXPECT_EQ(r.output.find("did not end within"), std::string::npos) << r.output;
  }
  CheckFiles(dir / "out", c.name + " " + d.name);
  // Under timeout a slow start may meet the signal before the run exists: then no summary.
  const bool ran = fs::exists(dir / c.run_dir / "summary.json");
  if (d.timeout && !ran)
    EXPECT_NE(ReadFile(log).find("interrupted by SIGTERM"), std::string::npos) << ReadFile(log);
  if (!c.run_dir.empty() && (ran || !d.timeout)) {
    const nlohmann::json summary = Summary(dir / c.run_dir);
    ASSERT_TRUE(summary.is_object()) << "no summary in " << dir / c.run_dir << "\n"
                                     << ReadFile(log);
    EXPECT_EQ(summary.value("status", ""), "interrupted") << ReadFile(dir / c.run_dir / "summary.json");
    EXPECT_EQ(summary.value("signal", ""), SignalText(d.signal));
  } else if (c.name == "render_video") {
    EXPECT_FALSE(fs::exists(dir / "out" / "v.mp4")) << "a partial video took the final name";
  }
  fs::remove_all(dir);
}

std::string MatrixName(const testing::TestParamInfo<std::tuple<size_t, size_t>>& info) {
  return Commands()[std::get<0>(info.param)].name + "_" + kDeliveries[std::get<1>(info.param)].name;
}

INSTANTIATE_TEST_SUITE_P(Commands, SignalMatrix,
                         testing::Combine(testing::Range<size_t>(0, 7), testing::Range<size_t>(0, 5)),
                         MatrixName);

// Tests that SIGKILL, which nothing can catch, leaves whole rows and a summary "running", and
// that the next run into the folder takes over the dead run's lock with a warning.
TEST(SignalKill, LeavesWholeRowsAndARunningSummary) {
  const fs::path dir = fs::temp_directory_path() / ("clampsim-kill-" + std::to_string(getpid()));
  fs::remove_all(dir);
  WriteFile(dir / "script.lua", LongRun(dir / "started"));
  const fs::path log = dir / "output.txt";
  const pid_t pid = Start(RunArgs(dir), log);
  ASSERT_TRUE(WaitFor(dir / "started")) << ReadFile(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  kill(pid, SIGKILL);
  Wait(pid, log);
  EXPECT_EQ(Summary(dir / "out").value("status", ""), "running");
  CheckFiles(dir / "out", "SIGKILL");
  // Rows up to the last flush (at most 0.1 s of wall time before the kill): many of them.
  std::ifstream in(dir / "out" / "log.csv");
  const auto lines = std::count(std::istreambuf_iterator<char>(in), {}, '\n');
  EXPECT_GT(lines, 10);
  // The folder's lock died with the process: the next run takes it over and says so.
  WriteFile(dir / "script.lua", LongRun(dir / "started2"));
  const Result r = Wait(Start({"run", (dir / "script.lua").string(), "--out",
                               (dir / "out").string(), "--set", "duration=0.01"}, log), log);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string warnings = Summary(dir / "out").value("warnings", nlohmann::json::array()).dump();
  EXPECT_NE(warnings.find("took over the output folder's lock of PID " + std::to_string(pid)),
            std::string::npos) << warnings;
  fs::remove_all(dir);
}

// Tests that a second run into the folder of a live one is refused, naming the owner's PID,
// and leaves the live run's outputs alone.
TEST(FolderLock, SecondRunIntoALiveFolderIsRefused) {
  const fs::path dir = fs::temp_directory_path() / ("clampsim-lock-" + std::to_string(getpid()));
  fs::remove_all(dir);
  WriteFile(dir / "script.lua", LongRun(dir / "started"));
  const fs::path log = dir / "first.txt", log2 = dir / "second.txt";
  const pid_t pid = Start(RunArgs(dir), log);
  ASSERT_TRUE(WaitFor(dir / "started")) << ReadFile(log);
  const Result second = Wait(Start({"run", (dir / "script.lua").string(), "--out",
                                    (dir / "out").string(), "--set", "duration=0.01"}, log2),
                             log2);
  EXPECT_EQ(second.exit_code, 1) << second.output;
  EXPECT_NE(second.output.find("is in use by a live run (PID " + std::to_string(pid) + ")"),
            std::string::npos) << second.output;
  kill(pid, SIGTERM);
  const Result first = Wait(pid, log);
  EXPECT_EQ(first.exit_code, 128 + SIGTERM) << first.output;
  EXPECT_EQ(Summary(dir / "out").value("status", ""), "interrupted");
  // A second sweep into a live sweep's folder is refused the same way.
  WriteFile(dir / "sweep.lua", "return { script = 'script.lua', list = { {duration = 1000} } }\n");
  fs::remove(dir / "started");
  const pid_t sweep = Start(BatchArgs(dir), log);
  ASSERT_TRUE(WaitFor(dir / "started")) << ReadFile(log);
  const Result sweep2 = Wait(Start(BatchArgs(dir), log2), log2);
  EXPECT_EQ(sweep2.exit_code, 1) << sweep2.output;
  EXPECT_NE(sweep2.output.find("is in use by a live run (PID " + std::to_string(sweep) + ")"),
            std::string::npos) << sweep2.output;
  kill(sweep, SIGTERM);
  Wait(sweep, log);
  fs::remove_all(dir);
}

// Tests that an output folder removed under a running run ends it as an error that says so,
// within a few seconds (the check runs with the summary's snapshot, every second of wall time).
TEST(OutputFolder, RemovedMidRunEndsTheRunAsAnError) {
  const fs::path dir = fs::temp_directory_path() / ("clampsim-removed-" + std::to_string(getpid()));
  fs::remove_all(dir);
  WriteFile(dir / "script.lua", LongRun(dir / "started"));
  const fs::path log = dir / "output.txt";
  const pid_t pid = Start(RunArgs(dir), log);
  ASSERT_TRUE(WaitFor(dir / "started")) << ReadFile(log);
  fs::remove_all(dir / "out");
  const Result r = Wait(pid, log);
  ASSERT_FALSE(r.timed_out) << r.output;
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("was removed during the run"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

// Tests the watchdog: a run whose step cannot end (a callback blocked in a program that takes
// 5 s) still ends within 1 s of SIGTERM, with its summary "interrupted" from the run's last
// snapshot, saying why, and whole log rows.
TEST(SignalWatchdog, EndsAStuckStepWithTheRunsSummary) {
  const fs::path dir = fs::temp_directory_path() / ("clampsim-stuck-" + std::to_string(getpid()));
  fs::remove_all(dir);
  std::string script = LongRun(dir / "started");
  script.insert(script.find("sim:run()"), "sim:at(0.5, function() os.execute('sleep 5') end)\n");
  WriteFile(dir / "script.lua", script);
  const fs::path log = dir / "output.txt";
  const pid_t pid = Start(RunArgs(dir), log);
  ASSERT_TRUE(WaitFor(dir / "started")) << ReadFile(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // inside the blocked callback
  kill(pid, SIGTERM);
  const Clock::time_point signalled = Clock::now();
  const Result r = Wait(pid, log);
  const double took = std::chrono::duration<double>(Clock::now() - signalled).count();
  EXPECT_LT(took, kEndWithin);
  EXPECT_EQ(r.exit_code, 128 + SIGTERM) << r.output;
  EXPECT_NE(r.output.find("did not end within 0.5 s"), std::string::npos) << r.output;
  const nlohmann::json summary = Summary(dir / "out");
  EXPECT_EQ(summary.value("status", ""), "interrupted");
  EXPECT_EQ(summary.value("signal", ""), "SIGTERM");
  EXPECT_NE(summary.value("reason", "").find("did not end within 0.5 s"), std::string::npos)
      << summary.dump(2);
  CheckFiles(dir / "out", "stuck step");
  fs::remove_all(dir);
}

}  // namespace
