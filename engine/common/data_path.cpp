#include "common/data_path.h"

#include <filesystem>

#ifndef CLAMPSIM_DATA_DIR
#error "CLAMPSIM_DATA_DIR must name the source tree (engine/common/CMakeLists.txt)"
#endif

namespace clampsim {

const std::string& DataDir() {
  static const std::string dir = CLAMPSIM_DATA_DIR;
  return dir;
}

std::string FindDataFile(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute() || fs::exists(path)) return path;
  const fs::path in_tree = fs::path(DataDir()) / path;
  return fs::exists(in_tree) ? in_tree.string() : path;
}

}  // namespace clampsim
