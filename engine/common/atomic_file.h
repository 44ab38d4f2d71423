#pragma once
// Files that a reader never sees half-written: write to a temporary name in the same folder,
// then rename over the target (atomic on POSIX file systems). A failure leaves any earlier file
// at the target untouched.
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

#include "common/error.h"

namespace clampsim {

// Creates the folder that will hold `path`; the error names the folder and the reason.
inline void CreateParentFolder(const std::string& path, const std::string& what) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec || !std::filesystem::is_directory(parent)) {
    throw Error(what + ": cannot create the folder '" + parent.string() + "' for '" + path +
                "': " + (ec ? ec.message() : std::string("a file of that name exists")));
  }
}

// ".<name>.tmp-<pid>-<n>" beside `path`: hidden, unique per process and call (two threads
// may write the same file: a run's summary and the interrupt watchdog's), on the same file
// system.
inline std::string TemporaryPathFor(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path p(path);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                             "-" + std::to_string(counter++)))
      .string();
}

// Renames the finished temporary file over `path`; on failure removes it and throws.
inline void CommitTemporary(const std::string& temporary, const std::string& path,
                            const std::string& what) {
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw Error(what + ": cannot write '" + path + "': " + reason);
  }
}

// Writes `content` to `path` through a temporary file, creating the folder.
inline void WriteFileAtomically(const std::string& path, const std::string& content,
                                const std::string& what) {
  CreateParentFolder(path, what);
  const std::string temporary = TemporaryPathFor(path);
  std::FILE* f = std::fopen(temporary.c_str(), "wb");
  if (!f) throw Error(what + ": cannot write '" + temporary + "': " + std::strerror(errno));
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    std::remove(temporary.c_str());
    throw Error(what + ": failed writing '" + path + "'");
  }
  CommitTemporary(temporary, path, what);
}

}  // namespace clampsim
