#pragma once
/// @file The versions of the third-party libraries viz/ is built with, for run manifests.

#include <string>
#include <utility>
#include <vector>

namespace flexgrip::viz {

/// (library, version) pairs, compile-time versions unless noted.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> library_versions();

}  // namespace flexgrip::viz
