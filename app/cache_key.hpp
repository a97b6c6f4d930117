#pragma once
/// @file What cached results are keyed on: SHA-256 of their inputs and of the build that made them.

#include <filesystem>
#include <string>

namespace flexgrip::app {

/// SHA-256 of `text`, 64 hex digits.
[[nodiscard]] std::string sha256(const std::string& text);

/// SHA-256 of the running executable: the build the results come from and part of every cache
/// key, so a rebuilt flexgrip never reuses a result computed by other code. Empty when the
/// executable cannot be read (caches are then not used).
[[nodiscard]] const std::string& build_id();

/// The source commit flexgrip was built from, as `git describe --always --dirty` gives it
/// ("d570d0dd85cd", "d570d0dd85cd-dirty" for a tree with changes not committed), "unknown"
/// outside a git clone: what `--version` prints and every manifest names beside build_id().
[[nodiscard]] const char* source_commit();

/// $XDG_CACHE_HOME/flexgrip, else ~/.cache/flexgrip; empty when neither is set.
[[nodiscard]] std::filesystem::path default_cache_dir();

}  // namespace flexgrip::app
