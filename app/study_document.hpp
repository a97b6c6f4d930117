#pragma once
/// @file A study file as a document whose numeric values can be read and changed by key, then
/// read again as a study with every check a file gets (`flexgrip calibrate`'s free values).
///
/// Keys follow the tables: `gripper.contact_stiffness`, `gripper.link_lengths[2]` (1-based, as
/// the thesis numbers L1..L12), `hinges[3].thickness` (an array of tables by its `id` or `name`),
/// `mechanism.contacts[palm].point[2]`. A value keeps the unit its file writes it in ("32 mm",
/// `{ unit = "mm", values = [...] }`); a bare number is dimensionless.

#include "app/study.hpp"
#include "app/units.hpp"

#include <memory>
#include <optional>
#include <string>

namespace flexgrip::app {

/// A numeric study value found by key: its value in `unit` (empty: dimensionless).
struct DocumentValue {
  double value = 0.0;
  std::string unit;
  std::optional<Dimension> dimension;  ///< empty for a dimensionless number
  int line = 0;                        ///< where the file writes it
};

class StudyDocument {
 public:
  /// The study's text (TOML; a YAML study through its TOML translation) and its source name for
  /// messages. Throws std::invalid_argument for malformed TOML.
  StudyDocument(std::string text, std::string source);
  ~StudyDocument();
  StudyDocument(const StudyDocument&) = delete;
  StudyDocument& operator=(const StudyDocument&) = delete;

  /// The numeric value at `key`. Throws InputError naming `field` when the key does not exist
  /// (listing the keys of the table it stopped at) or is not a number or quantity.
  [[nodiscard]] DocumentValue value(const std::string& key, const std::string& field) const;

  /// Sets the value at `key` (in its unit); the key must exist (value() first).
  void set(const std::string& key, double value);

  /// The study as it now reads (every check of a study file).
  [[nodiscard]] Study study() const;

  /// The original text with the values set since it was read written in place (comments and
  /// layout kept), `digits` significant digits.
  [[nodiscard]] std::string text(int digits = 10) const;

  [[nodiscard]] const std::string& source() const { return source_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string source_;
};

/// The TOML text of the study at `path` ("" = the embedded default; a .yaml/.yml study through
/// its TOML translation).
[[nodiscard]] std::string study_toml_text(const std::string& path);

}  // namespace flexgrip::app
