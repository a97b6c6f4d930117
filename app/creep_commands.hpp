#pragma once
/// @file `flexgrip creep` (per-hinge relaxation table), `creep fit` (a Prony series from
/// measured relaxation or creep data), `creep hold` (the gripper holding the object) and
/// `creep fem` (one hinge's viscoelastic FEM against its reduced spring), docs/creep.md.

#include "app/commands.hpp"
#include "reduction/viscoelastic_hinge.hpp"

#include <string>

namespace flexgrip::app {

struct CreepArgs {
  std::string action;      ///< "" (table), "fit", "hold" or "fem"
  std::string mode = "force";  ///< hold: force (actuator force held) or position (slider held)
  std::string relaxation;  ///< fit: CSV of time [s], relaxation modulus [Pa] (or any unit)
  std::string creep;       ///< fit: CSV of time [s], creep compliance (any unit)
  int per_decade = 1;      ///< fit: relaxation times per decade
  int hinge = 1;           ///< fem: which hinge
  std::string angle;       ///< fem: held rotation ("5deg"): relaxation
  std::string moment;      ///< fem: held moment ("10 N*mm"): creep
  std::string model = "2d";  ///< fem: 2d or 3d
  std::string until = "1e5 s";  ///< fem: last time
};

[[nodiscard]] ExitCode run_creep(Context& ctx, const CreepArgs& args);

/// Per hinge: the viscoelastic spring fitted to its 2-D FEM relaxation, and its stiffness at
/// t = 0⁺ (first entry) and at `times` (IDA on the spring).
struct HingeRelaxation {
  int id = 0;
  std::vector<double> times, stiffness;  ///< s, N·m/rad
  reduction::ViscoelasticSpring spring;
};
[[nodiscard]] std::vector<HingeRelaxation> hinge_relaxations(const Study& study, const std::vector<double>& times);

}  // namespace flexgrip::app
