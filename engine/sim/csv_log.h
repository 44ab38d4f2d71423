#pragma once
// A CSV log of named columns, one row per call; numbers in shortest round-trip form, so logs of
// identical runs are byte-identical and lose no precision.
#include <cstdio>
#include <string>
#include <vector>

namespace clampsim::sim {

class CsvLog {
 public:
  CsvLog() = default;
  ~CsvLog();
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  void Open(const std::string& path, const std::vector<std::string>& columns);
  bool is_open() const { return file_ != nullptr; }
  void Row(const std::vector<double>& values);
  void Flush();
  void Close();
  const std::string& path() const { return path_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::string line_;
  size_t num_columns_ = 0;
};

}  // namespace clampsim::sim
