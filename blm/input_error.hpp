#pragma once
/// @file Bad-input exception of the blm module.

#include <cstdio>
#include <stdexcept>
#include <string>

namespace flexgrip::blm {

/// Thrown for input the model cannot use (wrong shapes, non-positive noise, unknown
/// sensor ids). The message names the field, the value and what would be valid.
/// Derives from std::invalid_argument, the base every flexgrip module's input error
/// shares, so the app can map all of them to one exit code.
class InputError : public std::invalid_argument {
public:
  InputError(const std::string& field, const std::string& value, const std::string& valid)
      : std::invalid_argument(field + ": " + value + " is not valid; " + valid) {}
};

/// A number as a person would write it in a message: "%g" (6 significant digits).
[[nodiscard]] inline std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace flexgrip::blm
