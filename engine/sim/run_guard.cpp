#include "sim/run_guard.h"

#include <filesystem>

namespace clampsim::sim {

void RemoveStaleOutputs(const std::string& out_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (out_dir.empty() || !fs::is_directory(out_dir, ec)) return;
  for (const char* name : {"summary.json", "log.csv"}) fs::remove(fs::path(out_dir) / name, ec);
  // Temporary files of a run that was killed before it could rename them.
  for (const fs::directory_entry& e : fs::directory_iterator(out_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp-") != std::string::npos)
      fs::remove(e.path(), ec);
  }
}

}  // namespace clampsim::sim
