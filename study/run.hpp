#pragma once
/// @file The run of a study (`flexgrip run`, Python's `flexgrip.run`, a sweep's case): each result
/// built on first use from the ones it needs and kept, and the stage graph: which stages a
/// study's gripper allows, their order, and a store that may serve a stage instead (the command
/// line's cache). It writes nothing: the caller formats and keeps what a stage gives.

#include "blm/blm_model.hpp"
#include "study/continuum.hpp"
#include "study/stages.hpp"
#include "study/study.hpp"
#include "study/validation.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace flexgrip::study {

class HingeCache;

/// The stages in the order they run: hinges, hinges-3d, creep, blm, sensors,
/// sensors-regenerated, control, validation, figures.
[[nodiscard]] const std::vector<std::string>& run_stage_names();

/// Why `stage` cannot run for `study` (empty: it can). `dataset` is the name of the BLM the
/// sensors and control stages use ("regenerated" leaves sensors-regenerated nothing to add).
/// Throws InputError for a name that is not a stage.
[[nodiscard]] std::string stage_unavailable(const Study& study, const std::string& stage, const std::string& dataset);

/// The stages to run, in run order: `wanted` (field: how the caller names the list, e.g.
/// "--stages" or "stages"), or every stage the study allows when it is empty. Throws InputError
/// naming `field` for an unknown stage or one the study does not allow, with the reason.
[[nodiscard]] std::vector<std::string> stages_to_run(const Study& study, const std::vector<std::string>& wanted, const std::string& dataset,
                                                     const std::string& field);

struct RunOptions {
  fem::HingeProgress progress;  ///< called as each hinge of a table finishes
  /// Hinge responses shared with other runs (a sweep's cases); the hinge table then has no
  /// K(t) columns. Null: the run solves its own, with K(t).
  HingeCache* hinge_cache = nullptr;
  int grasp_samples = 200;       ///< objects of the closed-loop grasp check
  int comparison_samples = 180;  ///< objects of the BLM-against-PRBM comparison (Fig. 11)
  int reduction_samples = 50;    ///< objects of the reduction error's sample (the run's; `flexgrip reduction-error` takes 200)
};

/// The results of one study, each computed once, when first asked for, from those it needs: the
/// hinge table gives the gripper's hinge models, the mechanism the nominal grasp, that the
/// regenerated BLM, and so on. Not thread-safe: one run per thread.
class StudyRun {
 public:
  /// `dataset`: the BLM of the sensors and control stages (resolve_dataset's). Throws InputError
  /// for a study that fails validate().
  StudyRun(Study study, blm::BlmModel dataset, RunOptions options = {});
  ~StudyRun();
  StudyRun(StudyRun&&) noexcept;
  StudyRun& operator=(StudyRun&&) noexcept;

  [[nodiscard]] const Study& study() const;
  [[nodiscard]] const blm::BlmModel& dataset() const;

  [[nodiscard]] const std::vector<HingeRelaxation>& relaxations();  ///< at creep_table_times()
  [[nodiscard]] double relaxation_seconds() const;                  ///< what they cost, whoever asked first
  /// The 2-D table with the analysis the hinge models are fitted from (the study's stroke).
  [[nodiscard]] const HingeTable& hinge_table();
  /// The 3-D table: small angles only, pinned support, no axial loads (what `run` reports).
  [[nodiscard]] const HingeTable& hinge_table_3d();
  [[nodiscard]] const std::vector<reduction::HingeModel>& hinge_models();
  [[nodiscard]] const reduction::Mechanism& mechanism();  ///< with the study's friction
  [[nodiscard]] const reduction::Equilibrium& nominal();  ///< frictionless, at x̄ and ū
  [[nodiscard]] const blm::BlmModel& regenerated();       ///< linearised at the nominal grasp
  [[nodiscard]] const study::GraspCheck& grasp();         ///< closed loop on the PRBM
  [[nodiscard]] const BlmStage& blm();                    ///< all of the above and Fig. 11's comparison
  [[nodiscard]] const HoldStage& hold();
  [[nodiscard]] const CreepStage& creep();
  [[nodiscard]] const SensorStudy& sensors();  ///< on dataset()
  [[nodiscard]] const SensorStudy& sensors_regenerated();
  [[nodiscard]] const ControlCases& control();  ///< Table III on dataset()
  [[nodiscard]] const ControlCases& control_regenerated();
  [[nodiscard]] const ThesisValidation& validation();
  /// The PRBM against the 2-D whole-gripper continuum (study::reduction_error) on this run's
  /// mechanism and nominal grasp.
  [[nodiscard]] const ReductionError& reduction_error();
  /// The same against the 3-D (T10) continuum, at the nominal grasp only (contacts, sensors and
  /// hinge deflections; no BLM, no sample): the reduction-error stage adds it when the hinges-3d
  /// stage is among the run's (plan).
  [[nodiscard]] const ReductionError& reduction_error_3d();

  /// Whether a result is there without computing it: "hinges", "hinges-3d", "blm", "creep",
  /// "hold", "sensors", "sensors-regenerated", "control", "control-regenerated", "validation",
  /// "regenerated", "reduction-error", "reduction-error-3d".
  [[nodiscard]] bool has(const std::string& result) const;

  /// Takes a regenerated BLM computed elsewhere (a cache entry) instead of linearising it.
  void use_regenerated(blm::BlmModel model);

  /// Computes what `stage` gives (run_stage_names(); "figures" gives what its figures show: the
  /// nominal grasp's gripper and the sensor ranking).
  void compute(const std::string& stage);
  /// The stages this run computes (run_study says so first): with hinges-3d among them the
  /// reduction-error stage adds the 3-D continuum, served from a store or not.
  void plan(const std::vector<std::string>& stages);

  /// What limits the design, from the results there are (nothing is computed for it).
  [[nodiscard]] DesignSummary summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Where the results of a run's stages are kept between runs: the command line's cache and
/// output folder. Python and a C++ caller run without one.
class StageStore {
 public:
  virtual ~StageStore() = default;
  /// Before `stage` (the `index`-th of `count`): true when the store serves it, having put into
  /// `run` what later stages need of it; then it is not computed.
  virtual bool restore(const std::string& stage, int index, int count, StudyRun& run) = 0;
  /// After `stage` was computed: its results are in `run`.
  virtual void keep(const std::string& stage, StudyRun& run) = 0;
};

/// Runs `stages` (from stages_to_run) in order on `run`, each served by `store` when it can be.
/// A stage's error propagates as thrown (InputError, NoConvergence, …), the earlier stages'
/// results stay in `run`.
void run_study(StudyRun& run, const std::vector<std::string>& stages, StageStore* store = nullptr);

}  // namespace flexgrip::study
