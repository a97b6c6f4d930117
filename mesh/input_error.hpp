#pragma once
/// @file mesh's name for the project's bad-input error (errors/errors.hpp), and a length for messages.

#include "errors/errors.hpp"

#include <cstdio>
#include <string>

namespace flexgrip::mesh {

using flexgrip::InputError;

/// A length in mm for messages, "%g mm".
[[nodiscard]] inline std::string millimetres(double metres) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g mm", metres * 1e3);
  return buf;
}

}  // namespace flexgrip::mesh
