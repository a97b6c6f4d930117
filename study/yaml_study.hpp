#pragma once
/// @file Studies written in YAML: translated to the TOML the study parser reads (same keys,
/// same tables, quantities as "value unit" strings or { unit, values } maps), with every error
/// pointing at the YAML line. And the other way, for `flexgrip config --yaml`.

#include <string>
#include <string_view>
#include <vector>

namespace flexgrip::study {

struct TranslatedStudy {
  std::string toml;            ///< the study as TOML
  std::vector<int> yaml_line;  ///< per TOML line (0-based), the YAML line it came from (1-based)
};

/// YAML → TOML. The document must be a mapping; mappings under it become tables, sequences of
/// mappings arrays of tables ([[hinges]]), deeper mappings inline tables. Plain scalars are
/// typed (true/false, integers, floats including .nan and .inf), quoted ones stay strings.
/// Throws std::invalid_argument "SOURCE:LINE: malformed YAML: …" or naming the key that has no
/// TOML form (a null, a sequence of sequences of tables).
[[nodiscard]] TranslatedStudy toml_from_yaml(std::string_view yaml, const std::string& source);

/// TOML → YAML (comments are not carried over).
[[nodiscard]] std::string yaml_from_toml(std::string_view toml);

/// True for a path ending in .yaml or .yml.
[[nodiscard]] bool is_yaml_path(const std::string& path);

}  // namespace flexgrip::study
