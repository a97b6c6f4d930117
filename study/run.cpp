#include "study/run.hpp"

#include "errors/errors.hpp"
#include "study/models.hpp"
#include "study/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <functional>

namespace flexgrip::study {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool has_tfch(const Study& s) { return !s.hinges.empty(); }

/// The thesis's experiments need its contacts, its object and Table IV's sensors.
bool thesis_layout(const Study& s) {
  if (s.x_bar.size() != 12) return false;
  for (const int id : {2, 8, 10})
    if (std::none_of(s.sensors.begin(), s.sensors.end(), [&](const auto& c) { return c.id == id; })) return false;
  if (!s.mechanism) return true;
  int found = 0;
  for (const auto& c : s.mechanism->contacts) found += c.name == "palm" || c.name == "left proximal" || c.name == "left distal";
  return found == 3;
}

std::string stage_list() {
  std::string all;
  for (const auto& n : run_stage_names()) all += (all.empty() ? "" : ", ") + n;
  return all;
}

}  // namespace

const std::vector<std::string>& run_stage_names() {
  static const std::vector<std::string> names{"hinges",  "hinges-3d",           "creep",   "blm",        "reduction-error",
                                              "sensors", "sensors-regenerated", "control", "validation", "figures"};
  return names;
}

std::string stage_unavailable(const Study& s, const std::string& n, const std::string& dataset) {
  if (std::find(run_stage_names().begin(), run_stage_names().end(), n) == run_stage_names().end())
    throw InputError("stage", "\"" + n + "\"", "expected one of " + stage_list());
  if ((n == "hinges" || n == "hinges-3d") && !has_tfch(s)) return "the study has no TFCH [[hinges]] to analyse";
  if (n == "creep" && (!s.springs.empty() || std::none_of(s.hinges.begin(), s.hinges.end(), [](const auto& h) { return h.id == 1; })))
    return "the creep stage needs every hinge to be a TFCH with a viscoelastic FEM, hinge 1 among them ([[springs]] have none)";
  if (n == "reduction-error" && !has_tfch(s))
    return "the study has no TFCH [[hinges]]: the continuum meshes each one ([[springs]] stay springs)";
  if (n == "reduction-error" && s.gripper.hinge_model == "table")
    return "gripper.hinge_model = \"table\": the reduction error compares the PRBM's FEM hinge models with the hinges' own FEM";
  if (n == "sensors-regenerated" && dataset == "regenerated") return "the study's own dataset is the regenerated BLM (see sensors)";
  if (n == "validation" && !thesis_layout(s))
    return "the validation compares with the thesis's experiments: it needs contacts named left proximal, left distal and palm, "
           "the thesis's 12 object parameters and sensors 2, 8 and 10 (Table IV's)";
  return "";
}

std::vector<std::string> stages_to_run(const Study& s, const std::vector<std::string>& wanted, const std::string& dataset,
                                       const std::string& field) {
  for (const auto& n : wanted)  // names first, as listed
    if (std::find(run_stage_names().begin(), run_stage_names().end(), n) == run_stage_names().end())
      throw InputError(field, "\"" + n + "\"", "expected a comma-separated list of " + stage_list());
  std::vector<std::string> out;
  for (const auto& n : run_stage_names()) {
    const bool asked = std::find(wanted.begin(), wanted.end(), n) != wanted.end();
    const std::string why = stage_unavailable(s, n, dataset);
    if (asked && !why.empty()) throw InputError(field, "\"" + n + "\"", why);
    if ((wanted.empty() || asked) && why.empty()) out.push_back(n);
  }
  return out;
}

struct StudyRun::Impl {
  Study study;
  blm::BlmModel dataset;
  RunOptions options;
  std::optional<std::vector<HingeRelaxation>> relaxations;
  double relaxation_seconds = 0.0;
  std::optional<HingeTable> hinges, hinges_3d;
  std::optional<std::vector<reduction::HingeModel>> models;
  std::optional<reduction::Mechanism> mechanism, frictionless;
  std::optional<reduction::Equilibrium> nominal;
  std::optional<blm::BlmModel> regenerated;
  std::optional<study::GraspCheckOptions> grasp_options;
  std::optional<study::GraspCheck> grasp;
  std::optional<BlmStage> blm;
  std::optional<HoldStage> hold;
  std::optional<CreepStage> creep;
  std::optional<SensorStudy> sensors, sensors_regenerated;
  std::optional<ControlCases> control, control_regenerated;
  std::optional<ThesisValidation> validation;
  std::optional<ReductionError> reduction_error, reduction_error_3d;
  bool with_3d = false;  // hinges-3d among the planned stages
};

StudyRun::StudyRun(Study study, blm::BlmModel dataset, RunOptions options) : impl_(std::make_unique<Impl>()) {
  validate(study);
  if (options.grasp_samples < 1 || options.grasp_samples > 100000)
    throw InputError("grasp samples", std::to_string(options.grasp_samples), "expected 1..100000 objects");
  if (options.reduction_samples < 0 || options.reduction_samples > 100000)
    throw InputError("reduction samples", std::to_string(options.reduction_samples), "expected 0..100000 objects");
  if (options.comparison_samples < 1 || options.comparison_samples > 100000)
    throw InputError("samples", std::to_string(options.comparison_samples), "expected 1..100000 objects");
  impl_->study = std::move(study);
  impl_->dataset = std::move(dataset);
  impl_->options = std::move(options);
}

StudyRun::~StudyRun() = default;
StudyRun::StudyRun(StudyRun&&) noexcept = default;
StudyRun& StudyRun::operator=(StudyRun&&) noexcept = default;

const Study& StudyRun::study() const { return impl_->study; }
const blm::BlmModel& StudyRun::dataset() const { return impl_->dataset; }

const std::vector<HingeRelaxation>& StudyRun::relaxations() {
  if (!impl_->relaxations) {
    const auto t0 = std::chrono::steady_clock::now();
    impl_->relaxations = hinge_relaxations(impl_->study, creep_table_times());
    impl_->relaxation_seconds = seconds_since(t0);
  }
  return *impl_->relaxations;
}

double StudyRun::relaxation_seconds() const { return impl_->relaxation_seconds; }

const HingeTable& StudyRun::hinge_table() {
  if (impl_->hinges) return *impl_->hinges;
  const Study& s = impl_->study;
  if (impl_->options.hinge_cache) {  // each hinge from the shared responses, no K(t)
    impl_->hinges = impl_->options.hinge_cache->table(s);
  } else {
    HingeTableOptions o;
    o.analysis = HingeTableOptions::default_analysis(s.gripper.hinge_stroke);  // the models' stroke
    impl_->hinges = study::hinge_table(s, o, impl_->options.progress, &relaxations());
  }
  return *impl_->hinges;
}

const HingeTable& StudyRun::hinge_table_3d() {
  if (!impl_->hinges_3d) {
    HingeTableOptions o;
    o.analysis = HingeTableOptions::default_analysis(impl_->study.gripper.hinge_stroke);
    o.model = HingeModelKind::solid;
    o.analysis.axial_loads = {};
    o.analysis.support_angles = {0.0};
    impl_->hinges_3d = study::hinge_table(impl_->study, o, impl_->options.progress, &relaxations());
  }
  return *impl_->hinges_3d;
}

const std::vector<reduction::HingeModel>& StudyRun::hinge_models() {
  if (!impl_->models) {
    const Study& s = impl_->study;
    // the TFCH hinges' models from the table (solved once for both); springs and Table VI alone
    if (has_tfch(s) && s.gripper.hinge_model != "table") {
      impl_->models = study::hinge_models(s, hinge_table());
    } else {
      impl_->models = study::hinge_models(s);
    }
  }
  return *impl_->models;
}

const reduction::Mechanism& StudyRun::mechanism() {
  if (!impl_->mechanism) impl_->mechanism = gripper_mechanism(impl_->study, hinge_models());
  return *impl_->mechanism;
}

const reduction::Equilibrium& StudyRun::nominal() {
  if (!impl_->nominal) {
    if (!impl_->frictionless) impl_->frictionless = frictionless(mechanism());
    impl_->nominal = nominal_grasp(impl_->study, *impl_->frictionless);
  }
  return *impl_->nominal;
}

const blm::BlmModel& StudyRun::regenerated() {
  if (!impl_->regenerated) {
    const auto& n = nominal();
    impl_->regenerated = linearise_nominal(impl_->study, *impl_->frictionless, n);
  }
  return *impl_->regenerated;
}

void StudyRun::use_regenerated(blm::BlmModel model) { impl_->regenerated = std::move(model); }

const study::GraspCheck& StudyRun::grasp() {
  if (!impl_->grasp) {
    const Study& s = impl_->study;
    impl_->grasp_options = grasp_check_options(s, impl_->options.grasp_samples);
    impl_->grasp = study::check_grasps(mechanism(), regenerated(), nominal(), s.prior(), s.sensors, *impl_->grasp_options);
  }
  return *impl_->grasp;
}

const BlmStage& StudyRun::blm() {
  if (impl_->blm) return *impl_->blm;
  const Study& s = impl_->study;
  const auto t0 = std::chrono::steady_clock::now();
  BlmStage b;
  b.mechanism = mechanism();
  b.nominal = nominal();
  b.model = regenerated();
  b.comparison_options = comparison_options(s, impl_->options.comparison_samples);
  b.comparison = reduction::compare_blm_with_prbm(*impl_->frictionless, b.model, b.nominal, b.comparison_options);
  b.grasp = grasp();
  b.grasp_options = *impl_->grasp_options;
  b.seconds = seconds_since(t0);
  impl_->blm = std::move(b);
  return *impl_->blm;
}

const HoldStage& StudyRun::hold() {
  if (!impl_->hold) impl_->hold = hold_stage(impl_->study, reduction::HoldMode::force, &mechanism());
  return *impl_->hold;
}

const CreepStage& StudyRun::creep() {
  if (!impl_->creep) {
    CreepStage c;
    c.relaxations = relaxations();
    c.relaxation_seconds = relaxation_seconds();
    c.hold = hold();
    c.fem = creep_fem(impl_->study, CreepFemOptions{});  // hinge 1 under a held moment of 5 N·mm
    impl_->creep = std::move(c);
  }
  return *impl_->creep;
}

const SensorStudy& StudyRun::sensors() {
  if (!impl_->sensors) impl_->sensors = sensor_study(impl_->dataset, impl_->study);
  return *impl_->sensors;
}

const SensorStudy& StudyRun::sensors_regenerated() {
  if (!impl_->sensors_regenerated) impl_->sensors_regenerated = sensor_study(regenerated(), impl_->study);
  return *impl_->sensors_regenerated;
}

const ControlCases& StudyRun::control() {
  if (!impl_->control) impl_->control = control_cases(impl_->dataset, impl_->study, best_sensor_set(impl_->dataset, impl_->study));
  return *impl_->control;
}

const ControlCases& StudyRun::control_regenerated() {
  if (!impl_->control_regenerated) {
    const auto& m = regenerated();
    impl_->control_regenerated = control_cases(m, impl_->study, best_sensor_set(m, impl_->study));
  }
  return *impl_->control_regenerated;
}

const ThesisValidation& StudyRun::validation() {
  if (!impl_->validation) impl_->validation = validate_thesis(impl_->study);
  return *impl_->validation;
}

const ReductionError& StudyRun::reduction_error() {
  if (!impl_->reduction_error) {
    const auto& n = nominal();
    ReductionErrorOptions o;
    o.samples = impl_->options.reduction_samples;
    impl_->reduction_error = study::reduction_error(impl_->study, o, &*impl_->frictionless, &n);
  }
  return *impl_->reduction_error;
}

const ReductionError& StudyRun::reduction_error_3d() {
  if (!impl_->reduction_error_3d) {
    const auto& n = nominal();
    ReductionErrorOptions o;
    o.model = HingeModelKind::solid;
    o.samples = 0;
    o.blm = false;
    impl_->reduction_error_3d = study::reduction_error(impl_->study, o, &*impl_->frictionless, &n);
  }
  return *impl_->reduction_error_3d;
}

bool StudyRun::has(const std::string& r) const {
  const Impl& i = *impl_;
  if (r == "hinges") return i.hinges.has_value();
  if (r == "hinges-3d") return i.hinges_3d.has_value();
  if (r == "blm") return i.blm.has_value();
  if (r == "creep") return i.creep.has_value();
  if (r == "hold") return i.hold.has_value();
  if (r == "sensors") return i.sensors.has_value();
  if (r == "sensors-regenerated") return i.sensors_regenerated.has_value();
  if (r == "control") return i.control.has_value();
  if (r == "control-regenerated") return i.control_regenerated.has_value();
  if (r == "validation") return i.validation.has_value();
  if (r == "regenerated") return i.regenerated.has_value();
  if (r == "reduction-error") return i.reduction_error.has_value();
  if (r == "reduction-error-3d") return i.reduction_error_3d.has_value();
  throw InputError("result", "\"" + r + "\"", "expected a result StudyRun::has knows (study/run.hpp)");
}

void StudyRun::compute(const std::string& stage) {
  if (stage == "hinges")
    (void)hinge_table();
  else if (stage == "hinges-3d")
    (void)hinge_table_3d();
  else if (stage == "creep")
    (void)creep();
  else if (stage == "blm")
    (void)blm();
  else if (stage == "sensors")
    (void)sensors();
  else if (stage == "sensors-regenerated")
    (void)sensors_regenerated();
  else if (stage == "control") {
    (void)control();
    if (impl_->dataset.name != "regenerated") (void)control_regenerated();
  } else if (stage == "validation")
    (void)validation();
  else if (stage == "reduction-error") {
    (void)reduction_error();
    if (impl_->with_3d) (void)reduction_error_3d();  // 3-D when the 3-D stage runs
  } else if (stage == "figures") {
    (void)blm();
    (void)sensors();
  } else
    throw InputError("stage", "\"" + stage + "\"", "expected one of " + stage_list());
}

DesignSummary StudyRun::summary() const {
  const Impl& i = *impl_;
  const bool controlled = i.control || i.sensors;  // the pull-out on the matrices the control stage used
  return design_summary(i.study, i.hinges ? &*i.hinges : nullptr, i.blm ? &*i.blm : nullptr, controlled ? &i.dataset : nullptr,
                        i.hold ? &*i.hold : nullptr);
}

void StudyRun::plan(const std::vector<std::string>& stages) {
  impl_->with_3d = std::find(stages.begin(), stages.end(), "hinges-3d") != stages.end();
}

void run_study(StudyRun& run, const std::vector<std::string>& stages, StageStore* store) {
  run.plan(stages);
  const int count = static_cast<int>(stages.size());
  for (int k = 0; k < count; ++k) {
    const std::string& stage = stages[static_cast<std::size_t>(k)];
    if (store && store->restore(stage, k + 1, count, run)) continue;
    run.compute(stage);
    if (store) store->keep(stage, run);
  }
}

}  // namespace flexgrip::study
