// The printer's tolerances (study/manufacturing, study/tolerance): the design rules on the thesis's
// leaves, the [manufacturing] table's refusals, the Clopper–Pearson interval against exact binomial
// tails, printed instances whose interpolated hinge models stand for re-solved ones, Monte-Carlo
// variance against the first-order prediction, and a rank's share of the instances to the bit.
#include "errors/errors.hpp"
#include "study/calibration.hpp"
#include "study/run.hpp"
#include "study/study_file.hpp"
#include "study/sweep_file.hpp"
#include "study/tolerance.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace flexgrip;

namespace {

study::Study thesis() { return study::parse_study(study::default_study_text(), "<default>"); }

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {  // InputError, and the study reader's own
    return e.what();
  }
  return "no error";
}

/// P(X ≥ k) (upper) or P(X ≤ k) for X ~ Binomial(n, p), summed term by term in logs.
double binomial_tail(int k, int n, double p, bool upper) {
  double sum = 0.0;
  for (int j = upper ? k : 0; j <= (upper ? n : k); ++j)
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) + j * std::log(p) + (n - j) * std::log1p(-p));
  return sum;
}

}  // namespace

TEST(ClopperPearson, EachBoundLeavesExactlyHalfTheMissedConfidenceInItsBinomialTail) {
  const double alpha = 0.05;
  for (const int n : {1, 10, 50, 200})
    for (const int k : {0, 1, n / 2, n - 1, n}) {
      const auto ci = study::clopper_pearson(k, n, 0.95);
      SCOPED_TRACE(testing::Message() << k << " of " << n);
      if (k > 0) {
        EXPECT_NEAR(binomial_tail(k, n, ci.lower, true), alpha / 2, 1e-10);  // P(X ≥ k | p = lower)
      } else {                                                               // the closed forms at the ends: (α/2)^(1/n)
        EXPECT_EQ(ci.lower, 0.0);
        EXPECT_NEAR(ci.upper, 1.0 - std::pow(alpha / 2, 1.0 / n), 1e-12);
      }
      if (k < n) {
        EXPECT_NEAR(binomial_tail(k, n, ci.upper, false), alpha / 2, 1e-10);  // P(X ≤ k | p = upper)
      } else {
        EXPECT_EQ(ci.upper, 1.0);
        EXPECT_NEAR(ci.lower, std::pow(alpha / 2, 1.0 / n), 1e-12);
      }
    }
  // the textbook case: 3 of 10 at 95 % is [0.0667, 0.6525] (Clopper & Pearson 1934; e.g. Agresti & Coull 1998)
  const auto ci = study::clopper_pearson(3, 10, 0.95);
  EXPECT_NEAR(ci.lower, 0.06674, 5e-5);
  EXPECT_NEAR(ci.upper, 0.65245, 5e-5);
  EXPECT_EQ(input_error([] { (void)study::clopper_pearson(11, 10, 0.95); }), "successes: 11 is not valid; expected 0 to 10 (the trials)");
  EXPECT_EQ(input_error([] { (void)study::clopper_pearson(1, 10, 1.0); }),
            "confidence: 1 is not valid; expected a level in (0, 1), e.g. 0.95");
}

TEST(DesignRules, TheThesisLeavesThinnerThanAFeatureOfPointEightMillimetresAreNamed) {
  const study::Study s = thesis();
  const auto feature = study::manufacturing_preset("sls-pa12-feature");
  std::vector<std::string> thin;
  for (const auto& v : study::check_design_rules(s.hinges, feature.rules))
    if (v.rule == "min_thickness") thin.push_back(v.text());
  EXPECT_EQ(thin, (std::vector<std::string>{"hinge 3: leaf 0.79 mm < min_thickness 0.8 mm", "hinge 6: leaf 0.799 mm < min_thickness 0.8 mm",
                                            "hinge 7: leaf 0.75 mm < min_thickness 0.8 mm"}));
  // every thesis hinge is drawn without a gap between its crossing leaves (Table VI gives none)
  int gaps = 0;
  for (const auto& v : study::check_design_rules(s.hinges, feature.rules)) gaps += v.rule == "min_gap";
  EXPECT_EQ(gaps, 7);
  // a 0.7 mm wall rule passes every leaf
  for (const auto& v : study::check_design_rules(s.hinges, study::manufacturing_preset("sls-pa12-wall").rules))
    EXPECT_NE(v.rule, "min_thickness") << v.text();
}

TEST(ManufacturingTable, APresetIsReadWithItsKeysOverriddenAndEveryRefusalNamesItsKeyAndLine) {
  std::string base(study::default_study_text());
  const auto with = [&](const std::string& table) { return study::parse_study(base + "\n[manufacturing]\n" + table, "s.toml"); };
  const study::Study s = with("preset = \"sls-pa12-feature\"\nthickness_tolerance = \"0.1 mm\"\ndistribution = \"normal\"\n");
  ASSERT_TRUE(s.manufacturing);
  EXPECT_EQ(s.manufacturing->preset, "sls-pa12-feature");
  EXPECT_DOUBLE_EQ(s.manufacturing->thickness_tolerance, 1e-4);
  EXPECT_DOUBLE_EQ(s.manufacturing->height_tolerance, 3e-4);  // the preset's
  EXPECT_DOUBLE_EQ(s.manufacturing->rules.min_thickness, 8e-4);
  EXPECT_EQ(s.manufacturing->shape, study::ToleranceShape::normal);
  // the line of the refused key: the [manufacturing] header is the study's last line + 2
  const int header = static_cast<int>(std::count(base.begin(), base.end(), '\n')) + 2;
  const auto line = [&](int after) { return "s.toml:" + std::to_string(header + after) + ": manufacturing."; };
  EXPECT_EQ(input_error([&] { (void)with("thickness_tolerance = \"-0.1 mm\"\n"); }),
            line(1) + "thickness_tolerance: -0.1 mm is not valid; expected a tolerance of 0 mm up to below 1 mm");
  EXPECT_EQ(input_error([&] { (void)with("preset = \"sls-magic\"\n"); }),
            line(1) +
                "preset: \"sls-magic\" is not valid; expected one of the presets \"sls-pa12-feature\", \"sls-pa12-wall\", "
                "\"sls-pa12-structural\" (docs/manufacturing.md)");
  EXPECT_EQ(input_error([&] { (void)with("thickness_tolerance = \"0.8 mm\"\n"); }),
            line(1) +
                "thickness_tolerance: 0.8 mm is not valid; hinge 3's 0.79 mm leaf would print -0.01 mm thick at the bound; expected a "
                "tolerance that leaves every leaf");
  EXPECT_EQ(input_error([&] { (void)with("gap_tolerance = \"0.1 mm\"\n"); }),
            line(1) +
                "gap_tolerance: 0.1 mm is not valid; hinge 1's gap is 0 mm; expected a tolerance (bound) no larger than every "
                "hinge's gap");
  // the same refusal for a study built in C++ (validate on the struct), without the file's line
  study::Study built = thesis();
  built.manufacturing = study::manufacturing_preset("sls-pa12-wall");
  built.manufacturing->modulus_scatter = 0.7;
  EXPECT_EQ(input_error([&] { study::validate(built); }),
            "manufacturing.modulus_scatter: 0.7 is not valid; expected a relative scatter of 0 up to below 0.5 (50 %)");
  EXPECT_EQ(input_error([&] { (void)study::tolerance_study(thesis()); }),
            "manufacturing: missing is not valid; expected a [manufacturing] table (a preset or tolerances; docs/manufacturing.md)");
}

namespace {

/// The largest relative difference of two runs' contact forces over the same printed instances,
/// whose held and crushed counts must be equal.
double same_grasps(const study::ToleranceResult& interpolated, const study::ToleranceResult& solved) {
  double worst = 0.0;
  EXPECT_EQ(interpolated.instances.size(), solved.instances.size());
  for (std::size_t i = 0; i < std::min(interpolated.instances.size(), solved.instances.size()); ++i) {
    const auto& a = interpolated.instances[i];
    const auto& b = solved.instances[i];
    EXPECT_TRUE(a.error.empty() && b.error.empty()) << a.error << b.error;
    EXPECT_EQ(a.held, b.held) << "instance " << i;
    EXPECT_EQ(a.crushed, b.crushed) << "instance " << i;
    for (std::size_t c = 0; c < std::min(a.contact_forces.size(), b.contact_forces.size()); ++c)
      worst = std::max(worst, std::abs(a.contact_forces[c] - b.contact_forces[c]) / std::abs(b.contact_forces[c]));
  }
  return worst;
}

}  // namespace

TEST(Tolerance, InterpolatedHingeModelsGiveTheGraspsOfHingesSolvedAtEachPrintedSize) {
  // ±0.3 mm on every leaf and height, E ± 5 %: the interpolant on 7 Chebyshev nodes and the exact
  // modulus and width scaling against each instance's own 2-D FEM
  study::Study s = thesis();
  s.manufacturing = study::manufacturing_preset("sls-pa12-feature");
  s.manufacturing->modulus_scatter = 0.05;
  study::ToleranceOptions o;
  o.instances = 6;
  o.objects = 40;
  const auto interpolated = study::tolerance_study(s, o);
  o.hinge_model = study::PrintedHingeModel::solved;
  const auto solved = study::tolerance_study(s, o);
  EXPECT_EQ(interpolated.hinge_solves, 7 * 7);
  EXPECT_EQ(solved.hinge_solves, 7 * (1 + 6));
  ASSERT_EQ(interpolated.instances.size(), 6u);
  const double worst = same_grasps(interpolated, solved);
  RecordProperty("worst_relative_contact_force_difference", std::to_string(worst));
  EXPECT_LT(worst, 2e-5);
  // the print moves the grasp: the instances' contact forces spread by far more than that
  double spread = 0.0;
  for (const auto& p : solved.instances) spread = std::max(spread, std::abs(p.contact_forces[0] / solved.nominal_contact_forces[0] - 1.0));
  EXPECT_GT(spread, 0.05);
}

TEST(Tolerance, EachLeafPrintedApartStandsAsItsEquivalentThicknessForTheGrasp) {
  // ±0.1 mm per hinge and ±0.15 mm more on each leaf: the interpolant at each print's equivalent
  // thickness against the 2-D FEM of its uneven leaves (three strips, no mirror symmetry)
  study::Study s = thesis();
  study::Manufacturing m;
  m.thickness_tolerance = 0.1e-3;
  m.leaf_tolerance = 0.15e-3;
  s.manufacturing = m;
  study::ToleranceOptions o;
  o.instances = 6;
  o.objects = 40;
  const auto interpolated = study::tolerance_study(s, o);
  o.hinge_model = study::PrintedHingeModel::solved;
  const auto solved = study::tolerance_study(s, o);
  ASSERT_EQ(interpolated.instances.size(), 6u);
  const double worst = same_grasps(interpolated, solved);
  double uneven = 0.0;
  for (const auto& a : interpolated.instances) {
    for (const auto& d : a.leaf) uneven = std::max({uneven, std::abs(d[0] - d[1]), std::abs(d[1] - d[2]), std::abs(d[0] - d[2])});
  }
  // the leaves of a print do differ by a good part of their ±0.15 mm
  EXPECT_GT(uneven, 0.15e-3);
  RecordProperty("worst_relative_contact_force_difference", std::to_string(worst));
  std::printf("per-leaf prints, equivalent thickness against uneven FEM: worst contact force difference %.3g\n", worst);
  EXPECT_LT(worst, 1e-3);
}

TEST(Tolerance, LeavesBuiltAlongZAreTheGripperOfTheZModulus) {
  // no tolerance, the leaves built along the build direction: every print is the study with
  // E × 1550/1600 (PA2200's data sheet), solved whole, to the Newton tolerance, by either hinge
  // model; and the file reads the orientation and refuses a ratio out of range
  study::Study s = thesis();
  study::Manufacturing m;
  m.orientation = study::BuildOrientation::z;
  s.manufacturing = m;
  EXPECT_DOUBLE_EQ(m.orientation_factor(), 0.96875);
  study::ToleranceOptions o;
  o.instances = 2;
  o.objects = 5;
  const auto interpolated = study::tolerance_study(s, o);
  o.hinge_model = study::PrintedHingeModel::solved;
  const auto solved = study::tolerance_study(s, o);
  study::Study z = thesis();
  z.material.youngs_modulus *= 0.96875;
  study::StudyRun run(z, blm::BlmModel{});
  const Eigen::VectorXd f = run.nominal().contact_forces;
  for (const auto* r : {&interpolated, &solved})
    for (const auto& p : r->instances)
      for (Eigen::Index c = 0; c < f.size(); ++c)
        EXPECT_NEAR(p.contact_forces[static_cast<std::size_t>(c)], f(c), 1e-8 * std::abs(f(c))) << "contact " << c;
  // a softer print: its grasp is not the drawing's
  EXPECT_GT(std::abs(solved.instances.front().contact_forces[0] / solved.nominal_contact_forces[0] - 1.0), 1e-4);

  const std::string base(study::default_study_text());
  const study::Study read = study::parse_study(base + "\n[manufacturing]\nbuild_orientation = \"z\"\nz_modulus_ratio = 0.95\n", "s.toml");
  ASSERT_TRUE(read.manufacturing);
  EXPECT_EQ(read.manufacturing->orientation, study::BuildOrientation::z);
  EXPECT_DOUBLE_EQ(read.manufacturing->orientation_factor(), 0.95);
  const int header = static_cast<int>(std::count(base.begin(), base.end(), '\n')) + 2;
  EXPECT_EQ(
      input_error([&] { (void)study::parse_study(base + "\n[manufacturing]\nz_modulus_ratio = 2\n", "s.toml"); }),
      "s.toml:" + std::to_string(header + 1) +
          ": manufacturing.z_modulus_ratio: 2 is not valid; expected E_Z/E_XY of 0.5 to 1.5 (PA2200's data sheet: 1550/1600 = 0.969)");
}

TEST(Tolerance, MonteCarloVarianceOfTheGraspMeetsTheFirstOrderPredictionForASmallTolerance) {
  // σ = 5 µm on each leaf (normal, truncated at 3σ): the palm force's variance over printed
  // instances against Σ (∂f/∂t_i)² Var(δt), the derivatives by central differences of re-solved
  // designs
  study::Study s = thesis();
  study::Manufacturing m;
  m.shape = study::ToleranceShape::normal;
  m.thickness_tolerance = 5e-6;
  s.manufacturing = m;
  study::ToleranceOptions o;
  o.instances = 800;
  o.objects = 1;
  const auto r = study::tolerance_study(s, o);
  const auto n = static_cast<double>(r.instances.size());
  double mean = 0.0, variance = 0.0;
  for (const auto& p : r.instances) mean += p.contact_forces[0] / n;
  for (const auto& p : r.instances) variance += std::pow(p.contact_forces[0] - mean, 2) / (n - 1.0);

  const double h = 5e-6;
  const double truncated = 1.0 - 6.0 * std::exp(-4.5) / std::sqrt(2.0 * std::numbers::pi) / (std::erf(3.0 / std::sqrt(2.0)));
  double predicted = 0.0;
  for (std::size_t i = 0; i < s.hinges.size(); ++i) {
    double f[2];
    for (int side = 0; side < 2; ++side) {
      study::Study d = s;
      d.manufacturing.reset();
      d.hinges[i].thickness += side ? h : -h;
      study::StudyRun run(d, blm::BlmModel{});
      f[side] = run.nominal().contact_forces(0);
    }
    const double slope = (f[1] - f[0]) / (2 * h);
    predicted += slope * slope * m.thickness_tolerance * m.thickness_tolerance * truncated;
  }
  // the sample variance of 800 draws has a relative standard error of √(2/799) = 5 %
  RecordProperty("variance_ratio", std::to_string(variance / predicted));
  EXPECT_NEAR(variance / predicted, 1.0, 0.15) << "MC " << variance << " first order " << predicted;
  EXPECT_NEAR(mean, r.nominal_contact_forces[0], 4.0 * std::sqrt(variance / 800.0));
}

TEST(Tolerance, ARanksShareOfTheInstancesIsTheWholeRunsToTheBit) {
  study::Study s = thesis();
  s.manufacturing = study::manufacturing_preset("sls-pa12-feature");
  study::ToleranceOptions o;
  o.instances = 8;
  o.objects = 10;
  o.threads = 2;
  const auto whole = study::tolerance_study(s, o);
  o.threads = 1;
  o.first = 0;
  o.count = 3;
  auto joined = study::tolerance_study(s, o);
  o.first = 3;
  o.count = -1;
  const auto rest = study::tolerance_study(s, o);
  joined.instances.insert(joined.instances.end(), rest.instances.begin(), rest.instances.end());
  study::summarise(joined);
  ASSERT_EQ(joined.instances.size(), whole.instances.size());
  for (std::size_t i = 0; i < whole.instances.size(); ++i) {
    EXPECT_EQ(joined.instances[i].thickness, whole.instances[i].thickness);
    EXPECT_EQ(joined.instances[i].contact_forces, whole.instances[i].contact_forces);
    EXPECT_EQ(joined.instances[i].held, whole.instances[i].held);
    EXPECT_EQ(joined.instances[i].mean_external_force, whole.instances[i].mean_external_force);
  }
  EXPECT_EQ(joined.p_held, whole.p_held);
  EXPECT_EQ(joined.interval.lower, whole.interval.lower);
  EXPECT_EQ(joined.interval.upper, whole.interval.upper);
}

TEST(PrintedCalibration, EachLeafOfASyntheticPrintIsRecoveredFromCaliperAndSliderMeasurements) {
  // the part as printed: every leaf off the drawing by 0.1–0.3 mm; a micrometer reads each leaf
  // (σ 5 µm, the priors), and the gripper's own sensors are read at five actuator forces holding
  // x̄: the slider's travel (σ 2 µm), the four link forces and the palm force (σ 0.03 N, their
  // noise in the study). The seven thicknesses are fitted from the drawing.
  const study::Study drawn = thesis();
  const std::vector<double> offset{0.2, -0.1, 0.3, -0.2, 0.1, -0.3, 0.15};  // mm
  study::CalibrationProblem p;
  Eigen::VectorXd truth(7);
  for (std::size_t i = 0; i < 7; ++i) {
    const double t = drawn.hinges[i].thickness * 1e3;
    p.free.push_back({"hinges[" + std::to_string(drawn.hinges[i].id) + "].thickness", "mm", t, t - 0.35, t + 0.35, {}, {}});
    truth(static_cast<Eigen::Index>(i)) = t + offset[i];
  }
  p.study_at = [drawn](const Eigen::VectorXd& v) {
    study::Study s = drawn;
    for (std::size_t i = 0; i < s.hinges.size(); ++i) s.hinges[i].thickness = v(static_cast<Eigen::Index>(i)) * 1e-3;
    return s;
  };
  study::CurveTarget c;
  c.name = "slider and palm over f_a";
  c.x = drawn.x_bar;
  for (const double fa : {10.0, 20.0, 30.0, 40.0, 50.0}) c.inputs.push_back(Eigen::Vector3d(0.0, 0.0, fa));
  c.columns = {{"slider", false, 0, 1.0}, {"link 2", false, 1, 1.0}, {"link 3", false, 2, 1.0},
               {"link 8", false, 7, 1.0}, {"link 9", false, 8, 1.0}, {"palm", false, 9, 1.0}};
  c.measured = Eigen::MatrixXd::Zero(5, 6);
  p.curves.push_back(c);
  // the printed gripper's readings (σ = 1: the residuals are the model), then the noise
  const Eigen::VectorXd model = study::calibration_residuals(p, truth);
  std::mt19937_64 rng(2026);
  std::normal_distribution<double> unit(0.0, 1.0);
  auto& curve = p.curves.front();
  curve.columns[0].sigma = 2e-6;
  for (std::size_t j = 1; j < 6; ++j) curve.columns[j].sigma = 0.03;
  for (Eigen::Index j = 0; j < 6; ++j)
    for (Eigen::Index i = 0; i < 5; ++i)
      curve.measured(i, j) = model(j * 5 + i) + curve.columns[static_cast<std::size_t>(j)].sigma * unit(rng);
  for (std::size_t i = 0; i < 7; ++i) {
    p.free[i].prior_mean = truth(static_cast<Eigen::Index>(i)) + 0.005 * unit(rng);
    p.free[i].prior_sigma = 0.005;
  }
  const auto r = study::calibrate(p);
  ASSERT_TRUE(r.converged) << r.message;
  double worst = 0.0, worst_micrometer = 0.0;
  for (Eigen::Index i = 0; i < 7; ++i) {
    const double error = r.values(i) - truth(i);
    worst = std::max(worst, std::abs(error));
    worst_micrometer = std::max(worst_micrometer, std::abs(*p.free[static_cast<std::size_t>(i)].prior_mean - truth(i)));
    EXPECT_LT(std::abs(error), 0.02) << p.free[static_cast<std::size_t>(i)].key;
    EXPECT_LT(std::abs(error), 3.0 * r.std_errors(i)) << p.free[static_cast<std::size_t>(i)].key << " ± " << r.std_errors(i);
    RecordProperty("se_" + std::to_string(i + 1), std::to_string(r.std_errors(i)));
  }
  // the sensors pin the leaf that moves the gripper most (hinge 1's: 1.7 µm against the
  // micrometer's 5); those of hinges 4 and 6, which turn 1.5° and 1.1° in the grasp, stay at it
  EXPECT_LT(r.std_errors(0), 0.5 * 0.005);
  RecordProperty("worst_error_mm", std::to_string(worst));
  RecordProperty("worst_micrometer_error_mm", std::to_string(worst_micrometer));
  RecordProperty("iterations", std::to_string(r.iterations));
}

TEST(PrintedCalibration, EveryLeafOfAPrintIsRecoveredFromItsMeasuredThicknesses) {
  // all 21 leaves of the thesis gripper off the drawing by ±0.1–0.3 mm, each read twice by a
  // micrometer (σ 10 µm): the 21 leaf offsets, fitted through the study (every hinge's FEM with
  // its own leaves), recovered within 0.02 mm and 3 standard errors, each error σ/√2
  const study::Study drawn = thesis();
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> size(0.1, 0.3);
  std::bernoulli_distribution sign(0.5);
  std::normal_distribution<double> noise(0.0, 0.01);
  study::CalibrationProblem p;
  study::ThicknessTarget readings;
  readings.name = "micrometer";
  Eigen::VectorXd truth(21);
  for (std::size_t i = 0; i < 7; ++i)
    for (int leaf = 1; leaf <= 3; ++leaf) {
      const auto k = static_cast<Eigen::Index>(3 * i + static_cast<std::size_t>(leaf) - 1);
      truth(k) = (sign(rng) ? 1.0 : -1.0) * size(rng);
      p.free.push_back({fmt::format("hinges[{}].leaf_offsets[{}]", drawn.hinges[i].id, leaf), "mm", 0.0, -0.35, 0.35, {}, {}});
      for (int reading = 0; reading < 2; ++reading)
        readings.readings.push_back({drawn.hinges[i].id, leaf, (drawn.hinges[i].thickness * 1e3 + truth(k) + noise(rng)) * 1e-3, 1e-5});
    }
  p.thicknesses.push_back(readings);
  p.study_at = [drawn](const Eigen::VectorXd& v) {
    study::Study s = drawn;
    for (std::size_t i = 0; i < s.hinges.size(); ++i)
      for (std::size_t leaf = 0; leaf < 3; ++leaf) s.hinges[i].leaf_offsets[leaf] = v(static_cast<Eigen::Index>(3 * i + leaf)) * 1e-3;
    return s;
  };
  const auto r = study::calibrate(p);
  ASSERT_TRUE(r.converged) << r.message;
  double worst = 0.0;
  for (Eigen::Index k = 0; k < 21; ++k) {
    const double error = r.values(k) - truth(k);
    worst = std::max(worst, std::abs(error));
    EXPECT_LT(std::abs(error), 0.02) << p.free[static_cast<std::size_t>(k)].key;
    EXPECT_LT(std::abs(error), 3.0 * r.std_errors(k)) << p.free[static_cast<std::size_t>(k)].key << " ± " << r.std_errors(k);
    EXPECT_NEAR(r.std_errors(k), 0.01 / std::sqrt(2.0), 1e-9) << p.free[static_cast<std::size_t>(k)].key;
  }
  RecordProperty("worst_error_mm", std::to_string(worst));
  RecordProperty("iterations", std::to_string(r.iterations));
}

TEST(Tolerance, ASweepCaseCountsItsBrokenDesignRulesAndHoldsAsItsPrintsDo) {
  study::Study s = thesis();
  s.manufacturing = study::manufacturing_preset("sls-pa12-feature");
  study::SweepOptions o;
  o.metrics = {"design_rules", "printed_held"};
  study::HingeCache cache;
  const auto c = study::run_sweep_case(s, o, cache);
  ASSERT_TRUE(c.error.empty()) << c.error;
  study::ToleranceOptions t;
  t.instances = 50;
  t.objects = 20;
  t.threads = 1;
  EXPECT_EQ(study::metric(c, "design_rule_violations [count]"), 10.0);  // hinges 3, 6, 7's leaves and every gap
  EXPECT_EQ(study::metric(c, "printed_held [%]"), 100.0 * study::tolerance_study(s, t).p_held);
  EXPECT_EQ(study::ranking("printed_held [%]"), true);
  EXPECT_EQ(study::ranking("design_rule_violations [count]"), false);
  s.manufacturing.reset();
  const auto without = study::run_sweep_case(s, o, cache);
  EXPECT_EQ(without.error, "metrics: \"printed_held\" is not valid; needs a [manufacturing] table in the study (docs/manufacturing.md)");
  EXPECT_EQ(without.exit_code, 1);  // no classify given: the command line's maps it to 3
}
