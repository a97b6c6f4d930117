// The study library: models built once, stages as functions, the error kinds and what the
// study's design has to do with the thesis's matrices.
#include "errors/errors.hpp"
#include "fem/hinge_analysis.hpp"
#include "reduction/hinge_model.hpp"
#include "study/calibration.hpp"
#include "study/models.hpp"
#include "study/scene.hpp"
#include "study/stages.hpp"
#include "study/study_file.hpp"
#include "study/sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

using namespace flexgrip;

namespace {

study::Study thesis() { return study::parse_study(study::default_study_text(), "<default>"); }

/// The thesis study with Table VI springs: a gripper that needs no FEM.
study::Study table_gripper() {
  auto s = thesis();
  s.gripper.hinge_model = "table";
  return s;
}

}  // namespace

TEST(StudyDesign, SensorsAndControlSettingsKeepTheThesisDesignButMaterialHingesAndObjectDoNot) {
  const auto t = thesis();
  auto s = t;
  s.sensors[0].sigma *= 2.0;
  s.monte_carlo_samples = 10;
  s.force_bound = 20.0;
  s.gripper.friction = 0.3;  // the BLM is frictionless whatever the friction
  EXPECT_TRUE(study::same_design(s, t));
  s.material.youngs_modulus = 1.7e9;
  s.hinges[2].thickness *= 1.1;
  s.x_bar(1) += 1e-3;
  EXPECT_EQ(study::design_differences(s, t), "material, hinges, object.x_bar");
}

TEST(StudyModels, TheHingeTableGivesTheSameHingeModelsAsSolvingThemAlone) {
  const auto s = thesis();
  study::HingeTableOptions o;
  o.relaxation_times = {};
  const auto table = study::hinge_table(s, o);
  const auto from_table = study::hinge_models(s, table);
  const auto alone = study::hinge_models(s);
  ASSERT_EQ(from_table.size(), alone.size());
  for (std::size_t i = 0; i < alone.size(); ++i) {
    EXPECT_EQ(from_table[i].id, alone[i].id);
    EXPECT_NEAR(from_table[i].k0, alone[i].k0, 1e-12 * alone[i].k0);
    EXPECT_NEAR(from_table[i].m3, alone[i].m3, 1e-12 * std::abs(alone[i].m3) + 1e-15);
    EXPECT_NEAR(from_table[i].dk_dn, alone[i].dk_dn, 1e-12 * std::abs(alone[i].dk_dn) + 1e-15);
    EXPECT_LT((from_table[i].support - alone[i].support).norm(), 1e-9 * alone[i].support.norm());
  }
}

TEST(StudyModels, TheHingeTableAndItsRelaxationsMeshEachHingeOnce) {
  // `flexgrip hinges` on a changed design: the table's 2-D FEM and the relaxation FEM behind its
  // K(t) columns share each hinge's mesh, and asking again meshes nothing
  auto s = thesis();
  for (auto& h : s.hinges) h.thickness *= 1.0137;  // sizes no other test of this process meshes
  const long before = fem::hinge_meshes_built();
  const auto table = study::hinge_table(s, {});
  EXPECT_EQ(fem::hinge_meshes_built() - before, static_cast<long>(s.hinges.size()));
  const auto again = study::hinge_table(s, {});
  EXPECT_EQ(fem::hinge_meshes_built() - before, static_cast<long>(s.hinges.size()));
  for (std::size_t i = 0; i < table.responses.size(); ++i) {
    EXPECT_EQ(again.responses[i].small_angle_stiffness, table.responses[i].small_angle_stiffness);
    EXPECT_EQ(again.relaxed[i], table.relaxed[i]);
  }
}

TEST(StudyModels, AnImpossibleNominalLoadIsBadInputAndAnImpossibleGraspSaysHowFarItGot) {
  auto s = thesis();
  s.u_nominal(2) = 1e7;  // N: beyond the study's documented range, as a file's would be
  try {
    (void)study::regenerate_blm(s);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "inputs.nominal[3]: 1e+07 N is not valid; expected a finite force within 100 kN");
  }
  // a grasp the linkage cannot carry, asked of the solver directly: NoConvergence with how far it got
  auto t = thesis();
  const auto m = study::gripper_mechanism(t);
  t.u_nominal(2) = 1e7;
  try {
    (void)study::nominal_grasp(t, m);
    FAIL() << "expected NoConvergence";
  } catch (const NoConvergence& e) {
    EXPECT_EQ(e.kind(), ErrorKind::no_convergence);
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("the nominal grasp has no equilibrium: ", 0), 0u) << msg;
    EXPECT_NE(msg.find("% of the way"), std::string::npos) << msg;
  }
}

TEST(StudyStages, TheModelsAreFittedOverTheHingeStrokeAndTheGraspCheckSaysWhatLeavesIt) {
  // the default ±30° covers what the thesis gripper uses in its grasp check (24.1°, the link–crank
  // hinges); fitted over ±20°, six hinges leave their fit there, each reported at its largest
  auto s = thesis();
  study::BlmStageOptions o;
  o.samples = 5;
  o.grasp_samples = 40;
  const auto wide = study::blm_stage(s, o);
  constexpr double deg = std::numbers::pi / 180.0;
  for (const auto& h : wide.mechanism.hinges) EXPECT_NEAR(h.model.fitted_range, 30 * deg, 1e-12) << h.name;
  EXPECT_TRUE(wide.grasp.beyond_fit.empty());
  EXPECT_EQ(wide.grasp.beyond_fit_samples, 0);
  EXPECT_GT(std::abs(wide.grasp.most_deflected.deflection), 20 * deg);
  EXPECT_LT(std::abs(wide.grasp.most_deflected.deflection), 30 * deg);
  s.gripper.hinge_stroke = 20 * deg;
  const auto narrow = study::blm_stage(s, o);
  for (const auto& h : narrow.mechanism.hinges) EXPECT_NEAR(h.model.fitted_range, 20 * deg, 1e-12) << h.name;
  ASSERT_EQ(narrow.grasp.beyond_fit.size(), 6u);
  EXPECT_GT(narrow.grasp.beyond_fit_samples, 0);
  double largest = 0.0;
  for (const auto& b : narrow.grasp.beyond_fit) {
    EXPECT_GT(std::abs(b.deflection), b.fitted_range) << b.name;
    largest = std::max(largest, std::abs(b.deflection));
  }
  EXPECT_EQ(largest, std::abs(narrow.grasp.most_deflected.deflection));
  // a stroke outside 5°..80° is refused by name
  s.gripper.hinge_stroke = 85 * deg;
  try {
    (void)study::blm_stage(s, o);
    ADD_FAILURE() << "an 85° stroke was accepted";
  } catch (const flexgrip::InputError& e) {
    EXPECT_STREQ(e.what(),
                 "gripper.hinge_stroke: 85 deg is not valid; expected 5 deg to 80 deg (the ± range the hinge models are fitted over)");
  }
}

TEST(StudyModels, TheWidthCorrectedHingeFollowsThe3dFemOverTheStroke) {
  // gripper.hinge_width_correction: the 2-D model × K0(3-D)/K0(2-D); against the 3-D T10 FEM's own
  // stroke it is within 2 % over ±30° (measured 1.7 % at 30°: the 3-D curve stiffens a little
  // more), where the plane-stress model is 7 % soft everywhere
  auto s = thesis();
  s.gripper.hinge_width_correction = true;
  const auto h = s.hinges.front();
  const auto plane = flexgrip::reduction::fem_hinge_models({h}, s.material.youngs_modulus, s.material.poisson_ratio, 1);
  const auto corrected = study::width_corrected(s, plane, {h}).front();
  flexgrip::fem::HingeAnalysisOptions o;  // the models' stroke, ±30° in 5° steps
  o.axial_loads = {};
  o.support_angles = {};
  const auto solid =
      flexgrip::fem::analyse_hinge<3>(h, study::material_law(s.material), s.material.youngs_modulus, s.material.poisson_ratio, o);
  ASSERT_TRUE(solid.converged) << solid.message;
  // the same linear 3-D solve, once K0-only and once before a stroke (measured 2.7e-11 apart)
  EXPECT_NEAR(corrected.k0, solid.small_angle_stiffness, 1e-9 * solid.small_angle_stiffness);
  double worst = 0.0;
  for (const auto& c : solid.curve) {
    if (c.angle == 0.0) continue;
    worst = std::max(worst, std::abs(corrected.moment(c.angle) / c.moment - 1.0));
    EXPECT_GT(std::abs(plane.front().moment(c.angle) / c.moment - 1.0), 0.05) << c.angle;
  }
  EXPECT_LT(worst, 0.02);
  std::printf("width-corrected hinge 1 against its 3-D FEM over ±30°: moment within %.2f %%\n", 100 * worst);
  // off, the models are the plane-stress ones
  s.gripper.hinge_width_correction = false;
  EXPECT_EQ(study::width_corrected(s, plane, {h}).front().k0, plane.front().k0);
}

TEST(StudyStages, FrictionActsInTheGraspCheckAndTheHoldSaysWhyItLeavesItOut) {
  auto s = table_gripper();
  study::BlmStageOptions o;
  o.samples = 5;
  o.grasp_samples = 20;
  const auto plain = study::blm_stage(s, o);
  s.gripper.friction = 0.5;
  const auto rough = study::blm_stage(s, o);
  EXPECT_EQ(rough.mechanism.friction, 0.5);
  // the BLM is linearised from the frictionless PRBM: identical matrices
  EXPECT_LT((rough.model.J_f - plain.model.J_f).norm(), 1e-12 * plain.model.J_f.norm());
  // the grasp check applies the inputs to the gripper with friction: its forces change
  EXPECT_GT(std::abs(rough.grasp.max_force - plain.grasp.max_force) + std::abs(rough.grasp.min_force - plain.grasp.min_force), 1e-6);
  const auto hold = study::hold_stage(s, reduction::HoldMode::force, &rough.mechanism);
  EXPECT_NE(hold.friction_note.find("gripper.friction = 0.5 is left out here"), std::string::npos) << hold.friction_note;
  EXPECT_TRUE(study::hold_stage(table_gripper()).friction_note.empty());
}

TEST(StudyStages, TheDesignSummaryNamesTheHingeWithTheLeastStrainMargin) {
  const auto s = thesis();
  study::HingeTableOptions o;
  o.relaxation_times = {};
  o.analysis.axial_loads = {};
  o.analysis.support_angles = {};
  const auto table = study::hinge_table(s, o);
  const auto d = study::design_summary(s, &table, nullptr, nullptr, nullptr);
  ASSERT_EQ(d.hinges.size(), 7u);
  ASSERT_TRUE(d.least_margin_hinge.has_value());
  double least = 1e300;
  int which = 0;
  for (const auto& r : table.responses) {
    double strain = 0.0;  // the leaves' root strain (the sharp corners' peak is a mesh artefact)
    for (const auto& p : r.curve) strain = std::max(strain, p.root_strain);
    if (1.0 - strain / 0.02 < least) least = 1.0 - strain / 0.02, which = r.id;
  }
  EXPECT_EQ(*d.least_margin_hinge, which);
  for (const auto& h : d.hinges) EXPECT_NEAR(h.strain_margin, 1.0 - h.strain / h.allowable_strain, 1e-15);
}

TEST(StudyValidation, EveryStudyTheReadersAcceptPassesTheStructsChecks) {
  // the two places that check a study agree on every shipped one: the reader (with file:line)
  // and study::validate (the struct, for Python and C++)
  EXPECT_NO_THROW(study::validate(thesis()));
  for (const char* name : {"thesis", "gauges", "parallel-jaw", "three-phalanx", "thumb", "calibrate-thesis", "calibrate-thesis-lengths"}) {
    const auto s = study::load_study(std::string(FLEXGRIP_SOURCE_DIR) + "/examples/" + name + ".toml");
    EXPECT_NO_THROW(study::validate(s)) << name;
  }
  // and refuse alike: the struct's message is the reader's after its "SOURCE:LINE: "
  auto s = thesis();
  s.gripper.friction = std::nan("");
  try {
    study::validate(s);
    ADD_FAILURE() << "NaN friction accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "gripper.friction: nan is not valid; expected a Coulomb coefficient in [0, 2]");
  }
}

TEST(StudyValidation, TheStructRefusesWhatTheReaderRefusesWithTheSameMessage) {
  // each value set once in the study's text (the reader: "SOURCE:LINE: key: …") and once on the
  // struct (study::validate, what Python and a C++ caller get): the same message after the line
  struct Case {
    std::string find, replace;
    std::function<void(study::Study&)> set;
  };
  constexpr double deg = std::numbers::pi / 180.0;
  const std::vector<Case> cases{
      {"friction = 0.0", "friction = 5.0", [](auto& s) { s.gripper.friction = 5.0; }},
      {"contact_stiffness = \"2.6 N/mm\"", "contact_stiffness = \"-1 N/mm\"", [](auto& s) { s.gripper.contact_stiffness = -1e3; }},
      {"hinge_stroke = \"30 deg\"", "hinge_stroke = \"85 deg\"", [&](auto& s) { s.gripper.hinge_stroke = 85 * deg; }},
      {"proximal_contact_angle = \"16 deg\"", "proximal_contact_angle = \"85 deg\"",
       [&](auto& s) { s.gripper.linkage.proximal_contact_angle = 85 * deg; }},
      {"opening_stroke = \"11 mm\"", "opening_stroke = \"60 mm\"", [](auto& s) { s.gripper.linkage.opening_stroke = 0.06; }},
      {"distal_lever = \"5 mm\"", "distal_lever = \"0.01 mm\"", [](auto& s) { s.gripper.linkage.distal_lever = 1e-5; }},
      {"palm_offset = \"0 mm\"", "palm_offset = \"25 mm\"", [](auto& s) { s.gripper.linkage.palm_offset = 0.025; }},
      {"poisson_ratio = 0.4", "poisson_ratio = 0.5", [](auto& s) { s.material.poisson_ratio = 0.5; }},
      {"safety_factor = 1.2", "safety_factor = 0.5", [](auto& s) { s.safety_factor = 0.5; }},
      {"force_bound = \"15.35 N\"", "force_bound = \"0 N\"", [](auto& s) { s.force_bound = 0.0; }},
      {"times = { unit = \"s\", values = [1, 10", "times = { unit = \"s\", values = [1e-7, 10", [](auto& s) { s.prony.times[0] = 1e-7; }},
      {"youngs_modulus = \"1.42 GPa\"", "youngs_modulus = \"2000 GPa\"", [](auto& s) { s.material.youngs_modulus = 2e12; }},
      {"youngs_modulus = \"1.42 GPa\"", "youngs_modulus = \"0.5 kPa\"", [](auto& s) { s.material.youngs_modulus = 500.0; }},
      {"density = \"930 kg/m^3\"", "density = \"-1 kg/m^3\"", [](auto& s) { s.material.density = -1.0; }},
      {"contact_radius = \"38 mm\"", "contact_radius = \"2 m\"", [](auto& s) { s.gripper.contact_radius = 2.0; }},
      {"object_support = \"0.2 N/mm\"", "object_support = \"0 N/mm\"", [](auto& s) { s.gripper.object_support = 0.0; }},
      {"mass = \"0.15 kg\"", "mass = \"1e-4 g\"", [](auto& s) { s.mass = 1e-7; }},
  };
  for (const auto& c : cases) {
    std::string text(study::default_study_text());
    const auto at = text.find(c.find);
    ASSERT_NE(at, std::string::npos) << c.find;
    text.replace(at, c.find.size(), c.replace);
    std::string from_reader, from_struct;
    try {
      (void)study::parse_study(text, "<default>");
    } catch (const std::invalid_argument& e) {
      from_reader = e.what();
    }
    auto s = thesis();
    c.set(s);
    try {
      study::validate(s);
    } catch (const std::invalid_argument& e) {
      from_struct = e.what();
    }
    ASSERT_EQ(from_reader.rfind("<default>:", 0), 0u) << c.replace << ": " << from_reader;
    const auto line_end = from_reader.find(": ", std::string("<default>:").size());
    EXPECT_EQ(from_reader.substr(line_end + 2), from_struct) << c.replace;
  }
}

TEST(StudyModels, TableVISpringsAreRefusedForHingesThatAreNotTheThesiss) {
  auto s = table_gripper();
  EXPECT_EQ(study::hinge_models(s).size(), 7u);
  s.hinges[2].thickness *= 1.1;
  try {
    (void)study::hinge_models(s);
    FAIL() << "Table VI springs were used for a thicker hinge 3";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "<default>: gripper.hinge_model: \"table\" is not valid for these hinges; thesis Table VI holds the stiffness of the "
                 "thesis's hinges and hinge 3 differs from them (use \"fem\")");
  }
}

TEST(StudyCalibration, ImplicitDerivativesAgreeWithCentralDifferencesOfResolvedModels) {
  // four free values of the thesis gripper on Table VI springs — the apple's stiffness, the pivot,
  // a Table V length and the object's height — against its BLM matrices and a curve of palm and
  // distal forces and sensor readings held with friction (the regularised residual)
  study::CalibrationProblem p;
  const study::Study base = [] {
    auto s = table_gripper();
    s.gripper.friction = 0.15;
    return s;
  }();
  p.free = {{"gripper.contact_stiffness", "N/mm", 3.0, 1.0, 10.0, {}, {}},
            {"gripper.pivot_above_contact", "mm", 32.0, 20.0, 40.0, {}, {}},
            {"gripper.link_lengths[8]", "mm", base.link_lengths[7] * 1e3, 45.0, 65.0, {}, {}},
            {"object.x_bar[2]", "mm", base.x_bar(1) * 1e3, base.x_bar(1) * 1e3 - 5.0, base.x_bar(1) * 1e3 + 5.0, {}, {}}};
  p.study_at = [&](const Eigen::VectorXd& v) {
    auto s = base;
    s.gripper.contact_stiffness = v(0) * 1e3;
    s.gripper.linkage.pivot_above_contact = v(1) * 1e-3;
    s.link_lengths[7] = v(2) * 1e-3;
    s.x_bar(1) = v(3) * 1e-3;
    return s;
  };
  const auto thesis_blm = study::regenerate_blm(base);
  for (const char* name : {"f_bar", "J_f", "H_f", "L_f", "J_s"}) p.matrices.push_back({name, study::blm_matrix(thesis_blm, name), 1.0});
  study::CurveTarget c;
  c.name = "curve";
  c.x = base.x_bar;
  for (const double fa : {12.0, 20.0, 30.0}) c.inputs.push_back(Eigen::Vector3d(0.0, 0.0, fa));
  c.columns = {{"palm", true, 4, 1.0}, {"left distal", true, 1, 1.0}, {"slider", false, 0, 1e-3}, {"palm sensor", false, 9, 1.0}};
  c.measured = Eigen::MatrixXd::Zero(3, 4);
  p.curves.push_back(c);
  p.free[0].prior_mean = 3.5;
  p.free[0].prior_sigma = 0.5;
  const Eigen::VectorXd v = (Eigen::VectorXd(4) << 3.3, 30.0, p.free[2].start + 1.0, p.free[3].start + 0.5).finished();

  p.derivatives = study::CalibrationProblem::Derivatives::implicit;
  const Eigen::MatrixXd implicit = study::calibration_jacobian(p, v);
  // the implicit columns carry no solver tolerance: a step 100× longer changes them by its
  // square only; re-solved differences need that longer step (their noise is the solver's
  // tolerance over the step: 3e-4 of a column at 1e-5)
  p.difference_step = 1e-3;
  const Eigen::MatrixXd coarse = study::calibration_jacobian(p, v);
  p.derivatives = study::CalibrationProblem::Derivatives::differences;
  const Eigen::MatrixXd resolved = study::calibration_jacobian(p, v);
  ASSERT_EQ(implicit.rows(), resolved.rows());

  ASSERT_EQ(implicit.rows(), 5 + 5 * 12 + 5 * 12 + 5 * 3 + 10 * 12 + 12 + 1);
  for (Eigen::Index j = 0; j < 4; ++j) {
    const double scale = resolved.col(j).norm();
    EXPECT_GT(scale, 0.0) << p.free[static_cast<std::size_t>(j)].key;
    EXPECT_LT((implicit.col(j) - resolved.col(j)).norm(), 2e-5 * scale) << p.free[static_cast<std::size_t>(j)].key;
    EXPECT_LT((coarse.col(j) - implicit.col(j)).norm(), 2e-5 * scale) << p.free[static_cast<std::size_t>(j)].key;
  }
  EXPECT_DOUBLE_EQ(implicit(implicit.rows() - 1, 0), 1.0 / 0.5) << "the prior's row";
}

TEST(StudySweep, DesignsCoverTheirParametersAsEachPromises) {
  study::SweepPlan plan;
  study::SweepParameter a{"a", "mm", study::SweepParameter::Kind::range, {}, 1.0, 2.0, 3};
  study::SweepParameter b{"b", "", study::SweepParameter::Kind::list, {10.0, 20.0}, 0.0, 0.0, 0};
  plan.parameters = {a, b};
  // a grid: every combination, the last parameter fastest
  const auto grid = study::sweep_points(plan);
  ASSERT_EQ(grid.size(), 6u);
  EXPECT_EQ(grid[0], (std::vector<double>{1.0, 10.0}));
  EXPECT_EQ(grid[1], (std::vector<double>{1.0, 20.0}));
  EXPECT_EQ(grid[5], (std::vector<double>{2.0, 20.0}));
  EXPECT_DOUBLE_EQ(grid[2][0], 1.5);
  // a Latin hypercube: each of n strata of a uniform parameter holds exactly one point, and the
  // same seed gives the same points
  study::SweepParameter u{"u", "", study::SweepParameter::Kind::uniform, {}, 0.0, 1.0, 0};
  study::SweepParameter v{"v", "", study::SweepParameter::Kind::uniform, {}, -1.0, 1.0, 0};
  plan.parameters = {u, v};
  plan.design = study::SweepDesign::latin_hypercube;
  plan.cases = 50;
  plan.seed = 7;
  const auto lhs = study::sweep_points(plan);
  for (std::size_t k = 0; k < 2; ++k) {
    std::vector<int> strata(50, 0);
    for (const auto& p : lhs)
      ++strata[static_cast<std::size_t>((p[k] - plan.parameters[k].lower) / (plan.parameters[k].upper - plan.parameters[k].lower) * 50)];
    EXPECT_EQ(*std::min_element(strata.begin(), strata.end()), 1) << k;
    EXPECT_EQ(*std::max_element(strata.begin(), strata.end()), 1) << k;
  }
  EXPECT_EQ(study::sweep_points(plan), lhs);
  plan.seed = 8;
  EXPECT_NE(study::sweep_points(plan), lhs);
  // a normal parameter in a Latin hypercube: its sample mean and σ near the distribution's
  study::SweepParameter n{"n", "", study::SweepParameter::Kind::normal, {}, 5.0, 0.5, 0};
  plan.parameters = {n};
  plan.cases = 2000;
  double mean = 0.0, var = 0.0;
  for (const auto& p : study::sweep_points(plan)) mean += p[0] / 2000.0;
  for (const auto& p : study::sweep_points(plan)) var += (p[0] - mean) * (p[0] - mean) / 1999.0;
  EXPECT_NEAR(mean, 5.0, 0.01);
  EXPECT_NEAR(std::sqrt(var), 0.5, 0.01);
  // a distribution in a grid, and a list without values, are refused naming the parameter
  plan.design = study::SweepDesign::grid;
  EXPECT_THROW((void)study::sweep_points(plan), InputError);
  plan.parameters = {study::SweepParameter{"empty", "", study::SweepParameter::Kind::list, {}, 0.0, 0.0, 0}};
  try {
    (void)study::sweep_points(plan);
    ADD_FAILURE() << "an empty list was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "sweep.parameters[empty]: values = [] is not valid; a list needs at least one value");
  }
}

TEST(StudyScene, TheOutlineOfTwoOverlappingCirclesIsTheirUnionsBoundary) {
  // unit circles 1 apart: each keeps the 240° arc outside the other, the arcs meeting at
  // (0.5, ±√3/2); the outline's length is 2·(4π/3)
  const std::vector<Eigen::Vector2d> centres{{0.0, 0.0}, {1.0, 0.0}};
  const auto runs = study::union_outline(centres, {1.0, 1.0}, 720);
  ASSERT_EQ(runs.size(), 2u);
  double length = 0.0;
  for (const auto& run : runs) {
    for (std::size_t i = 0; i + 1 < run.size(); ++i) length += (run[i + 1] - run[i]).norm();
    for (const auto& p : {run.front(), run.back()}) {
      EXPECT_NEAR(p.x(), 0.5, 1e-7);
      EXPECT_NEAR(std::abs(p.y()), std::sqrt(3.0) / 2.0, 1e-7);
    }
    // outside the other circle (the ends to the bisection's 1e-6 of a 0.5° step: 1e-8)
    for (const auto& p : run) EXPECT_GE(std::min((p - centres[0]).norm(), (p - centres[1]).norm()), 1.0 - 1e-8);
  }
  EXPECT_NEAR(length, 8.0 * std::numbers::pi / 3.0, 1e-4);
  // a circle alone is one closed run; one inside another leaves no trace
  const auto alone = study::union_outline({{0.0, 0.0}}, {2.0}, 360);
  ASSERT_EQ(alone.size(), 1u);
  EXPECT_NEAR((alone[0].front() - alone[0].back()).norm(), 0.0, 1e-12);
  EXPECT_EQ(study::union_outline({{0.0, 0.0}, {0.1, 0.0}}, {2.0, 0.5}, 360).size(), 1u);
}
