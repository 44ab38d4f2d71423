#pragma once
// Running the clampsim executable from a test: start it in the source tree, wait for it with a
// time limit, read what it wrote. Shared by the bad-input table and the signal matrix.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace clampsim::test {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

inline constexpr double kTimeLimit = 10;  // s: the bound for any case to end

inline const fs::path kRoot = CLAMPSIM_SOURCE_DIR;
inline const std::string kExe = CLAMPSIM_EXE;

inline std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteFile(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

struct Result {
  int exit_code = -1;
  int signal = 0;  // the signal that ended the process, if one did
  bool timed_out = false;
  std::string output;  // stdout and stderr
};

// Starts `argv` (argv[0] looked up on PATH) in the source tree, output to `log`, with `env`
// added to the environment.
inline pid_t StartProgram(std::vector<std::string> argv_all, const fs::path& log,
                          const std::vector<std::pair<std::string, std::string>>& env = {}) {
  std::vector<char*> argv;
  for (std::string& a : argv_all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(kRoot.c_str()) != 0) _exit(126);
    FILE* f = std::fopen(log.c_str(), "w");
    if (!f) _exit(126);
    dup2(fileno(f), STDOUT_FILENO);
    dup2(fileno(f), STDERR_FILENO);
    setenv("CI", "1", 1);  // no progress line
    for (const auto& [name, value] : env) setenv(name.c_str(), value.c_str(), 1);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Starts the executable with `args` in the source tree, output to `log`.
inline pid_t Start(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all = {kExe};
  all.insert(all.end(), args.begin(), args.end());
  return StartProgram(all, log);
}

// Waits for `pid` up to kTimeLimit, then kills it.
inline Result Wait(pid_t pid, const fs::path& log) {
  Result r;
  const Clock::time_point start = Clock::now();
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(Clock::now() - start).count() > kTimeLimit) {
      r.timed_out = true;
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.output = ReadFile(log);
  return r;
}

// The pids of running processes whose command line holds `text`.
inline std::vector<pid_t> ProcessesWith(const std::string& text) {
  std::vector<pid_t> out;
  for (const fs::directory_entry& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = ReadFile(e.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    const std::string stat = ReadFile(e.path() / "stat");
    const size_t paren = stat.rfind(')');
    const bool zombie = paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] == 'Z';
    if (!zombie && cmdline.find(text) != std::string::npos) out.push_back(std::stoi(name));
  }
  return out;
}

// Waits until `path` exists (the run has started stepping), up to kTimeLimit.
inline bool WaitFor(const fs::path& path) {
  const Clock::time_point start = Clock::now();
  while (!fs::exists(path)) {
    if (std::chrono::duration<double>(Clock::now() - start).count() > kTimeLimit) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// A run that steps for ever (until signalled), logging every step, and marks from its first
// callback that it is stepping.
inline std::string LongRun(const fs::path& started) {
  return "local sim = clampsim.new{duration = clampsim.param('duration', 1000)}\n"
         "local r = sim:robot('robots/panda/panda.urdf')\n"
         "r:set_q({0, -math.pi/4, 0, -3*math.pi/4, 0, math.pi/2, math.pi/4})\n"
         "r:controller('pd_gravity')\n"
         "sim:log{'t', 'q', 'tau_J'}\n"
         "sim:at(0.01, function() io.open('" + started.string() + "', 'w'):close() end)\n"
         "sim:run()\n";
}

}  // namespace clampsim::test
