#pragma once
// The one exception type for bad input (files, parameters, scripts). Its message names the file,
// line or parameter and what was expected, so the CLI can print it as is.
#include <stdexcept>
#include <string>

namespace clampsim {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace clampsim
