#include "common/folder_lock.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

#include "common/error.h"

namespace clampsim {

namespace {

// The folders this process holds, by canonical path: flock(2) locks belong to an open file
// description, so a second open of the same file in this process would conflict with the first.
std::mutex held_mutex;
std::map<std::string, std::weak_ptr<FolderLock>>& Held() {
  static auto* held = new std::map<std::string, std::weak_ptr<FolderLock>>;
  return *held;
}

std::string ReadPid(int fd) {
  char buffer[32] = {};
  const ssize_t n = pread(fd, buffer, sizeof buffer - 1, 0);
  std::string s(buffer, n > 0 ? static_cast<size_t>(n) : 0);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

bool ProcessAlive(const std::string& pid_text) {
  char* end = nullptr;
  const long pid = std::strtol(pid_text.c_str(), &end, 10);
  if (pid <= 0 || end == pid_text.c_str()) return false;
  return kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

std::shared_ptr<FolderLock> FolderLock::Acquire(const std::string& dir, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string key = fs::weakly_canonical(fs::absolute(dir), ec).string();
  std::lock_guard<std::mutex> guard(held_mutex);
  if (auto existing = Held()[key].lock()) return existing;
  const std::string path = (fs::path(dir) / ".clampsim.lock").string();
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw Error(what + ": cannot lock the output folder '" + dir + "': " + std::strerror(errno));
  const std::string previous = ReadPid(fd);
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    throw Error(what + ": the output folder '" + dir + "' is in use by a live run (PID " +
                (previous.empty() ? std::string("unknown") : previous) +
                "); wait for it to end, or give another folder");
  }
  std::shared_ptr<FolderLock> lock(new FolderLock);
  lock->fd_ = fd;
  lock->key_ = key;
  const std::string me = std::to_string(getpid());
  if (!previous.empty() && previous != me && !ProcessAlive(previous)) lock->took_over_ = "PID " + previous;
  const std::string text = me + "\n";
  // A failed write leaves the lock held without the PID: only a refused run's message is poorer.
  const bool pid_written = ftruncate(fd, 0) == 0 && pwrite(fd, text.data(), text.size(), 0) >= 0;
  (void)pid_written;
  Held()[key] = lock;
  return lock;
}

FolderLock::~FolderLock() {
  {
    std::lock_guard<std::mutex> guard(held_mutex);
    auto it = Held().find(key_);
    if (it != Held().end() && it->second.expired()) Held().erase(it);
  }
  if (fd_ >= 0) {
    // The PID goes before the lock: a later run does not mistake this ended run for a dead one.
    const bool cleared = ftruncate(fd_, 0) == 0;  // if not, a later run warns of a dead holder
    (void)cleared;
    close(fd_);
  }
}

}  // namespace clampsim
