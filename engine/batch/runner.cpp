#include "batch/runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/json_file.h"
#include "common/folder_lock.h"
#include "common/interrupt.h"

extern char** environ;

namespace clampsim::batch {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kMarker = "batch_run.json";

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Null for a file that is missing or unreadable (a run killed while writing it).
nlohmann::ordered_json ReadJson(const fs::path& path) { return TryReadJsonObject(path.string()); }

// The reason a failed run gives: the last "clampsim: error: ..." line of its stderr, else
// its last non-empty line.
std::string LastErrorLine(const fs::path& stderr_path) {
  std::ifstream in(stderr_path);
  std::string line, last, last_error;
  while (std::getline(in, line)) {
    // A progress line is rewritten with \r; keep what follows the last one.
    const size_t cr = line.rfind('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    last = line;
    if (line.rfind("clampsim: error: ", 0) == 0) last_error = line.substr(17);
  }
  return last_error.empty() ? last : last_error;
}

// The row of a finished run from its folder: the marker the batch wrote and the run's
// summary.json.
ResultRow ReadRow(const RunSpec& run, const fs::path& dir, const nlohmann::ordered_json& marker) {
  ResultRow row;
  row.id = run.id;
  row.parameters = run.parameters;
  row.status = marker.value("status", "failed");
  row.exit_code = marker.value("exit_code", -1);
  row.message = marker.value("message", "");
  row.wall_time_s = marker.value("wall_time_s", 0.0);
  const nlohmann::ordered_json summary = ReadJson(dir / "summary.json");
  if (summary.is_object()) {
    row.run_status = summary.value("status", "");
    row.results = summary.value("results", nlohmann::ordered_json::object());
    if (summary.contains("iso_ts_15066")) row.iso = summary["iso_ts_15066"];
  }
  return row;
}

std::string FormatDuration(double s) {
  char buffer[32];
  if (s < 60)
    std::snprintf(buffer, sizeof buffer, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(buffer, sizeof buffer, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else
    std::snprintf(buffer, sizeof buffer, "%dh%02dm", static_cast<int>(s) / 3600,
                  (static_cast<int>(s) % 3600) / 60);
  return buffer;
}

std::string Parameters(const RunSpec& run) {
  std::string s;
  for (const auto& [name, value] : run.parameters) s += (s.empty() ? "" : " ") + name + "=" + value;
  return s;
}

// An interrupt signal (common/interrupt.h): the batch stops its runs and leaves them
// unfinished (no marker), so that a rerun redoes exactly those.

struct Running {
  pid_t pid;
  size_t index;  // into the shard's runs
  Clock::time_point start;
};

pid_t Spawn(const BatchOptions& options, const std::string& script, const RunSpec& run,
            const fs::path& dir) {
  std::vector<std::string> args = {options.exe, "run", script, "--out", dir.string()};
  for (const auto& [name, value] : run.parameters) {
    args.push_back("--set");
    args.push_back(name + "=" + value);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
  // Everything the child needs is prepared before fork(): after it, only async-signal-safe
  // calls until exec.
  const int in_fd = open("/dev/null", O_RDONLY | O_CLOEXEC);
  const int out_fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int err_fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (in_fd < 0 || out_fd < 0 || err_fd < 0) {
    const std::string reason = std::strerror(errno);
    for (int fd : {in_fd, out_fd, err_fd})
      if (fd >= 0) close(fd);
    throw Error("batch: cannot open the output files in '" + dir.string() + "': " + reason);
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    // Its own process group, so that a terminal's Ctrl-C reaches the sweep alone (which
    // passes it on once), and SIGTERM when the sweep dies, however it dies.
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(128 + SIGTERM);  // the sweep died before prctl
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    dup2(in_fd, STDIN_FILENO);
    dup2(out_fd, STDOUT_FILENO);
    dup2(err_fd, STDERR_FILENO);
    execv(options.exe.c_str(), argv.data());
    _exit(127);
  }
  const int fork_errno = errno;
  for (int fd : {in_fd, out_fd, err_fd}) close(fd);
  if (pid < 0)
    throw Error("batch: cannot start '" + options.exe + "': " + std::strerror(fork_errno));
  setpgid(pid, pid);  // also from here, so the group exists before any signal is sent to it
  return pid;
}

}  // namespace

BatchOutcome RunBatch(const Sweep& sweep, const BatchOptions& options) {
  if (options.jobs < 1) throw Error("--jobs must be >= 1");
  if (options.out_dir.empty()) throw Error("batch: no output folder");
  if (!options.allow_unused) {
    const std::vector<std::string> unread = UnreadParameters(sweep);
    if (!unread.empty()) {
      std::string names;
      for (const std::string& n : unread) names += (names.empty() ? "'" : ", '") + n + "'";
      throw Error("sweep " + sweep.file + ": parameter" + (unread.size() > 1 ? "s " : " ") + names +
                  " swept but never read by " + sweep.script +
                  " (no clampsim.param of that name): every run would be the same; fix the "
                  "name, or pass --allow-unused");
    }
  }
  const std::vector<RunSpec> runs = Shard(sweep.runs, options.shard_k, options.shard_n);
  const std::string script_bytes = ReadFile(sweep.script);
  const fs::path out_dir = options.out_dir;
  CreateParentFolder((out_dir / "runs" / "x").string(), "batch --out");
  // One sweep at a time in a folder: a second one would overwrite the first one's runs.
  const std::shared_ptr<FolderLock> lock = FolderLock::Acquire(out_dir.string(), "batch --out");
  if (!lock->took_over().empty())
    std::fprintf(stderr, "clampsim batch: warning: took over the lock of %s in %s, a sweep that "
                 "ended without releasing it\n", lock->took_over().c_str(), out_dir.c_str());

  BatchOutcome outcome;
  outcome.results_stem = options.shard_n > 1 ? "results-" + std::to_string(options.shard_k) +
                                                   "-of-" + std::to_string(options.shard_n)
                                             : "results";
  std::vector<ResultRow> rows(runs.size());
  std::vector<size_t> pending;
  for (size_t i = 0; i < runs.size(); ++i) {
    const fs::path dir = out_dir / "runs" / runs[i].id;
    const nlohmann::ordered_json marker = ReadJson(dir / kMarker);
    if (marker.is_object() && marker.value("status", "") == "ok" &&
        marker.value("key", "") == RunKey(script_bytes, runs[i].parameters) &&
        fs::exists(dir / "summary.json")) {
      rows[i] = ReadRow(runs[i], dir, marker);
      ++outcome.skipped;
    } else {
      pending.push_back(i);
    }
  }
  std::fprintf(stderr, "clampsim batch: %s, %zu runs%s%s, %zu to run, %d skipped (done before), %d job%s\n",
               sweep.name.c_str(), runs.size(),
               options.shard_n > 1 ? (" in shard " + std::to_string(options.shard_k) + "/" +
                                      std::to_string(options.shard_n)).c_str() : "",
               options.shard_n > 1 ? (" of " + std::to_string(sweep.runs.size())).c_str() : "",
               pending.size(), outcome.skipped, options.jobs, options.jobs == 1 ? "" : "s");

  const Clock::time_point start = Clock::now();
  std::vector<Running> running;
  size_t next = 0, finished = 0;
  double run_seconds = 0;  // summed wall time of the runs finished here, for the ETA
  Clock::time_point last_draw = start - std::chrono::seconds(1);
  auto draw = [&](bool force) {
    if (!options.progress_bar) return;
    const Clock::time_point now = Clock::now();
    if (!force && now - last_draw < std::chrono::milliseconds(250)) return;
    last_draw = now;
    const size_t total = runs.size(), complete = outcome.skipped + finished;
    const int width = 30;
    const int filled = total ? static_cast<int>(width * complete / total) : width;
    std::string bar(filled, '#');
    bar += std::string(width - filled, '-');
    std::string eta = "--";
    if (finished > 0) {
      const double mean = run_seconds / finished;
      const double elapsed_running = [&] {
        double s = 0;
        for (const Running& r : running)
          s += std::min(mean, std::chrono::duration<double>(now - r.start).count());
        return s;
      }();
      eta = FormatDuration(std::max(0.0, (mean * (pending.size() - finished) - elapsed_running) /
                                             options.jobs));
    }
    std::fprintf(stderr, "\r[%s] %zu/%zu done, %d failed, %zu running, ETA %s   ", bar.c_str(),
                 complete, total, outcome.failed, running.size(), eta.c_str());
    std::fflush(stderr);
  };

  while (finished < pending.size()) {
    if (const int signal = PendingSignal()) {
      // Each run gets the signal once: it stops at its next control step and writes its
      // summary ("interrupted"); without a marker, a rerun redoes it.
      for (const Running& r : running) kill(-r.pid, signal);
      for (const Running& r : running) waitpid(r.pid, nullptr, 0);
      if (options.progress_bar) std::fprintf(stderr, "\n");
      std::fprintf(stderr,
                   "clampsim: error: batch interrupted by %s: %zu of %zu runs finished and kept, "
                   "%zu stopped; rerun the same command to resume\n",
                   SignalName(signal).c_str(), outcome.skipped + finished, runs.size(),
                   running.size());
      outcome.signal = signal;
      return outcome;
    }
    while (running.size() < static_cast<size_t>(options.jobs) && next < pending.size()) {
      const size_t i = pending[next++];
      const fs::path dir = out_dir / "runs" / runs[i].id;
      fs::remove_all(dir);  // nothing stale from an earlier attempt
      fs::create_directories(dir);
      running.push_back({Spawn(options, sweep.script, runs[i], dir), i, Clock::now()});
      draw(true);
    }
    int wstatus = 0;
    const pid_t pid = waitpid(-1, &wstatus, WNOHANG);
    if (pid == 0) {
      draw(false);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw Error(std::string("batch: waitpid failed: ") + std::strerror(errno));
    }
    auto it = std::find_if(running.begin(), running.end(),
                           [pid](const Running& r) { return r.pid == pid; });
    if (it == running.end()) continue;  // not one of ours
    const Running r = *it;
    running.erase(it);
    const size_t i = r.index;
    const double wall = std::chrono::duration<double>(Clock::now() - r.start).count();
    const fs::path dir = out_dir / "runs" / runs[i].id;
    nlohmann::ordered_json marker;
    marker["id"] = runs[i].id;
    marker["key"] = RunKey(script_bytes, runs[i].parameters);
    marker["script"] = sweep.script;
    marker["parameters"] = runs[i].parameters;
    std::string message;
    int exit_code = 0;
    if (WIFSIGNALED(wstatus)) {
      const int sig = WTERMSIG(wstatus);
      exit_code = 128 + sig;
      message = "killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
    } else {
      exit_code = WEXITSTATUS(wstatus);
      if (exit_code != 0) {
        const nlohmann::ordered_json summary = ReadJson(dir / "summary.json");
        if (summary.is_object() && !summary.value("reason", "").empty() &&
            summary.value("status", "") != "completed" && summary.value("status", "") != "stopped")
          message = summary.value("reason", "");
        else
          message = LastErrorLine(dir / "stderr.txt");
        if (message.empty()) message = "exit status " + std::to_string(exit_code);
        // The traceback stays in the run's stderr.txt; the row keeps the message.
        const size_t traceback = message.find("\nstack traceback:");
        if (traceback != std::string::npos) message.erase(traceback);
      }
    }
    marker["status"] = exit_code == 0 ? "ok" : "failed";
    marker["exit_code"] = exit_code;
    marker["message"] = message;
    marker["wall_time_s"] = wall;
    WriteFileAtomically((dir / kMarker).string(), marker.dump(2) + "\n", "batch");
    rows[i] = ReadRow(runs[i], dir, marker);
    ++finished;
    ++outcome.ran;
    run_seconds += wall;
    if (exit_code != 0) ++outcome.failed;  // for the progress display
    if (options.progress_bar) {
      if (exit_code != 0) {
        std::fprintf(stderr, "\r\033[Kclampsim batch: run %s failed: %s\n", runs[i].id.c_str(),
                     message.c_str());
      }
      draw(true);
    } else {
      std::fprintf(stderr, "clampsim batch: [%zu/%zu] %s %s %.2f s  %s%s%s\n",
                   outcome.skipped + finished, runs.size(), runs[i].id.c_str(),
                   exit_code == 0 ? "ok" : "FAILED", wall, Parameters(runs[i]).c_str(),
                   exit_code == 0 ? "" : ": ", message.c_str());
    }
  }
  if (options.progress_bar) std::fprintf(stderr, "\n");
  outcome.rows = std::move(rows);
  outcome.failed = 0;  // of the shard's runs, skipped ones included (they are all ok)
  for (const ResultRow& row : outcome.rows) outcome.failed += row.status != "ok";

  ResultsHeader header;
  header.sweep = sweep.file;
  header.name = sweep.name;
  header.script = sweep.script;
  header.runs_total = sweep.runs.size();
  if (options.shard_n > 1)
    header.shard = std::to_string(options.shard_k) + "/" + std::to_string(options.shard_n);
  WriteResults(options.out_dir, outcome.results_stem, header, outcome.rows);
  const double total = std::chrono::duration<double>(Clock::now() - start).count();
  std::fprintf(stderr, "clampsim batch: %zu runs: %zu ok, %d failed, %d skipped (done before); %.1f s\n",
               runs.size(), runs.size() - outcome.failed, outcome.failed, outcome.skipped, total);
  for (const ResultRow& row : outcome.rows)
    if (row.status != "ok")
      std::fprintf(stderr, "  failed %s (%s): %s\n", row.id.c_str(),
                   Parameters({row.id, row.parameters}).c_str(), row.message.c_str());
  std::fprintf(stderr, "clampsim batch: results in %s/%s.csv and .json\n", options.out_dir.c_str(),
               outcome.results_stem.c_str());
  return outcome;
}

}  // namespace clampsim::batch
