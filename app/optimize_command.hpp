#pragma once
/// @file `flexgrip optimize`: the [optimize] table read (study values to move with their bounds,
/// the objective, the constraints), the design optimised (study/optimize.hpp), and its report and
/// optimised study written.

#include "app/commands.hpp"

#include <optional>
#include <string>

namespace flexgrip::app {

struct OptimizeArgs {
  std::string optimize_file;  ///< TOML with the [optimize] table; empty: the study's own
  std::string study_out;      ///< optimised study file; empty: <study stem>.optimized.toml here
  std::optional<int> max_evaluations;
};

[[nodiscard]] ExitCode run_optimize(Context& ctx, const OptimizeArgs& a);

}  // namespace flexgrip::app
