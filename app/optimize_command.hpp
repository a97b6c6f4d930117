#pragma once
/// @file `flexgrip optimize`: the [optimize] table read (study/optimize_file.hpp), the design
/// optimised (study/optimize.hpp), and its report and optimised study written.

#include "app/commands.hpp"
#include "study/optimize.hpp"
#include "study/optimize_file.hpp"
#include "study/study_document.hpp"

#include <memory>
#include <optional>
#include <string>

namespace flexgrip::app {

using study::optimized_study_text;
using study::OptimizeSetup;
using study::read_optimize_setup;
using study::sensors_text;

struct OptimizeArgs {
  std::string optimize_file;  ///< TOML with the [optimize] table; empty: the study's own
  std::string study_out;      ///< optimised study file; empty: <study stem>.optimized.toml here
  std::optional<int> max_evaluations;
};

[[nodiscard]] ExitCode run_optimize(Context& ctx, const OptimizeArgs& a);

}  // namespace flexgrip::app
