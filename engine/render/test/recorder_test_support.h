#pragma once
// Shared by the recorder tests: snapshots written into a temporary folder of their own, and
// what a recorder drew, by file name.
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>

#include "render/recorder.h"

namespace clampsim::render::test {

// A folder per process under the temp folder, removed again when the test ends.
struct SnapshotFolder {
  SnapshotFolder(const std::string& name, const SnapshotSpec& spec)
      : dir(std::filesystem::temp_directory_path() / (name + "-" + std::to_string(getpid()))),
        base(spec) {
    std::filesystem::remove_all(dir);
  }
  ~SnapshotFolder() { std::filesystem::remove_all(dir); }
  // The base spec writing `file` in the folder.
  SnapshotSpec Spec(const std::string& file) const {
    SnapshotSpec s = base;
    s.file = (dir / file).string();
    return s;
  }
  std::filesystem::path dir;
  SnapshotSpec base;
};

inline std::map<std::string, Rendered> RenderedByFile(const Recorder& recorder) {
  std::map<std::string, Rendered> by_file;
  for (const Rendered& r : recorder.rendered())
    by_file[std::filesystem::path(r.file).filename().string()] = r;
  return by_file;
}

}  // namespace clampsim::render::test
