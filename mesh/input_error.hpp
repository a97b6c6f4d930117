#pragma once
/// @file Bad-input exception of the mesh module.

#include <cstdio>
#include <stdexcept>
#include <string>

namespace flexgrip::mesh {

/// Thrown for impossible geometry. The message names the field, the value and what would be
/// valid. Shares std::invalid_argument as base with every flexgrip module's input error.
class InputError : public std::invalid_argument {
public:
  InputError(const std::string& field, const std::string& value, const std::string& valid)
      : std::invalid_argument(field + ": " + value + " is not valid; " + valid) {}
};

/// A length in mm for messages, "%g mm".
[[nodiscard]] inline std::string millimetres(double metres) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g mm", metres * 1e3);
  return buf;
}

}  // namespace flexgrip::mesh
