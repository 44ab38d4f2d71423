#include "sim/csv_log.h"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>

#include "common/atomic_file.h"
#include "common/error.h"

namespace clampsim::sim {
namespace {

// Rows are written in whole rows, in chunks of about this many bytes: the file never ends
// inside a row, even when the process is killed.
constexpr size_t kChunkBytes = 1 << 16;

}  // namespace

CsvLog::~CsvLog() {
  try {
    Close();
  } catch (const std::exception&) {
    // A destructor cannot report: Simulation::Finish closes the log itself and reports there.
  }
}

void CsvLog::Open(const std::string& path, const std::vector<std::string>& columns) {
  Close();
  CreateParentFolder(path, "log");
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw Error("cannot write log '" + path + "': " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IONBF, 0);  // CsvLog buffers whole rows itself
  path_ = path;
  num_columns_ = columns.size();
  pending_.clear();
  for (size_t i = 0; i < columns.size(); ++i) pending_ += (i ? "," : "") + columns[i];
  pending_ += '\n';
  Flush();  // the header at once: a run killed before its first flush still names its columns
}

void CsvLog::Row(const std::vector<double>& values) {
  if (!file_) return;
  char buffer[32];
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) pending_ += ',';
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), values[i]);
    pending_.append(buffer, result.ptr);
  }
  pending_ += '\n';
  // Reading the clock costs tens of ns, against a control step's tens of us.
  if (pending_.size() >= kChunkBytes ||
      std::chrono::steady_clock::now() - last_flush_ >
          std::chrono::duration<double>(kFlushSeconds))
    Flush();
}

void CsvLog::Flush() {
  if (!file_ || pending_.empty()) return;
  // One write() of whole rows; a signal arriving meanwhile cannot split a row in the file.
  const char* data = pending_.data();
  size_t left = pending_.size();
  while (left > 0) {
    const ssize_t n = ::write(fileno(file_), data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw Error("cannot write log '" + path_ + "': " + std::strerror(errno));
    data += n;
    left -= static_cast<size_t>(n);
  }
  pending_.clear();
  last_flush_ = std::chrono::steady_clock::now();
}

void CsvLog::Close() {
  if (!file_) return;
  std::string error;
  try {
    Flush();
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (std::fclose(file_) != 0 && error.empty())
    error = "cannot write log '" + path_ + "': " + std::strerror(errno);
  file_ = nullptr;
  pending_.clear();
  if (!error.empty()) throw Error(error);
}

}  // namespace clampsim::sim
