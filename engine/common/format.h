#pragma once
// The one number formatter of messages, reports and tables: the shortest text that reads back
// as the same double (so a message names the exact value that was rejected, and identical runs
// write identical files), "nan" for every NaN.
#include <charconv>
#include <cmath>
#include <string>

namespace clampsim {

inline std::string FormatExact(double v) {
  if (std::isnan(v)) return "nan";
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, r.ptr);
}

}  // namespace clampsim
