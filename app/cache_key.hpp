#pragma once
/// @file What cached results are keyed on, SHA-256 of their inputs and of the build that made
/// them, and the provenance every manifest and cached case records.

#include <nlohmann/json.hpp>

#include <chrono>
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

/// Now, UTC, as ISO 8601 ("2026-12-24T23:04:27Z").
[[nodiscard]] std::string utc_now();

/// Seconds on the steady clock since `t0`.
[[nodiscard]] double seconds_since(std::chrono::steady_clock::time_point t0);

/// What every manifest.json says of where its files come from: flexgrip's version, build and
/// source commit, when (utc_now), the study's source and the SHA-256 of the study text it read.
[[nodiscard]] nlohmann::json provenance(const std::string& study_source, const std::string& study_text);

}  // namespace flexgrip::app
