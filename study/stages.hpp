#pragma once
/// @file Each stage of a study as a function of the study (and the results it needs) returning
/// a result struct, SI throughout. `flexgrip run` composes them in memory; the command line
/// formats their results (app/), a program or a sweep uses them directly.
///
///   stage        function           result          needs
///   hinges       hinge_table        HingeTable      the study (2-D or 3-D FEM of each hinge)
///   creep        creep_stage        CreepStage      the study (relaxations, hold, one FEM creep)
///   blm          blm_stage          BlmStage        the study, optionally the 2-D hinge table
///   sensors      sensor_study       SensorStudy     a BLM and the study
///   control      control_cases      ControlCases    a BLM and the study
///   (summary)    design_summary     DesignSummary   the results above

#include "blm/control_law.hpp"
#include "blm/sensor_selection.hpp"
#include "fem/hinge_analysis.hpp"
#include "fem/hinge_viscoelastic.hpp"
#include "reduction/blm_validation.hpp"
#include "reduction/gripper_hold.hpp"
#include "study/grasp_check.hpp"
#include "study/models.hpp"
#include "study/study.hpp"

#include <optional>
#include <string>
#include <vector>

namespace flexgrip::study {

// ---------------------------------------------------------------- hinges

enum class HingeModelKind { plane, solid };

struct HingeTableOptions {
  HingeModelKind model = HingeModelKind::plane;  ///< 2-D T6 profile or 3-D T10 leaves
  LawKind law = LawKind::neo_hookean;
  std::optional<int> hinge;  ///< one hinge id; default every hinge of the study
  fem::HingeAnalysisOptions analysis = default_analysis();
  int threads = 0;  ///< hinges solved at once; 0: one per core
  /// The times of the K(t) columns, s (K0 × each hinge's relaxation, hinge_relaxations).
  std::vector<double> relaxation_times{10.0, 3600.0};

  /// The analysis the hinge models are fitted from (reduction::model_analysis): ±stroke in steps
  /// of at most 5°, axial loads ±1 N, support at the stroke's checkpoints. What `flexgrip
  /// hinges` runs with the study's gripper.hinge_stroke.
  [[nodiscard]] static fem::HingeAnalysisOptions default_analysis(double stroke = reduction::default_hinge_stroke);
};

struct HingeTable {
  HingeTableOptions options;
  std::vector<mesh::HingeGeometry> hinges;    ///< the hinges analysed, in the study's order
  std::vector<fem::HingeResponse> responses;  ///< one per hinge, same order
  std::vector<std::vector<double>> relaxed;   ///< per hinge, K(t) at options.relaxation_times, N·m/rad
  double seconds = 0.0;
  [[nodiscard]] bool converged() const;
  /// The response of hinge `id`; throws InputError when it is not in the table.
  [[nodiscard]] const fem::HingeResponse& response(int id) const;
};

/// The FEM characterisation of the study's hinges (`flexgrip hinges`). K(t) comes from
/// `relaxations` when given (the same study's hinge_relaxations), else they are computed.
/// Throws InputError for an unknown hinge id.
[[nodiscard]] HingeTable hinge_table(const Study& study, const HingeTableOptions& options, const fem::HingeProgress& progress = {},
                                     const std::vector<HingeRelaxation>* relaxations = nullptr);

/// The hinge models of the gripper from a 2-D hinge table with the default analysis (the table
/// `flexgrip run` makes): the same models as hinge_models(study), without solving again.
[[nodiscard]] std::vector<reduction::HingeModel> hinge_models(const Study& study, const HingeTable& table);

// ---------------------------------------------------------------- blm

struct BlmStageOptions {
  int samples = 180;        ///< objects of the Fig. 11 comparison
  int grasp_samples = 200;  ///< objects of the closed-loop grasp check
};

struct BlmStage {
  reduction::Mechanism mechanism;  ///< the study's gripper, with its friction
  reduction::Equilibrium nominal;  ///< frictionless nominal grasp at x̄, ū
  blm::BlmModel model;             ///< regenerated BLM
  reduction::ComparisonOptions comparison_options;
  reduction::BlmComparison comparison;  ///< Fig. 11: BLM against the frictionless PRBM
  study::GraspCheckOptions grasp_options;
  study::GraspCheck grasp;  ///< closed loop on the PRBM with the study's friction
  double seconds = 0.0;
};

/// The BLM-against-PRBM comparison (thesis Fig. 11) of `samples` objects drawn from the study's
/// prior (x̄, σ per object parameter) with f_a uniform in 60–120 % of its nominal, the study's seed.
[[nodiscard]] reduction::ComparisonOptions comparison_options(const Study& study, int samples);

/// The closed-loop grasp check of `samples` objects with the study's chosen sensors, pull-out
/// direction, control options and seed (what blm_stage and a sweep's `held` run).
[[nodiscard]] study::GraspCheckOptions grasp_check_options(const Study& study, int samples);

/// PRBM, regenerated BLM, Fig. 11 comparison and grasp check (`flexgrip blm`). The hinge models
/// come from `hinges` (a 2-D table with the default analysis) when given. The comparison runs
/// on the frictionless PRBM (the BLM's own model); the grasp check on the gripper with the
/// study's friction. Throws NoConvergence when the nominal grasp has no equilibrium.
[[nodiscard]] BlmStage blm_stage(const Study& study, const BlmStageOptions& options = {}, const HingeTable* hinges = nullptr);

// ---------------------------------------------------------------- creep

struct HoldControl {
  double time = 0.0;        ///< s after the grasp
  double relaxation = 1.0;  ///< g(t)
  blm::ControlResult control;
};

struct HoldStage {
  reduction::HoldMode mode = reduction::HoldMode::force;
  reduction::HoldResult hold;
  std::vector<HoldControl> control;  ///< the control law on the BLM of the relaxed gripper
  /// Why friction was left out (the hold is frictionless), empty when the study has none.
  std::string friction_note;
  double seconds = 0.0;
};

/// The gripper holding the nominal object over 10⁵ s and the control law after 0, 10, 60 and
/// 3600 s (`flexgrip creep hold`).
[[nodiscard]] HoldStage hold_stage(const Study& study, reduction::HoldMode mode = reduction::HoldMode::force,
                                   const reduction::Mechanism* mechanism = nullptr);

struct CreepFemOptions {
  int hinge = 1;
  fem::HeldQuantity held = fem::HeldQuantity::moment;
  double value = 5e-3;  ///< rad (angle) or N·m (moment)
  HingeModelKind model = HingeModelKind::plane;
  double until = 1e5;  ///< s
};

struct CreepFem {
  CreepFemOptions options;
  std::vector<double> times;        ///< s
  fem::HingeTimeResponse response;  ///< the viscoelastic FEM
  std::vector<double> spring;       ///< the reduced spring (IDA), same quantity as held's opposite
  double seconds = 0.0;
};

/// One hinge's viscoelastic FEM against its reduced spring (`flexgrip creep fem`). Throws
/// InputError for an unknown hinge or an angle beyond 20°, NoConvergence with the time reached.
[[nodiscard]] CreepFem creep_fem(const Study& study, const CreepFemOptions& options);

struct CreepStage {
  std::vector<HingeRelaxation> relaxations;  ///< at 10 s, 60 s, 1 h, 10⁵ s
  double relaxation_seconds = 0.0;
  HoldStage hold;
  CreepFem fem;  ///< hinge 1 under a held 5 N·mm
};

/// The times of the creep table, s.
[[nodiscard]] const std::vector<double>& creep_table_times();

/// Relaxation table, hold and hinge 1's FEM creep (the run's creep stage). The relaxations
/// (at creep_table_times()) come from `relaxations` when given, else they are computed.
[[nodiscard]] CreepStage creep_stage(const Study& study, const reduction::Mechanism* mechanism = nullptr,
                                     const std::vector<HingeRelaxation>* relaxations = nullptr);

// ---------------------------------------------------------------- sensors and control

struct SensorStudy {
  std::vector<blm::SubsetEvaluation> all;     ///< every subset up to max_subset_size, ranked
  std::vector<blm::SubsetEvaluation> greedy;  ///< greedy forward selection to greedy_size
  double seconds = 0.0;

  /// The evaluation of the subset `ids` (in any order) among `all`; null when it is not there.
  [[nodiscard]] const blm::SubsetEvaluation* find(std::vector<int> ids) const;
};

/// The study's prior updated by the sensors `ids` of `model` (the Kalman step), at `readings`
/// (sensor id, SI value; a sensor not read at its nominal value). With no readings only the
/// covariance is meant: what the control law takes.
[[nodiscard]] blm::Posterior posterior(const blm::BlmModel& model, const Study& study, const std::vector<int>& ids,
                                       const std::vector<std::pair<int, double>>& readings = {});

/// The thesis's own sensor combinations (Table VIII), those whose sensors the study has.
[[nodiscard]] std::vector<std::vector<int>> thesis_table_viii_sets(const Study& study);

/// Every sensor subset of the study on `model`, ranked, and the greedy selection.
[[nodiscard]] SensorStudy sensor_study(const blm::BlmModel& model, const Study& study);

/// The study's best_sensors, else the best-ranked subset of max_subset_size from `all` (or
/// ranked here, without Monte Carlo, when `all` is null).
[[nodiscard]] std::vector<int> best_sensor_set(const blm::BlmModel& model, const Study& study,
                                               const std::vector<blm::SubsetEvaluation>* all = nullptr);

struct ControlCases {
  std::vector<int> sensors;  ///< case 3's
  blm::ControlCases cases;
};

/// Thesis Table III's three cases on `model`.
[[nodiscard]] ControlCases control_cases(const blm::BlmModel& model, const Study& study, const std::vector<int>& sensors);

// ---------------------------------------------------------------- the design at a glance

struct HingeSummary {
  int id = 0;
  double stiffness = 0.0;    ///< K0, N·m/rad
  double stroke = 0.0;       ///< θ_max of the table, rad
  double strain = 0.0;       ///< the design strain over the stroke (fem::HingeCurvePoint::design_strain: the leaves' root strain in 2-D)
  double peak_strain = 0.0;  ///< the elements' largest principal strain over the stroke (at sharp roots it grows with the mesh)
  double allowable_strain = 0.0;
  double strain_margin = 0.0;  ///< 1 − strain/allowable (negative: over the limit)
};

struct DesignSummary {
  std::vector<HingeSummary> hinges;  ///< from the 2-D table
  std::optional<int> least_margin_hinge;
  std::optional<study::GraspCheck> grasp;
  std::vector<int> sensors;
  std::optional<blm::ControlResult> pull_out;  ///< vertical, on the matrices the control stage used
  double acceleration = 0.0;                   ///< m/s² of the pull-out (thesis eq. 15, k once)
  std::optional<double> creep_loss;            ///< 1 − f_e,y(hold end)/f_e,y(0) of the hold's control
  double hold_time = 0.0;                      ///< s of that loss
};

/// A hinge of the gripper as it works: its rotations and the strain its FEM gives there.
struct HingeInUse {
  std::string name;              ///< the mechanism's hinge
  int design = 0;                ///< its [[hinges]] (or [[springs]]) id
  double nominal = 0.0;          ///< θ − neutral at the nominal grasp, rad
  double largest = 0.0;          ///< the largest |θ − neutral| in the grasp check, rad
  std::optional<double> strain;  ///< the design strain at `largest` on its FEM curve (TFCH hinges of the table)
  double allowable_strain = 0.0;
  [[nodiscard]] std::optional<double> margin() const;  ///< 1 − strain/allowable, when there is a strain
};

/// The hinges of `blm`'s mechanism at its nominal grasp and over its grasp check, each with the
/// design strain its 2-D FEM curve (in `hinges`) gives at the largest rotation: the strain margin
/// in use, beside the table's over the whole stroke.
[[nodiscard]] std::vector<HingeInUse> hinges_in_use(const BlmStage& blm, const HingeTable* hinges);

/// Each hinge's stiffness and design strain against the allowable over the table's stroke.
[[nodiscard]] std::vector<HingeSummary> hinge_summaries(const HingeTable& hinges);

/// The hinge with the least strain margin, when there are any.
[[nodiscard]] std::optional<int> least_margin_hinge(const std::vector<HingeSummary>& hinges);

/// What limits the design, from the results a run has (each may be absent).
[[nodiscard]] DesignSummary design_summary(const Study& study, const HingeTable* hinges, const BlmStage* blm,
                                           const blm::BlmModel* control_model, const HoldStage* hold);

}  // namespace flexgrip::study
