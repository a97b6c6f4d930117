#pragma once
/// @file Reading a study (study/study.hpp) from TOML or YAML text: what the CLI, the Python module
/// and a C++ caller of the installed package all use.

#include "study/study.hpp"

#include <map>
#include <string>
#include <string_view>

namespace flexgrip::study {

/// The embedded default study (the thesis gripper), as TOML text.
[[nodiscard]] std::string_view default_study_text();

/// Labels for lines of a study's text: a value refused on such a line is named by its label
/// ("--set gripper.friction") instead of "SOURCE:LINE: key".
using LineLabels = std::map<int, std::string>;

/// Parses a study. Throws std::invalid_argument with one line "SOURCE:LINE: key: problem" for
/// malformed TOML, unknown keys, wrong types, missing or impossible values ("LABEL: problem" for
/// a value on a line of `labels`).
[[nodiscard]] Study parse_study(std::string_view text, const std::string& source, const LineLabels& labels = {});

/// Parses a study written in YAML (study/yaml_study.hpp): its TOML translation, with errors at
/// the YAML line.
[[nodiscard]] Study parse_study_yaml(std::string_view text, const std::string& source);

/// Reads and parses a study file (YAML by a .yaml/.yml name); an empty path gives the default.
[[nodiscard]] Study load_study(const std::string& path);

/// How messages name the study at `path`: "<default>" for the embedded one (""), "<stdin>" for
/// standard input ("-"), else the path.
[[nodiscard]] std::string study_source(const std::string& path);

}  // namespace flexgrip::study
