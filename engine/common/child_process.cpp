#include "common/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/interrupt.h"

extern char** environ;

namespace clampsim {
namespace {

// A broken pipe is an error of the write (EPIPE), never the end of the process: set once,
// before any child is started.
void IgnoreSigpipe() {
  static const bool ignored = [] {
    struct sigaction action = {};
    action.sa_handler = SIG_IGN;
    sigemptyset(&action.sa_mask);
    sigaction(SIGPIPE, &action, nullptr);
    return true;
  }();
  (void)ignored;
}

std::string Tail(const std::string& path, size_t max_chars) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  if (text.size() > max_chars) text = "..." + text.substr(text.size() - max_chars);
  return text;
}

}  // namespace

bool ProgramOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
    if (access(candidate.c_str(), X_OK) == 0) return true;
  }
  return false;
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, bool pipe_stdin,
                           const std::string& what)
    : program_(argv.at(0)), what_(what) {
  IgnoreSigpipe();
  char pattern[] = "/tmp/clampsim-child-XXXXXX";
  const int err_fd = mkstemp(pattern);
  if (err_fd < 0) throw Error(what + ": cannot create a file for " + program_ + "'s messages");
  stderr_path_ = pattern;
  int pipe_fds[2] = {-1, -1};
  if (pipe_stdin && pipe2(pipe_fds, O_CLOEXEC) != 0) {
    close(err_fd);
    throw Error(what + ": cannot create a pipe to " + program_ + ": " + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (pipe_stdin)
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[0], STDIN_FILENO);
  else
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, err_fd, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int s : {SIGPIPE, SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF |
                                      POSIX_SPAWN_SETPGROUP);
  std::vector<char*> args;
  std::vector<std::string> copy = argv;
  for (std::string& a : copy) args.push_back(a.data());
  args.push_back(nullptr);
  const int rc = posix_spawnp(&pid_, program_.c_str(), &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  close(err_fd);
  if (pipe_stdin) close(pipe_fds[0]);
  if (rc != 0) {
    if (pipe_stdin) close(pipe_fds[1]);
    std::remove(stderr_path_.c_str());
    pid_ = -1;
    throw Error(what + ": cannot start " + program_ + ": " + std::strerror(rc) +
                (rc == ENOENT ? " (install Debian's package of it)" : ""));
  }
  stdin_fd_ = pipe_stdin ? pipe_fds[1] : -1;
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !waited_) {
    Kill();
    Wait();
  }
  if (stdin_fd_ >= 0) close(stdin_fd_);
  if (!stderr_path_.empty()) std::remove(stderr_path_.c_str());
}

bool ChildProcess::Write(const void* data, size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0 && stdin_fd_ >= 0) {
    const ssize_t n = ::write(stdin_fd_, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<size_t>(n);
  }
  return size == 0;
}

void ChildProcess::Kill() {
  if (pid_ > 0 && !waited_) kill(-pid_, SIGKILL);
}

std::string ChildProcess::Wait() {
  if (stdin_fd_ >= 0) {
    close(stdin_fd_);
    stdin_fd_ = -1;
  }
  if (pid_ <= 0 || waited_) return "";
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  waited_ = true;
  std::string how;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  if (WIFEXITED(status))
    how = "exited with status " + std::to_string(WEXITSTATUS(status));
  else if (WIFSIGNALED(status))
    how = "was ended by " + SignalName(WTERMSIG(status));
  else
    how = "ended abnormally";
  const std::string message = Tail(stderr_path_, 600);
  return program_ + " " + how + (message.empty() ? "" : ": " + message);
}

}  // namespace clampsim
