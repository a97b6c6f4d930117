#pragma once
/// @file `flexgrip calibrate`: the study's [calibrate] table (free values, bounds, priors, data)
/// read, the fit run (study/calibration.hpp) and its report and calibrated study written.

#include "app/commands.hpp"

#include <optional>
#include <string>

namespace flexgrip::app {

struct CalibrateArgs {
  std::string study_out;  ///< calibrated study file; empty: <study stem>.calibrated.toml here
  std::optional<int> max_iterations;
};

[[nodiscard]] ExitCode run_calibrate(Context& ctx, const CalibrateArgs& a);

}  // namespace flexgrip::app
