#include "sim/csv_log.h"

#include <cerrno>
#include <charconv>
#include <cstring>

#include "common/error.h"

namespace clampsim::sim {

CsvLog::~CsvLog() { Close(); }

void CsvLog::Open(const std::string& path, const std::vector<std::string>& columns) {
  Close();
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw Error("cannot write log '" + path + "': " + std::strerror(errno));
  path_ = path;
  num_columns_ = columns.size();
  std::string header;
  for (size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  header += '\n';
  std::fputs(header.c_str(), file_);
}

void CsvLog::Row(const std::vector<double>& values) {
  if (!file_) return;
  line_.clear();
  char buffer[32];
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) line_ += ',';
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), values[i]);
    line_.append(buffer, result.ptr);
  }
  line_ += '\n';
  std::fwrite(line_.data(), 1, line_.size(), file_);
}

void CsvLog::Flush() {
  if (file_) std::fflush(file_);
}

void CsvLog::Close() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

}  // namespace clampsim::sim
