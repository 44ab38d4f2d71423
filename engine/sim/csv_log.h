#pragma once
// A CSV log of named columns, one row per call; numbers in shortest round-trip form, so logs of
// identical runs are byte-identical and lose no precision. The file is written at its own path
// in whole rows, at least every kFlushSeconds of wall time: a run that is killed (SIGKILL, a
// node's failure) leaves every row up to the last flush, and never half a row. Whether the
// table is complete is summary.json's to say (status "running" until the run ends).
#include <chrono>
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

  static constexpr double kFlushSeconds = 0.1;

  void Open(const std::string& path, const std::vector<std::string>& columns);
  bool is_open() const { return file_ != nullptr; }
  void Row(const std::vector<double>& values);
  void Flush();  // writes the buffered whole rows
  void Close();  // flushes and closes; a write error is thrown
  const std::string& path() const { return path_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::chrono::steady_clock::time_point last_flush_;
  std::string pending_;  // whole rows not yet written
  size_t num_columns_ = 0;
};

}  // namespace clampsim::sim
