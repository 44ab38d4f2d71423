#pragma once
#include <memory>
#include <string>

namespace clampsim {

// An output folder held by this process: `<dir>/.clampsim.lock`, locked with flock(2), so the
// lock ends with the process however it ends. A folder held by another live process is refused
// with an error naming its PID; a lock file left by a dead process is taken over, and
// `took_over` says whose it was (for a warning). One process may hold a folder more than once
// (several simulations of a script, one after another).
class FolderLock {
 public:
  static std::shared_ptr<FolderLock> Acquire(const std::string& dir, const std::string& what);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  const std::string& took_over() const { return took_over_; }

 private:
  FolderLock() = default;
  int fd_ = -1;
  std::string key_;
  std::string took_over_;  // "PID 1234" of a dead holder, or empty
};

}  // namespace clampsim
