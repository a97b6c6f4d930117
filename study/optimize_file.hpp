#pragma once
/// @file The [optimize] table of a study (or a file of its own) read into a design problem
/// (study/optimize.hpp) on the study's keyed document, and the optimised study written back in
/// place: what `flexgrip optimize` and Python's `optimize` share (docs/design.md).

#include "study/optimize.hpp"
#include "study/study_document.hpp"

#include <memory>
#include <string>
#include <vector>

namespace flexgrip::study {

/// A study and its [optimize] table read into a problem whose study_at edits `doc` (shared with
/// the problem: keep the setup alive while it runs). `table_text` is the TOML holding the table
/// (the study's own text, or an optimisation file's; `table_required` for a file of its own,
/// where a missing table is an error). Throws InputError with the line of a bad entry.
struct OptimizeSetup {
  std::shared_ptr<StudyDocument> doc;
  DesignProblem problem;
};
[[nodiscard]] OptimizeSetup read_optimize_setup(const std::string& study_text, const std::string& source, const std::string& table_text,
                                                const std::string& table_source, bool table_required);

/// The optimised study: the user's text with the values (and placed sensors, into
/// [selection] best_sensors) written in place, read back with every check. When the placed
/// sensors cannot be written (the study names no best_sensors list of that length), a comment
/// says them and `warning` is set.
[[nodiscard]] std::string optimized_study_text(const OptimizeSetup& setup, const DesignResult& result, std::string* warning);

/// Sensor ids as "2, 8, 10" ("none" for none).
[[nodiscard]] std::string sensors_text(const std::vector<int>& ids);

}  // namespace flexgrip::study
