#pragma once
/// @file `flexgrip creep` (per-hinge relaxation table) and `flexgrip creep fit` (a Prony series
/// from measured relaxation data), docs/creep.md.

#include "app/commands.hpp"

#include <string>

namespace flexgrip::app {

struct CreepArgs {
  std::string action;      ///< "" (table), "fit" or "hold"
  std::string mode = "force";  ///< hold: force (actuator force held) or position (slider held)
  std::string relaxation;  ///< fit: CSV of time [s], relaxation modulus [Pa] (or any unit)
  int per_decade = 1;      ///< fit: relaxation times per decade
};

[[nodiscard]] ExitCode run_creep(Context& ctx, const CreepArgs& args);

/// Per hinge: small-angle stiffness from the 2-D FEM (at t = 0, first entry) and its relaxation
/// at `times` (IDA).
struct HingeRelaxation {
  int id = 0;
  std::vector<double> times, stiffness;  ///< s, N·m/rad
};
[[nodiscard]] std::vector<HingeRelaxation> hinge_relaxations(const Study& study, const std::vector<double>& times);

}  // namespace flexgrip::app
