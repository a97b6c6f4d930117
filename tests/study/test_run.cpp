// The run of a study as a library function (study/run.hpp), the sweep's case and the calibration's
// fit driven without the command line: each against the stage functions it composes.
#include "errors/errors.hpp"
#include "fem/hinge_analysis.hpp"
#include "study/calibration.hpp"
#include "study/continuum.hpp"
#include "study/dataset_file.hpp"
#include "study/models.hpp"
#include "study/run.hpp"
#include "study/solves.hpp"
#include "study/stages.hpp"
#include "study/study_file.hpp"
#include "study/sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace flexgrip;

namespace {

study::Study thesis() { return study::parse_study(study::default_study_text(), "<default>"); }

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

/// A store that serves the stages in `served` (the blm stage with `model` as its regenerated BLM)
/// and records what it was asked.
struct RecordingStore final : study::StageStore {
  std::vector<std::string> served, restored, kept;
  blm::BlmModel model;
  bool restore(const std::string& stage, int index, int count, study::StudyRun& run) override {
    restored.push_back(stage + " " + std::to_string(index) + "/" + std::to_string(count));
    if (std::find(served.begin(), served.end(), stage) == served.end()) return false;
    if (stage == "blm") run.use_regenerated(model);
    return true;
  }
  void keep(const std::string& stage, study::StudyRun& run) override {
    EXPECT_TRUE(run.has(stage)) << stage;
    kept.push_back(stage);
  }
};

}  // namespace

TEST(StudyRun, TheStagesGiveExactlyWhatTheStageFunctionsGive) {
  // the run composes hinges → creep → blm on one hinge table: the gripper's models, the hold's
  // mechanism and the BLM are the ones the stage functions give, bit for bit
  const auto s = thesis();
  study::StudyRun run(s, study::load_dataset("thesis"));
  study::run_study(run, study::stages_to_run(s, {"blm", "creep", "hinges"}, "thesis", "stages"));
  ASSERT_TRUE(run.has("hinges") && run.has("creep") && run.has("blm"));
  EXPECT_FALSE(run.has("sensors") || run.has("control") || run.has("hinges-3d"));

  study::HingeTableOptions o;
  o.analysis = study::HingeTableOptions::default_analysis(s.gripper.hinge_stroke);
  const auto table = study::hinge_table(s, o);
  const auto b = study::blm_stage(s, {}, &table);
  const auto c = study::creep_stage(s, &b.mechanism);
  for (std::size_t i = 0; i < table.responses.size(); ++i)
    EXPECT_EQ(run.hinge_table().responses[i].small_angle_stiffness, table.responses[i].small_angle_stiffness);
  EXPECT_EQ(run.blm().model.f_bar, b.model.f_bar);
  EXPECT_EQ(run.blm().model.J_f, b.model.J_f);
  EXPECT_EQ(run.blm().model.H_f, b.model.H_f);
  EXPECT_EQ(run.blm().comparison.errors[4].max_bilinear, b.comparison.errors[4].max_bilinear);
  EXPECT_EQ(run.blm().grasp.held, b.grasp.held);
  EXPECT_EQ(run.blm().grasp.margins, b.grasp.margins);
  ASSERT_EQ(run.creep().hold.control.size(), c.hold.control.size());
  for (std::size_t k = 0; k < c.hold.control.size(); ++k)
    EXPECT_EQ(run.creep().hold.control[k].control.external_force, c.hold.control[k].control.external_force);
  EXPECT_EQ(run.creep().fem.response.moments, c.fem.response.moments);
  // the summary from what ran: the table's hinges and the grasp check
  const auto d = run.summary();
  EXPECT_EQ(d.hinges.size(), 7u);
  ASSERT_TRUE(d.grasp.has_value());
  EXPECT_EQ(d.grasp->held, b.grasp.held);
  EXPECT_FALSE(d.pull_out.has_value());  // no sensors or control stage ran
}

TEST(StudyRun, AStoreServesStagesInRunOrderAndWhatItRestoresFeedsTheLaterOnes) {
  auto s = thesis();
  s.gripper.hinge_model = "table";  // Table VI springs: no FEM needed for the gripper
  s.monte_carlo_samples = 0;
  RecordingStore store;
  store.served = {"blm"};
  store.model = study::load_dataset("thesis");  // served as the regenerated BLM
  study::StudyRun run(s, study::load_dataset("thesis"));
  study::run_study(run, study::stages_to_run(s, {"sensors-regenerated", "blm"}, "thesis", "stages"), &store);
  EXPECT_EQ(store.restored, (std::vector<std::string>{"blm 1/2", "sensors-regenerated 2/2"}));
  EXPECT_EQ(store.kept, (std::vector<std::string>{"sensors-regenerated"}));
  EXPECT_FALSE(run.has("blm"));  // served, not computed
  // the sensors stage on the regenerated matrices ran on what the store gave
  const auto direct = study::sensor_study(store.model, s);
  ASSERT_EQ(run.sensors_regenerated().all.size(), direct.all.size());
  for (std::size_t k = 0; k < direct.all.size(); ++k) {
    EXPECT_EQ(run.sensors_regenerated().all[k].sensors, direct.all[k].sensors);
    EXPECT_EQ(run.sensors_regenerated().all[k].control_y.external_force, direct.all[k].control_y.external_force);
  }
}

TEST(StudyRun, StagesAStudyDoesNotAllowAreRefusedWithTheReasonAndUnknownOnesWithTheList) {
  const auto s = thesis();
  EXPECT_EQ(input_error([&] {
              (void)study::stages_to_run(s, {"hinges", "hinge"}, "thesis", "stages");
            }),
            "stages: \"hinge\" is not valid; expected a comma-separated list of hinges, hinges-3d, creep, blm, reduction-error, "
            "sensors, sensors-regenerated, control, validation, figures");
  EXPECT_EQ(input_error([&] { (void)study::stages_to_run(s, {"sensors-regenerated"}, "regenerated", "stages"); }),
            "stages: \"sensors-regenerated\" is not valid; the study's own dataset is the regenerated BLM (see sensors)");
  auto no_table_iv = s;
  no_table_iv.sensors.erase(no_table_iv.sensors.begin() + 1);  // sensor 2
  EXPECT_EQ(study::stage_unavailable(no_table_iv, "validation", "thesis").substr(0, 55),
            "the validation compares with the thesis's experiments: ");
  // nothing asked: every stage the study allows, in run order
  EXPECT_EQ(study::stages_to_run(no_table_iv, {}, "regenerated", "stages"),
            (std::vector<std::string>{"hinges", "hinges-3d", "creep", "blm", "reduction-error", "sensors", "control", "figures"}));
}

TEST(StudySweep, ACaseGivesTheStagesNumbersAndSolvesOnlyTheHingesThatChanged) {
  const auto s = thesis();
  study::SweepOptions o;
  o.metrics = {"K0", "f_bar", "held"};
  o.grasp_samples = 20;
  study::HingeCache cache;
  const auto first = study::run_sweep_case(s, o, cache);
  ASSERT_TRUE(first.error.empty()) << first.error;
  EXPECT_EQ(cache.solved(), 7);
  EXPECT_EQ(cache.reused(), 0);
  const auto metric = [](const study::SweepCase& c, const std::string& name) {
    for (const auto& [n, v] : c.metrics)
      if (n == name) return v;
    ADD_FAILURE() << "no metric " << name;
    return 0.0;
  };
  // against the stage functions: the hinge table, the BLM's nominal grasp, the grasp check
  study::HingeTableOptions to;
  to.relaxation_times = {};
  const auto table = study::hinge_table(s, to);
  const auto b = study::blm_stage(s, {10, 20}, &table);
  EXPECT_EQ(metric(first, "K0[3] [N·m/rad]"), table.response(3).small_angle_stiffness);
  EXPECT_EQ(metric(first, "f_bar[" + study::contact_name(b.mechanism, 4) + "] [N]"), b.nominal.contact_forces(4));
  EXPECT_EQ(metric(first, "held [%]"), 100.0 * b.grasp.held / b.grasp.samples);
  // one hinge thicker: that one is solved, the six others come from the first case
  auto thicker = s;
  thicker.hinges[2].thickness *= 1.05;
  const auto second = study::run_sweep_case(thicker, o, cache);
  ASSERT_TRUE(second.error.empty()) << second.error;
  EXPECT_EQ(cache.solved(), 8);
  EXPECT_EQ(cache.reused(), 6);
  EXPECT_GT(metric(second, "K0[3] [N·m/rad]"), 1.15 * metric(first, "K0[3] [N·m/rad]"));  // K ∝ t³: 1.05³ = 1.158
  EXPECT_EQ(metric(second, "K0[1] [N·m/rad]"), metric(first, "K0[1] [N·m/rad]"));
  // a study value no stage accepts is recorded as the case's error with its class, not thrown
  auto bad = s;
  bad.gripper.friction = 5.0;
  o.classify = [](const std::exception&) { return 3; };
  const auto failed = study::run_sweep_case(bad, o, cache);
  EXPECT_EQ(failed.exit_code, 3);
  EXPECT_NE(failed.error.find("gripper.friction"), std::string::npos) << failed.error;
  EXPECT_TRUE(failed.metrics.empty());
}

// The sweep's reduction_error metric is study::reduction_error's at the case's nominal grasp: one
// column per contact and the largest, the thesis gripper's palm at 1.54 %.
TEST(StudySweep, TheReductionErrorMetricIsTheContinuumsAtTheCasesNominalGrasp) {
  const auto s = thesis();
  study::SweepOptions o;
  o.metrics = {"reduction_error"};
  study::HingeCache cache;
  const auto c = study::run_sweep_case(s, o, cache);
  ASSERT_TRUE(c.error.empty()) << c.error;
  study::ReductionErrorOptions ro;
  ro.samples = 0;
  ro.blm = false;
  const auto e = study::reduction_error(s, ro);
  ASSERT_EQ(c.metrics.size(), e.contacts.size() + 1);
  double largest = 0.0;
  for (std::size_t k = 0; k < e.contacts.size(); ++k) {
    EXPECT_EQ(c.metrics[k].first, "reduction_error[" + e.contacts[k].name + "] [%]");
    EXPECT_NEAR(c.metrics[k].second, 100.0 * e.contacts[k].relative(), 1e-9);
    largest = std::max(largest, std::abs(100.0 * e.contacts[k].relative()));
  }
  EXPECT_EQ(c.metrics.back().first, "reduction_error_max [%]");
  EXPECT_NEAR(c.metrics.back().second, largest, 1e-12);
  EXPECT_LT(largest, 2.0);
}

// The grasp check closed around the 2-D continuum (its sensors read, its contacts loaded) against
// the PRBM's own check on the same objects and noise. Where the continuum carries the chosen
// inputs, the PRBM is within 0.5 % of it (0.03 N over the Fig. 11 sample): only objects within
// 0.1 N of failing may change status, and the margins of the rest agree to 0.1 N. Where it does
// not, a hinge's leaf buckled on the way (its FEM unstable at equilibrium), which the PRBM's hinge
// models do not describe: the thesis gripper's base–proximal hinge under the largest pull-outs.
TEST(StudyContinuum, TheGraspCheckClosedAroundTheContinuumChangesOnlyObjectsNearFailingOrWhereALeafBuckles) {
  const auto s = thesis();
  study::ReductionErrorOptions ro;
  ro.samples = 0;
  ro.grasp_check = 60;
  const auto e = study::reduction_error(s, ro);
  const auto& g = e.grasp_check;
  ASSERT_EQ(g.samples, 60);
  ASSERT_EQ(g.margins.size(), 60u);
  ASSERT_EQ(g.prbm_margins.size(), 60u);
  ASSERT_EQ(g.reached.size(), 60u);
  EXPECT_EQ(std::count_if(g.margins.begin(), g.margins.end(), [](double m) { return m > 0.0; }), g.held);
  int near = 0, changed = 0, buckled = 0;
  for (std::size_t k = 0; k < g.margins.size(); ++k) {
    const double p = g.prbm_margins[k], c = g.margins[k];
    changed += (c > 0.0) != (p > 0.0);
    if (g.reached[k] > 0.0 && g.reached[k] < 1.0) {
      ++buckled;
      EXPECT_GT(g.reached[k], 0.5) << "object " << k;  // a leaf gives way near the largest pull-outs only
      continue;
    }
    if (std::abs(p) < 0.1) {
      ++near;
    } else {
      EXPECT_EQ(c > 0.0, p > 0.0) << "object " << k << ": PRBM margin " << p << " N, continuum " << c << " N";
    }
    if (p > 0.0 && c > 0.0) {
      EXPECT_NEAR(c, p, 0.1) << "object " << k;
    }
  }
  EXPECT_EQ(g.changed, changed);
  EXPECT_EQ(g.short_of_inputs, buckled);
  EXPECT_LE(changed, near + buckled);
  if (buckled > 0) {
    EXPECT_NE(g.first_failure.find("is unstable at its pose"), std::string::npos) << g.first_failure;
  }
  EXPECT_GT(g.prbm_held, 0);
}

// The run's reduction-error stage adds the nominal grasp against the 3-D (T10) continuum exactly
// when the hinges-3d stage is among the run's stages; with the width correction (each hinge
// model × its 3-D/2-D K0 ratio) the PRBM is within the 2 % of it on every contact force
// (docs/continuum-gripper.md: 0.07 %, 0.41 %, 1.71 %).
TEST(StudyRun, TheReductionErrorStageAddsThe3dContinuumWhenTheHinges3dStageRuns) {
  auto s = thesis();
  s.gripper.hinge_width_correction = true;
  {
    study::StudyRun run(s, study::load_dataset("thesis"));
    study::run_study(run, study::stages_to_run(s, {"reduction-error"}, "thesis", "stages"));
    EXPECT_TRUE(run.has("reduction-error"));
    EXPECT_FALSE(run.has("reduction-error-3d"));
  }
  study::StudyRun run(s, study::load_dataset("thesis"));
  study::run_study(run, study::stages_to_run(s, {"hinges-3d", "reduction-error"}, "thesis", "stages"));
  ASSERT_TRUE(run.has("reduction-error-3d"));
  const auto& e3 = run.reduction_error_3d();
  EXPECT_EQ(e3.model, "3-D (T10)");
  EXPECT_EQ(e3.hinges, 14);
  ASSERT_EQ(e3.contacts.size(), 5u);
  for (const auto& c : e3.contacts) EXPECT_LT(std::abs(c.relative()), 0.02) << c.name << ": " << c.prbm << " N against " << c.continuum;
  EXPECT_TRUE(e3.matrices.empty());  // the nominal grasp only
}

// With friction (μ = 0.3, the study's regularised Coulomb model) in both the PRBM and the
// continuum, the nominal grasp's contact forces agree within the 2 % (measured 0.04 %,
// 0.60 %, 1.44 %); friction moves them far (the palm's from 1.53 N to 2.98 N), so a continuum
// that ignored it would fail by tens of percent.
TEST(StudyContinuum, WithFrictionInBothModelsTheContactForcesAgreeWithinTwoPercent) {
  auto s = thesis();
  s.gripper.friction = 0.3;
  study::ReductionErrorOptions ro;
  ro.samples = 0;
  ro.blm = false;
  const auto e = study::reduction_error(s, ro);
  EXPECT_DOUBLE_EQ(e.friction, 0.3);
  ASSERT_EQ(e.friction_contacts.size(), e.contacts.size());
  for (std::size_t k = 0; k < e.contacts.size(); ++k) {
    const auto& f = e.friction_contacts[k];
    EXPECT_LT(std::abs(f.relative()), 0.02) << f.name << ": " << f.prbm << " N against " << f.continuum << " N";
    // the frictionless continuum's force is another one: friction acts in the continuum
    EXPECT_GT(std::abs(f.continuum - e.contacts[k].continuum), 0.2 * e.contacts[k].continuum) << f.name;
  }
  EXPECT_LT(e.friction_iterations, 20);
}

TEST(StudyContinuum, ThePathPullOutOnTheContinuumAgreesWithThePrbmsAndFrictionAddsTheSameGap) {
  // thesis Fig. 15's point: f_a = 20 N with the μ fitted there (docs/validation.md); both models
  // follow the same path (held at 2 N, closed with friction, pulled): each pull-out within the
  // 2 % goal of the contact forces, and the gap friction adds within 1 % of itself
  auto s = thesis();
  s.gripper.friction = 0.209;
  study::ReductionErrorOptions ro;
  ro.samples = 0;
  ro.blm = false;
  ro.pull_out = 20.0;
  const auto e = study::reduction_error(s, ro);
  const auto& p = e.pull_out;
  EXPECT_DOUBLE_EQ(p.actuator, 20.0);
  EXPECT_DOUBLE_EQ(p.friction, 0.209);
  // the PRBM's side is flexgrip pullout's path (its release bisected to 1e-5 N here)
  const auto prbm = study::path_pull_outs(s, study::frictionless(study::gripper_mechanism(s)), {20.0}, 0.209);
  EXPECT_NEAR(p.path.prbm, prbm.at(0), 2e-5);
  for (const auto* o : {&p.frictionless, &p.path})
    EXPECT_LT(std::abs(o->relative()), 0.02) << o->name << ": " << o->prbm << " N against " << o->continuum << " N";
  const double prbm_gap = p.path.prbm - p.frictionless.prbm, continuum_gap = p.path.continuum - p.frictionless.continuum;
  EXPECT_GT(continuum_gap, 1.5) << "friction holds the object in the continuum too";
  EXPECT_LT(std::abs(prbm_gap - continuum_gap), 0.01 * continuum_gap) << prbm_gap << " N against " << continuum_gap << " N";
  EXPECT_GT(p.increments, 100);
  // an actuator force outside the path is refused, naming the option
  ro.pull_out = 1.5;
  EXPECT_EQ(
      input_error([&] { (void)study::reduction_error(s, ro); }),
      "pull_out: 1.5 N is not valid; expected an actuator force above the path's start (2 N) within the study's range 0–100 N (0: none)");
}

TEST(StudyCalibration, TheFitRecoversTheValuesThatMadeItsTargets) {
  // the BLM matrices of the gripper with a known apple stiffness and pivot, fitted from another
  // start: the fit returns those values and the misfit vanishes
  auto base = thesis();
  base.gripper.hinge_model = "table";
  auto truth = base;
  truth.gripper.contact_stiffness = 4.2e3;              // N/m
  truth.gripper.linkage.pivot_above_contact = 29.0e-3;  // m
  study::CalibrationProblem p;
  p.free = {{"gripper.contact_stiffness", "N/mm", base.gripper.contact_stiffness * 1e-3, 1.0, 10.0, {}, {}},
            {"gripper.pivot_above_contact", "mm", base.gripper.linkage.pivot_above_contact * 1e3, 20.0, 40.0, {}, {}}};
  p.study_at = [&](const Eigen::VectorXd& v) {
    auto s = base;
    s.gripper.contact_stiffness = v(0) * 1e3;
    s.gripper.linkage.pivot_above_contact = v(1) * 1e-3;
    return s;
  };
  const auto target = study::regenerate_blm(truth);
  for (const char* name : {"f_bar", "J_f", "J_s"}) p.matrices.push_back({name, study::blm_matrix(target, name), 1.0});
  const auto r = study::calibrate(p);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.values(0), 4.2, 1e-6);
  EXPECT_NEAR(r.values(1), 29.0, 1e-6);
  EXPECT_LT(r.cost_after, 1e-14 * r.cost_before);
  ASSERT_EQ(r.misfits.size(), 3u);
  for (const auto& m : r.misfits) EXPECT_LT(m.after, 1e-7) << m.name;
}

TEST(StudyRun, TheHingesInUseCarryTheRootStrainTheirFemGivesAtTheirLargestRotation) {
  // the design review's "margin in use": each mechanism hinge's largest rotation over the grasp
  // check, and the strain the 2-D table's curve gives there, against the FEM solved to that angle
  const auto s = thesis();
  study::StudyRun run(s, study::load_dataset("thesis"));
  const auto used = study::hinges_in_use(run.blm(), &run.hinge_table());
  ASSERT_EQ(used.size(), 14u);
  const auto& g = run.blm().grasp;
  const study::HingeInUse* most = &used.front();
  for (std::size_t i = 0; i < used.size(); ++i) {
    EXPECT_EQ(used[i].largest, std::max(g.hinge_deflection[i], std::abs(used[i].nominal))) << used[i].name;
    if (used[i].largest > most->largest) most = &used[i];
  }
  EXPECT_NEAR(most->largest, std::abs(g.most_deflected.deflection), 1e-15);
  ASSERT_TRUE(most->strain.has_value());
  const auto geometry = *std::find_if(s.hinges.begin(), s.hinges.end(), [&](const auto& h) { return h.id == most->design; });
  auto o = study::HingeTableOptions::default_analysis(s.gripper.hinge_stroke);
  o.max_angle = most->largest;
  o.angle_intervals = 4;
  o.axial_loads = {};
  o.support_angles = {};
  const auto r = fem::analyse_hinge_2d(geometry, study::material_law(s.material), s.material.youngs_modulus, s.material.poisson_ratio, o);
  ASSERT_TRUE(r.converged) << r.message;
  const double at_angle = r.curve.back().design_strain;
  EXPECT_NEAR(r.curve.back().angle, most->largest, 1e-12);
  EXPECT_NEAR(*most->strain, at_angle, 0.01 * at_angle);  // linear between the table's 5° points (0.08 % measured)
  EXPECT_NEAR(*most->margin(), 1.0 - *most->strain / 0.02, 1e-15);
}
