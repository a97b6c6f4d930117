#pragma once
/// @file The [optimize] table of a study (or a file of its own) read into a design problem
/// (study/optimize.hpp) on the study's keyed document, and the optimised study written back in
/// place: what `flexgrip optimize` and Python's `optimize` share (docs/design.md).

#include "study/optimize.hpp"
#include "study/study_document.hpp"
#include "study/study_keys.hpp"

#include <memory>
#include <string>
#include <vector>

namespace flexgrip::study {

/// A study and its [optimize] table read into a problem whose study_at edits `doc` (shared with
/// the problem: keep the setup alive while it runs). `table_text` is the TOML holding the table
/// (the study's own text, or an optimisation file's; `table_required` for a file of its own,
/// where a missing table is an error). Throws InputError with the line of a bad entry.
struct OptimizeSetup {
  std::shared_ptr<StudyDocument> doc;               ///< the study's text (empty when read from a Study)
  std::shared_ptr<const StudyVariation> variation;  ///< the study and the variables' keys: problem.study_at
  DesignProblem problem;
};
[[nodiscard]] OptimizeSetup read_optimize_setup(const std::string& study_text, const std::string& source, const std::string& table_text,
                                                const std::string& table_source, bool table_required);

/// The same on a Study (C++ or Python) and an [optimize] table in `table_text` (an empty text: the
/// defaults); the variables' values in mm and degrees (display_value). Throws InputError for a
/// study validate() refuses.
[[nodiscard]] OptimizeSetup read_optimize_setup(const Study& study, const std::string& table_text, const std::string& table_source);

/// The optimised design as a Study: the best values set, placed sensors as its best_sensors.
[[nodiscard]] Study optimized_study(const OptimizeSetup& setup, const DesignResult& result);

/// The optimised study: the user's text with the values (and placed sensors, into
/// [selection] best_sensors) written in place, read back with every check. When the placed
/// sensors cannot be written (the study names no best_sensors list of that length), a comment
/// says them and `warning` is set.
[[nodiscard]] std::string optimized_study_text(const OptimizeSetup& setup, const DesignResult& result, std::string* warning);

/// What a design review asks of the design at hand: its pull-out force on its own (regenerated)
/// BLM and how each design value moves it and each constraint's margin, by the optimiser's exact
/// gradient through FEM → PRBM → BLM → control law (DesignEvaluator). The values are the study's
/// [optimize] variables, by default every TFCH hinge's length, height and thickness.
struct DesignSensitivities {
  std::vector<DesignVariable> variables;  ///< in their units (start: the study's value)
  double pull_out = 0.0;                  ///< N, along the study's ranking axis (0: infeasible)
  double actuator_force = 0.0;            ///< N at the optimum
  std::vector<int> sensors;
  Eigen::VectorXd gradient;                   ///< d pull-out / d value, N per the value's unit
  std::vector<DesignConstraint> constraints;  ///< each with its margin and d margin / d value
};
[[nodiscard]] DesignSensitivities design_sensitivities(const std::string& study_text, const std::string& source);

/// Sensor ids as "2, 8, 10" ("none" for none).
[[nodiscard]] std::string sensors_text(const std::vector<int>& ids);

}  // namespace flexgrip::study
