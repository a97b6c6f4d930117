#pragma once
/// @file The [calibrate] table of a study read into a calibration problem (study/calibration.hpp)
/// on the study's keyed document: its free values, and its data — dataset matrices, CSV curves of
/// contact forces and readings, CSV pull-out forces — read from files beside the study; and the
/// calibrated study written back in place (`flexgrip calibrate`, docs/validation.md).

#include "study/calibration.hpp"
#include "study/study_document.hpp"

#include <memory>
#include <string>
#include <vector>

namespace flexgrip::study {

struct CalibrationSetup {
  std::shared_ptr<StudyDocument> doc;  ///< the study being fitted: problem.study_at edits it
  CalibrationProblem problem;
  std::vector<DocumentValue> values;  ///< the free values as the file writes them
  std::vector<std::string> data_files;
};

/// `study` (read from `toml_text`, named `source` in errors) and its [calibrate] table. Data
/// files are found beside `study_path` (the current folder for the embedded default). Throws
/// InputError naming calibrate.KEY with file:line, or the data file and its line.
[[nodiscard]] CalibrationSetup read_calibration_setup(const Study& study, const std::string& toml_text, const std::string& source,
                                                      const std::string& study_path);

/// The calibrated study: the user's text with the fitted values written in place, read back
/// with every check of a study (a value that does not read back as fitted is a logic error).
[[nodiscard]] std::string calibrated_study_text(const CalibrationSetup& setup, const CalibrationResult& result);

}  // namespace flexgrip::study
