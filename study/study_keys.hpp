#pragma once
/// @file The values of a Study by key, on the struct: what a sweep case, an optimiser trial, a
/// calibration step and Python's `Study.set` change, without writing and reading TOML text.
///
/// The keys are those of the study file and of `--set` (StudyDocument): `gripper.friction`,
/// `gripper.link_lengths[2]` (1-based), `hinges[3].thickness` (a hinge by its id),
/// `mechanism.contacts[palm].point[2]` (an entry by its name), `sensors[8].noise`. Values are SI
/// (m, N, rad, Pa, ...), booleans 0 or 1. A value set here is not checked: call validate() on the
/// study once every value is set, as a file's reader would.

#include "study/study.hpp"
#include "study/study_document.hpp"
#include "study/units.hpp"

#include <optional>
#include <string>
#include <vector>

namespace flexgrip::study {

/// One value a study holds.
struct StudyKey {
  std::string key;                     ///< canonical: `hinges[3].thickness`
  std::optional<Dimension> dimension;  ///< empty: a plain number
  bool integer = false;                ///< a count, an id or a seed
  bool boolean = false;                ///< true or false, as 1 or 0
};

/// Every value `s` holds, in the order of a study file: the keys that study_value and
/// set_study_value take for this study.
[[nodiscard]] std::vector<StudyKey> study_keys(const Study& s);

/// The key `key` of `s` (`.N` accepted for `[N]`). Throws InputError naming `field` with the
/// keys of the table it stopped at when `s` has no such value.
[[nodiscard]] StudyKey study_key(const Study& s, const std::string& key, const std::string& field);

/// The value at `key`, SI. Throws as study_key.
[[nodiscard]] double study_value(const Study& s, const std::string& key, const std::string& field);

/// Sets the value at `key` to `value` (SI; an integer rounded, a boolean nonzero = true). Throws
/// as study_key, and InputError for a non-finite value. Nothing is validated: validate(s) after.
void set_study_value(Study& s, const std::string& key, double value, const std::string& field);

/// The value at `key` as a command table reads it (a ValueLookup): lengths in mm and angles in
/// degrees, as users think in them, everything else SI; an integer setting refused as a
/// document refuses it. Throws InputError naming `field`.
[[nodiscard]] DocumentValue display_value(const Study& s, const std::string& key, const std::string& field);

/// display_value as a ValueLookup (`s` must outlive it).
[[nodiscard]] ValueLookup lookup(const Study& s);

/// A study varied at a few keys, each value in the unit its study file writes it in (what the
/// tables of a sweep, an optimisation and a calibration give): at(values) is the study with them
/// set and validated. What a sweep case, an optimiser trial and a calibration step evaluate.
class StudyVariation {
 public:
  /// A key and the unit its values come in ("" for a plain number, an integer or a boolean).
  struct Value {
    std::string key, unit;
  };
  /// Throws InputError naming `field` for a key `base` does not hold or a unit not of its dimension.
  StudyVariation(Study base, const std::vector<Value>& values, const std::string& field);

  /// The base study with value i at key i (in its unit), then validate(): throws its InputError.
  [[nodiscard]] Study at(const std::vector<double>& values) const;
  [[nodiscard]] const Study& base() const { return base_; }

 private:
  Study base_;
  std::vector<std::string> keys_;
  std::vector<double> factors_;  ///< unit → SI
};

/// The study as one text that names every value it holds (the keys' values at full precision,
/// SI, and every name, kind and choice), independent of how its file was written (units,
/// comments, order, defaults left out): two studies that compute the same give the same text.
/// What a cache hashes. `source` and the unused-key warnings are left out.
[[nodiscard]] std::string canonical_study(const Study& s);

}  // namespace flexgrip::study
