#pragma once
// A CSV log of named columns, one row per call; numbers in shortest round-trip form, so logs of
// identical runs are byte-identical and lose no precision. The file is written in whole rows
// under a temporary name and renamed to its path by Close(), so a reader never sees a partial
// table.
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
  void Flush();  // writes the buffered whole rows
  void Close();  // flushes and renames the table to its path
  const std::string& path() const { return path_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::string temporary_;
  std::string pending_;  // whole rows not yet written
  size_t num_columns_ = 0;
};

}  // namespace clampsim::sim
