#pragma once
/// @file The thesis gripper against the thesis's experiments, without fitting (docs/validation.md):
/// the actuator force at which the palm closes on the nominal object and the two variations
/// (section III-D), the control-law experiments of Table IV, and the pull-out gap of Fig. 15.

#include "study/solves.hpp"
#include "study/study.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace flexgrip::study {

/// The thesis's three test objects (Appendix C): "nominal", "variation 1", "variation 2".
struct TestObject {
  std::string name;
  blm::ParamVector x;
};
[[nodiscard]] std::vector<TestObject> thesis_test_objects();

struct PalmOnset {
  std::string object;
  /// f_a at which the palm closes, N, the gripper closing on the object placed in the open gripper:
  /// the scan's last open → closed transition (bisected to 0.01 N); 0 when closed throughout the
  /// scan, −1 when never closed, −2 when the PRBM fails on the way
  double actuator = -1.0;
  /// The palm is closed at the scan's start: the object placed into it, pressed by the object
  /// support spring alone (no onset), with this palm force, N; it may open and close again later.
  bool closed_at_start = false;
  double preload = 0.0;
  double scan_from = 0.5, scan_to = 60.0;
  double thesis = 0.0;  ///< section III-D's simulation, N
};

/// One Table IV experiment: the control law (sensors 2, 8, 10, vertical pull-out) on the BLM,
/// given the object's noiseless readings at the nominal inputs; then the PRBM under its inputs.
struct ControlExperiment {
  std::string object;
  bool feasible = false, converged = false;
  double external_force = 0.0, actuator_force = 0.0;  ///< the control law's f_e,y and f_a, N
  double f1 = 0.0, f2 = 0.0, f5 = 0.0;                ///< the PRBM's left proximal, left distal and palm forces, N
  /// Table IV: measured on the test set-up, and the thesis's simulation (in braces there)
  double measured_fe = 0.0, measured_fa = 0.0, measured_f1 = 0.0, measured_f2 = 0.0, measured_f5 = 0.0;
  double thesis_fe = 0.0, thesis_fa = 0.0, thesis_f1 = 0.0, thesis_f2 = 0.0, thesis_f5 = 0.0;
};

struct ThesisValidation {
  std::vector<PalmOnset> onsets;
  std::vector<ControlExperiment> experiments;
  PullOutCurve pull_out;          ///< with μ fitted to Fig. 15's 2 N gap at f_a = 20 N
  std::string pull_out_problem;   ///< why there is no curve (no μ gives the gap, no equilibrium), else empty
  double gap_at_20 = 2.0;         ///< N, Fig. 15
  double thesis_gap_at_47 = 8.0;  ///< N, Fig. 15
  std::string blm_source;         ///< "regenerated from the study's PRBM"
};

/// Thesis Fig. 15's gap between measured and simulated pull-out, linear from 2 N at 20 N to 8 N at 47 N.
[[nodiscard]] double thesis_pull_out_gap(double actuator);

/// Thesis Table IV's three experiments on the study's gripper: the control law on the BLM
/// regenerated from `frictionless` (the study's mechanism without friction) at its nominal grasp,
/// sensors 2, 8, 10, then the PRBM under the inputs it chose; with the measured and simulated
/// values of the table. Throws InputError for a gripper without the thesis's contacts or object.
[[nodiscard]] std::vector<ControlExperiment> thesis_control_experiments(const Study& study, const reduction::Mechanism& frictionless);

/// The validation of the study's gripper (the thesis's reconstruction or a [mechanism] with
/// contacts named as the thesis's: left proximal, left distal, palm). Throws InputError for a
/// gripper without those contacts or with another object size.
[[nodiscard]] ThesisValidation validate_thesis(const Study& study);

}  // namespace flexgrip::study
