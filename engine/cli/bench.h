#pragma once
#include <string>

namespace clampsim::cli {

// `clampsim bench [NAME]`: without a name lists the benchmarks. Each prints a table and ends
// with its headline figures as `key: value` lines. Returns the process exit code.
int RunBenchmark(const std::string& name);

}  // namespace clampsim::cli
