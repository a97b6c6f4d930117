#pragma once
/// @file `flexgrip optimize`: the [optimize] table read (study values to move with their bounds,
/// the objective, the constraints), the design optimised (study/optimize.hpp), and its report and
/// optimised study written.

#include "app/commands.hpp"
#include "app/study_document.hpp"
#include "study/optimize.hpp"

#include <memory>
#include <optional>
#include <string>

namespace flexgrip::app {

/// A study and its [optimize] table read into a problem whose study_at edits `doc` (shared with
/// the problem: keep the setup alive while it runs). `table_text` is the TOML holding the table
/// (the study's own text, or an optimisation file's; `table_required` for a file of its own,
/// where a missing table is an error). Throws InputError with the line of a bad entry.
struct OptimizeSetup {
  std::shared_ptr<StudyDocument> doc;
  study::DesignProblem problem;
};
[[nodiscard]] OptimizeSetup read_optimize_setup(const std::string& study_text, const std::string& source, const std::string& table_text,
                                                const std::string& table_source, bool table_required);

/// The optimised study: the user's text with the values (and placed sensors, into
/// [selection] best_sensors) written in place, read back with every check. When the placed
/// sensors cannot be written (the study names no best_sensors list of that length), a comment
/// says them and `warning` is set.
[[nodiscard]] std::string optimized_study_text(const OptimizeSetup& setup, const study::DesignResult& result, std::string* warning);

struct OptimizeArgs {
  std::string optimize_file;  ///< TOML with the [optimize] table; empty: the study's own
  std::string study_out;      ///< optimised study file; empty: <study stem>.optimized.toml here
  std::optional<int> max_evaluations;
};

[[nodiscard]] ExitCode run_optimize(Context& ctx, const OptimizeArgs& a);

}  // namespace flexgrip::app
