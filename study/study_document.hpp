#pragma once
/// @file A study file as a document whose numeric values can be read and changed by key, then
/// read again as a study with every check a file gets (`flexgrip calibrate`'s free values).
///
/// Keys follow the tables: `gripper.contact_stiffness`, `gripper.link_lengths[2]` (1-based, as
/// the thesis numbers L1..L12), `hinges[3].thickness` (an array of tables by its `id` or `name`),
/// `mechanism.contacts[palm].point[2]`. A value keeps the unit its file writes it in ("32 mm",
/// `{ unit = "mm", values = [...] }`); a bare number is dimensionless.

#include "study/study_file.hpp"
#include "study/units.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace flexgrip::study {

/// A numeric study value found by key: its value in `unit` (empty: dimensionless).
struct DocumentValue {
  double value = 0.0;
  std::string unit;
  std::optional<Dimension> dimension;  ///< empty for a dimensionless number
  int line = 0;                        ///< where the file writes it
  bool integer = false;                ///< an integer setting (a count, an id, a seed): value() with integers
};

/// Where a command table's keys find their study values (a document, or a Study: study_keys.hpp):
/// the value at `key` in the unit it is given in; throws InputError naming `field`.
using ValueLookup = std::function<DocumentValue(const std::string& key, const std::string& field)>;

class StudyDocument {
 public:
  /// The study's text (TOML; a YAML study through its TOML translation) and its source name for
  /// messages. Throws std::invalid_argument for malformed TOML.
  StudyDocument(std::string text, std::string source);
  ~StudyDocument();
  StudyDocument(const StudyDocument&) = delete;
  StudyDocument& operator=(const StudyDocument&) = delete;

  /// The numeric value at `key`. Throws InputError naming `field` when the key does not exist
  /// (listing the keys of the table it stopped at) or is not a number or quantity, or is an
  /// integer setting unless `integers`.
  [[nodiscard]] DocumentValue value(const std::string& key, const std::string& field, bool integers = false) const;

  /// Sets the value at `key` (in its unit; an integer setting to v rounded); the key must exist
  /// (value() first). A value its file writes as a quantity string may take another `unit` of its
  /// dimension (written as given).
  void set(const std::string& key, double value, const std::string& unit = "");

  /// The boolean at `key` (gripper.load_dependence), or nothing when the value there is not a
  /// boolean. Throws InputError naming `field` when the key does not exist.
  [[nodiscard]] std::optional<bool> boolean(const std::string& key, const std::string& field) const;

  /// Sets the boolean at `key` (boolean() first).
  void set_boolean(const std::string& key, bool value);

  /// The line (1-based) where the file writes the value at `key`.
  [[nodiscard]] int line(const std::string& key, const std::string& field) const;

  /// The value at `key` as TOML writes it ("0.2", "\"3 N/mm\"", "true").
  [[nodiscard]] std::string token(const std::string& key, const std::string& field) const;

  /// Whether the study holds a value at `key`.
  [[nodiscard]] bool has(const std::string& key) const;

  /// The line (1-based) of the header of the table at `key` (`gripper`, `hinges[3]`), or nothing
  /// when the table is absent or written inline (no header to write a key under).
  [[nodiscard]] std::optional<int> table_header_line(const std::string& key) const;

  /// The study as it now reads (every check of a study file).
  [[nodiscard]] Study study() const;

  /// The original text with the values set since it was read written in place (comments and
  /// layout kept), `digits` significant digits (≤ 0: the shortest text that reads back exactly).
  [[nodiscard]] std::string text(int digits = 10) const;

  [[nodiscard]] const std::string& source() const { return source_; }

  /// value() as a ValueLookup (this document must outlive it).
  [[nodiscard]] ValueLookup lookup() const {
    return [this](const std::string& key, const std::string& field) { return value(key, field); };
  }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string source_;
};

/// `key` with each `.N` segment written as the selector `[N]` (`hinges.3.thickness` →
/// `hinges[3].thickness`), the form StudyDocument reads.
[[nodiscard]] std::string canonical_key(const std::string& key);

/// `toml_text` with each `KEY=VALUE` of `sets` (the command line's --set) written in place. KEY is
/// a StudyDocument key, with `.N` accepted for `[N]` (`hinges.3.thickness`); VALUE is a quantity
/// in any unit of the key's dimension ("0.9 mm"), a number for a dimensionless value, an integer
/// for an integer setting, true or false for a boolean. An optional key the study leaves out
/// (`gripper.friction` of a study that keeps its default) is written into its table first, as the
/// embedded default writes it. The result is read as a study, with every check of a file; any
/// refusal is one InputError naming "--set KEY".
[[nodiscard]] std::string with_overrides(const std::string& toml_text, const std::string& source, const std::vector<std::string>& sets);

/// The named top-level tables of the study TOML `toml_text`, re-serialised: what a stage's result
/// depends on (a stage keyed on {"material", "hinges"} is not invalidated by a new sensor noise).
/// A dotted name ("gripper.hinge_stroke") is that one key of its table.
[[nodiscard]] std::string study_sections(const std::string& toml_text, const std::vector<std::string>& names);

/// The TOML text of the study at `path` ("" = the embedded default; a .yaml/.yml study through
/// its TOML translation).
[[nodiscard]] std::string study_toml_text(const std::string& path);

}  // namespace flexgrip::study
