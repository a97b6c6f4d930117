// `flexgrip calibrate` end to end: a synthetic round trip (known values perturbed, data made from
// them with noise, the fit from the wrong start recovers them within their standard errors), the
// calibrated study read back, and the corpus of bad calibrations (one line, exit 3).
#include "tests/app/cli_support.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using flexgrip::test::corpus_rows;
using flexgrip::test::edited_study;
using flexgrip::test::run;
using flexgrip::test::slurp;
using flexgrip::test::temp_path;
using flexgrip::test::write;
using json = nlohmann::json;

namespace {

/// `text` with its one `find` replaced (the test fails when it is missing).
std::string replaced(std::string text, const std::string& find, const std::string& by) {
  const auto at = text.find(find);
  EXPECT_NE(at, std::string::npos) << find;
  if (at != std::string::npos) text.replace(at, find.size(), by);
  return text;
}

/// A deterministic noise sequence in [-1, 1] (a linear congruential generator: the data of the
/// round trip are the same on every machine).
struct Noise {
  unsigned long long state = 12345;
  double next() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / static_cast<double>(1ULL << 53) * 2.0 - 1.0;
  }
};

const char* calibrate_table = R"(
[calibrate]
max_iterations = 20

[[calibrate.free]]
key = "gripper.contact_stiffness"
min = "1 N/mm"
max = "10 N/mm"

[[calibrate.data]]
kind = "curves"
file = "@DATA@/palm_curve.csv"
object = "nominal"
)";

/// One CSV row with every digit.
std::string fmt_row(double a, double b, double c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.17g, %.17g, %.17g\n", a, b, c);
  return buf;
}

/// The regenerated BLM of the study at `truth` with noise on f̄, J_f, L_f and J_s (`noisy(v, the
/// matrix's Frobenius norm)`), written to `out`; the entry count of each matrix.
template <class Noisy>
std::map<std::string, double> write_noisy_dataset(const fs::path& truth, const fs::path& out, Noisy& noisy) {
  std::map<std::string, double> entries;
  const auto d = run("--study " + truth.string() + " --dataset regenerated --json dataset");
  EXPECT_EQ(d.code, 0) << d.err;
  json dataset = json::parse(d.out);
  for (const char* m : {"f_bar", "J_f", "L_f", "J_s"}) {
    double norm = 0.0;
    for (const auto& row : dataset[m])
      if (row.is_number())
        norm += row.get<double>() * row.get<double>(), ++entries[m];
      else
        for (const auto& v : row) norm += v.get<double>() * v.get<double>(), ++entries[m];
    norm = std::sqrt(norm);
    for (auto& row : dataset[m])
      if (row.is_number())
        row = noisy(row.get<double>(), norm);
      else
        for (auto& v : row) v = noisy(v.get<double>(), norm);
  }
  write(out, dataset.dump(2));
  return entries;
}

/// Each fitted value of the report `j` within 3 standard errors of its true value (each error
/// positive and below 5 % of the value: the data determine it), and most of the way there from
/// the wrong start.
void expect_recovered(const json& j, const std::vector<double>& truth) {
  ASSERT_EQ(j["free"].size(), truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& f = j["free"][i];
    const double fitted = f["fitted"].get<double>(), se = f["std_error"].get<double>();
    EXPECT_GT(se, 0.0) << f["key"];
    EXPECT_LT(se, 0.05 * truth[i]) << f["key"] << ": the data should determine it";
    EXPECT_LE(std::abs(fitted - truth[i]), 3.0 * se) << f["key"] << " fitted " << fitted << " ± " << se;
    EXPECT_LT(std::abs(fitted - truth[i]), 0.3 * std::abs(f["start"].get<double>() - truth[i])) << f["key"];
  }
}

}  // namespace

TEST(Calibrate, RecoversKnownValuesFromNoisyDataWithinTheirStandardErrors) {
  // the thesis gripper on Table VI springs (no FEM: the test stays quick); the "true" gripper has
  // a stiffer apple, a lower pivot and a longer distal lever than the study the fit starts from
  const std::string base = replaced(run("config").out, "hinge_model = \"fem\"", "hinge_model = \"table\"");
  const std::string truth = replaced(replaced(replaced(base, "contact_stiffness = \"2.6 N/mm\"", "contact_stiffness = \"4.2 N/mm\""),
                                              "pivot_above_contact = \"32 mm\"", "pivot_above_contact = \"29.5 mm\""),
                                     "distal_lever = \"5 mm\"", "distal_lever = \"6.5 mm\"");
  const fs::path truth_path = temp_path("calibrate-truth.toml");
  write(truth_path, truth);

  // The noise is what the fit's weighting assumes (every scaled residual alike, σ = 0.2 % of its
  // item's scale: the matrices' Frobenius norm, the curves' column RMS), so that the standard
  // errors are the real spread of the fitted values.
  constexpr double s = 0.002;
  Noise noise;
  auto noisy = [&](double v, double scale) { return v + s * std::sqrt(3.0) * scale * noise.next(); };

  // data 1: the true gripper's BLM matrices
  const fs::path dataset_path = temp_path("calibrate-data.json");
  const auto entries = write_noisy_dataset(truth_path, dataset_path, noisy);

  // data 2: its palm and left distal forces over f_a = 10..40 N
  std::vector<std::array<double, 3>> rows;
  for (const double fa : {10.0, 20.0, 30.0, 40.0}) {
    const auto p = run("--study " + truth_path.string() + " --json prbm --u \"0,0," + std::to_string(fa) + " N\"");
    ASSERT_EQ(p.code, 0) << p.err;
    const auto f = json::parse(p.out)["contact_forces"];
    rows.push_back({fa, f[4].get<double>(), f[1].get<double>()});
  }
  std::array<double, 3> rms{};
  for (const auto& r : rows)
    for (std::size_t k = 1; k < 3; ++k) rms[k] += r[k] * r[k] / static_cast<double>(rows.size());
  std::string csv = "f_a [N], palm [N], left distal [N]\n";
  for (const auto& r : rows) csv += fmt_row(r[0], noisy(r[1], std::sqrt(rms[1])), noisy(r[2], std::sqrt(rms[2])));
  const fs::path csv_path = temp_path("calibrate-curve.csv");
  write(csv_path, csv);

  const std::string study = base + R"(
[calibrate]
[[calibrate.free]]
key = "gripper.contact_stiffness"
min = "1 N/mm"
max = "10 N/mm"
[[calibrate.free]]
key = "gripper.pivot_above_contact"
min = "20 mm"
max = "40 mm"
[[calibrate.free]]
key = "gripper.distal_lever"
min = "2 mm"
max = "12 mm"
[[calibrate.data]]
kind = "matrices"
file = ")" + dataset_path.string() +
                            R"("
[[calibrate.data]]
kind = "curves"
file = "calibrate-curve.csv"
)";
  const fs::path study_path = temp_path("calibrate-start.toml");
  write(study_path, study);
  const fs::path out_study = temp_path("calibrate-fitted.toml");
  const auto r = run("--study " + study_path.string() + " --json calibrate --study-out " + out_study.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["converged"].get<bool>()) << j["message"];
  // every Jacobian of the fit from the PRBM's implicit derivatives (none fell back to re-solving)
  EXPECT_EQ(j["derivatives"], "implicit");
  EXPECT_GT(j["jacobians"].get<int>(), 0);
  EXPECT_EQ(j["difference_jacobians"].get<int>(), 0);
  expect_recovered(j, {4.2, 29.5, 6.5});
  // every data item fits better than at the start; the matrices down to their noise, whose
  // relative Frobenius norm is s·√entries
  for (const auto& m : j["misfits"]) {
    EXPECT_LT(m["after"].get<double>(), m["before"].get<double>()) << m["data"];
    if (m["measure"] == "relative Frobenius") {
      EXPECT_LT(m["after"].get<double>(), 1.2 * s * std::sqrt(entries.at(m["data"].get<std::string>()))) << m["data"];
    }
  }
  EXPECT_TRUE(j["undetermined"].empty());

  // the calibrated study is the user's file with the fitted values in place, and it runs
  const std::string fitted_text = slurp(out_study);
  EXPECT_NE(fitted_text.find("# normal spring of a contact (the apple's compliance)"), std::string::npos) << "comments kept";
  EXPECT_EQ(fitted_text.find("contact_stiffness = \"2.6 N/mm\""), std::string::npos);
  const auto again = run("--study " + out_study.string() + " --json prbm");
  ASSERT_EQ(again.code, 0) << again.err;
  const auto truth_forces = json::parse(run("--study " + truth_path.string() + " --json prbm").out)["contact_forces"];
  const auto fitted_forces = json::parse(again.out)["contact_forces"];
  for (std::size_t i = 0; i < 5; ++i)
    EXPECT_NEAR(fitted_forces[i].get<double>(), truth_forces[i].get<double>(), 0.02 * truth_forces[i].get<double>()) << i;
}

TEST(Calibrate, AValueTheDataDoNotDetermineHasNoStandardError) {
  // the object's mass moves no contact force or reading of the palm curve
  const std::string data = std::string(FLEXGRIP_TEST_SOURCE) + "/app/calibration";
  const std::string table = replaced(replaced(calibrate_table, "@DATA@", data), "[[calibrate.data]]",
                                     "[[calibrate.free]]\nkey = \"object.mass\"\nmin = \"0.1 kg\"\nmax = \"0.3 kg\"\n\n[[calibrate.data]]");
  const fs::path study = temp_path("calibrate-undetermined.toml"), out = temp_path("calibrate-undetermined.out.toml");
  write(study, run("config").out + table);
  const auto r = run("--json --study " + study.string() + " calibrate --study-out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["undetermined"], json::array({"object.mass"}));
  ASSERT_EQ(j["free"].size(), 2u);
  EXPECT_TRUE(j["free"][1]["std_error"].is_null());
  EXPECT_TRUE(j["free"][1]["std_error_si"].is_null());
  EXPECT_GT(j["free"][0]["std_error"].get<double>(), 0.0);  // the contact stiffness keeps its own
  const auto text = run("--study " + study.string() + " calibrate --study-out " + out.string());
  EXPECT_TRUE(std::regex_search(text.out, std::regex(R"(\| object\.mass +\| +0\.15 \| +0\.15 \| +— \| \[0\.1, 0\.3\] \| kg +\| not )"
                                                     R"(determined by the data \|)")))
      << text.out;
}

TEST(Calibrate, BadInputCorpus) {
  const std::string data = std::string(FLEXGRIP_TEST_SOURCE) + "/app/calibration";
  const std::string base = replaced(run("config").out + calibrate_table, "@DATA@", data);
  const auto rows = corpus_rows("bad_calibrations", 5);
  for (const auto& f : rows) {
    std::string find_text = f[1], replace_text = f[2];
    for (auto* s : {&find_text, &replace_text})
      for (auto p = s->find("@DATA@"); p != std::string::npos; p = s->find("@DATA@")) s->replace(p, 6, data);
    const auto r = run("--study " + edited_study(base, "calibrate-" + f[0], find_text, replace_text).string() + " calibrate");
    EXPECT_EQ(r.code, std::stoi(f[3])) << f[0] << ": " << r.err;
    EXPECT_NE(r.err.find(f[4]), std::string::npos) << f[0] << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << f[0] << ": not one line: " << r.err;
    EXPECT_TRUE(r.out.empty()) << f[0] << ": wrote to stdout: " << r.out;
    EXPECT_EQ(r.err.find("CANARY"), std::string::npos) << f[0] << ": quotes another file's contents: " << r.err;
  }
  EXPECT_GE(rows.size(), 31u);
  // a study without a [calibrate] table
  const auto none = run("calibrate");
  EXPECT_EQ(none.code, 3);
  EXPECT_NE(none.err.find("calibrate: missing; a study to calibrate needs a [calibrate] table"), std::string::npos) << none.err;
}

namespace {

/// Whether the palm (contact 5) of the default gripper is closed at f_e,y = fy and f_a = fa (N).
bool palm_closed(double fy, double fa) {
  const auto r = run("--json prbm --u \"0," + std::to_string(fy) + "," + std::to_string(fa) + " N\"");
  EXPECT_EQ(r.code, 0) << r.err;
  return json::parse(r.out)["in_contact"][4].get<bool>();
}

}  // namespace

TEST(Validation, PullOutAndPalmOnsetAgreeWithThePrbmEitherSide) {
  // the frictionless release at f_a = 20 N: the palm holds 0.01 N below it and lets go above
  const auto p = run("--json pullout --fa \"20 N\" --friction 0");
  ASSERT_EQ(p.code, 0) << p.err;
  const double release = json::parse(p.out)["points"][0]["frictionless"].get<double>();
  ASSERT_GT(release, 0.5);
  EXPECT_TRUE(palm_closed(release - 0.01, 20.0));
  EXPECT_FALSE(palm_closed(release + 0.01, 20.0));
  // the palm onset of the nominal object: open 0.05 N below, closed 0.05 N above
  const auto v = run("--json validate");
  ASSERT_EQ(v.code, 0) << v.err;
  const auto j = json::parse(v.out);
  const double onset = j["palm_onsets"][0]["actuator_force"].get<double>();
  ASSERT_GT(onset, 1.0);
  EXPECT_FALSE(palm_closed(0.0, onset - 0.05));
  EXPECT_TRUE(palm_closed(0.0, onset + 0.05));
  EXPECT_FALSE(j["palm_onsets"][0]["closed_at_start"].get<bool>());
  // variations 1 and 2 are placed 1 mm into the palm: closed at the scan's start by the object
  // support spring alone, the contact and the support in series, k_c·k_s/(k_c + k_s) × 1 mm —
  // a preload, not an onset. Variation 2's palm then opens as the fingers close and closes again
  // at its onset (it was reported "closed at 0.5 N")
  const double kc = 2600.0, ks = 200.0;
  for (std::size_t k = 1; k < 3; ++k) {
    EXPECT_TRUE(j["palm_onsets"][k]["closed_at_start"].get<bool>()) << k;
    EXPECT_NEAR(j["palm_onsets"][k]["preload"].get<double>(), kc * ks / (kc + ks) * 1e-3, 1e-3 * kc * ks / (kc + ks) * 1e-3) << k;
  }
  EXPECT_GT(j["palm_onsets"][2]["actuator_force"].get<double>(), 5.0);
  EXPECT_LT(j["palm_onsets"][2]["actuator_force"].get<double>(), 60.0);
  // Table IV on the default gripper: the control law is feasible for all three objects and the
  // PRBM under its inputs keeps every reported force within the bound
  ASSERT_EQ(j["control_experiments"].size(), 3u);
  for (const auto& e : j["control_experiments"]) {
    EXPECT_TRUE(e["feasible"].get<bool>() && e["converged"].get<bool>()) << e["object"];
    for (std::size_t k = 2; k < 5; ++k) EXPECT_LE(e["flexgrip"][k].get<double>(), 15.35) << e["object"];
  }
  // Fig. 15: μ fitted to the 2 N gap at 20 N reproduces it there
  const auto& first = j["pull_out"]["points"][0];
  EXPECT_NEAR(first["path"].get<double>() - first["frictionless"].get<double>(), 2.0, 0.01);
}

TEST(Validation, BadPullOutOptionsSayWhatIsValid) {
  const auto a = run("pullout --fa \"10,x N\"");
  EXPECT_EQ(a.code, 3);
  EXPECT_NE(a.err.find("--fa"), std::string::npos) << a.err;
  const auto b = run("pullout --match-gap \"2 N\"");
  EXPECT_EQ(b.code, 3);
  EXPECT_EQ(b.err, "flexgrip: error: --match-gap: \"2 N\" is not valid; expected \"GAP at F_A\", e.g. \"2 N at 20 N\" (thesis Fig. 15)\n");
  const auto c = run("pullout --fa \"150 N\"");
  EXPECT_EQ(c.code, 3);
  EXPECT_NE(c.err.find(
                "pullout: f_a: 150 N is not valid; expected actuator forces above the path's start (2 N) within the study's range 0–100 N"),
            std::string::npos)
      << c.err;
  const auto d = run("pullout --friction 3");
  EXPECT_EQ(d.code, 3);
  EXPECT_EQ(d.err, "flexgrip: error: --friction: 3 is not valid; expected a Coulomb coefficient in [0, 2]\n");
}

TEST(Calibrate, TheThesisExamplesStartWhereTheDefaultIsAndTheirFirstStepsLowerTheCost) {
  // examples/calibrate-thesis*.toml are the embedded default plus a [calibrate] table: their
  // start misfit is the default gripper's against Appendix C, and a few steps lower it
  const json regenerated = json::parse(run("--dataset regenerated --json dataset").out);
  const json thesis = json::parse(run("--dataset thesis --json dataset").out);
  for (const char* name : {"calibrate-thesis", "calibrate-thesis-lengths"}) {
    const std::string study = std::string(FLEXGRIP_TEST_SOURCE) + "/../examples/" + name + ".toml";
    const fs::path out = temp_path(std::string(name) + "-3.toml");
    const auto r = run("--study " + study + " --json calibrate --max-iterations 3 --study-out " + out.string());
    ASSERT_EQ(r.code, 0) << name << ": " << r.err;
    EXPECT_NE(r.err.find("stopped before converging after 3 iterations"), std::string::npos) << r.err;
    const json j = json::parse(r.out);
    EXPECT_LT(j["cost_after"].get<double>(), 0.9 * j["cost_before"].get<double>()) << name;
    // the start's f̄ misfit per contact is the default's regenerated f̄ against Appendix C's
    const auto& f = j["misfits"][0];
    ASSERT_EQ(f["data"], "f_bar");
    for (std::size_t i = 0; i < 5; ++i)
      EXPECT_NEAR(f["entries_before"][i].get<double>(), regenerated["f_bar"][i].get<double>() / thesis["f_bar"][i].get<double>() - 1.0,
                  1e-9)
          << name << " contact " << i + 1;
  }
}

TEST(Calibrate, RecoversTheFrictionCoefficientFromPullOutForces) {
  // the "true" gripper (Table VI springs) has μ = 0.15; its path-model pull-out at f_a = 8 and
  // 10 N is the data; the fit starts from μ = 0.14 and recovers 0.15
  const std::string base = replaced(run("config").out, "hinge_model = \"fem\"", "hinge_model = \"table\"");
  const fs::path truth = temp_path("mu-truth.toml");
  write(truth, replaced(base, "friction = 0.0 ", "friction = 0.15 "));
  const auto p = run("--study " + truth.string() + " --json pullout --fa \"8,10 N\"");
  ASSERT_EQ(p.code, 0) << p.err;
  std::string csv = "f_a [N], pullout [N]\n";
  const json points = json::parse(p.out)["points"];  // held: a temporary's member would dangle in the loop
  for (const auto& pt : points)
    csv += json(pt["actuator_force"].get<double>()).dump() + ", " + json(pt["path"].get<double>()).dump() + "\n";
  write(temp_path("mu-pullout.csv"), csv);
  const fs::path study = temp_path("mu-start.toml");
  write(study, replaced(base, "friction = 0.0 ", "friction = 0.14 ") + R"(
[calibrate]
[[calibrate.free]]
key = "gripper.friction"
min = 0.01
max = 0.5
[[calibrate.data]]
kind = "pullout"
file = "mu-pullout.csv"
)");
  const auto r = run("--study " + study.string() + " --json calibrate --max-iterations 4 --study-out " + temp_path("mu-fit.toml").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_NEAR(j["free"][0]["fitted"].get<double>(), 0.15, 1e-4);
  EXPECT_LT(j["misfits"][0]["after"].get<double>(), 1e-3 * j["misfits"][0]["before"].get<double>());
}

TEST(Calibrate, RecoversAMechanismsSpringContactStiffnessAndJawPositionFromItsMatrices) {
  // examples/parallel-jaw.toml, a [mechanism] gripper: its parallelogram springs, the object's
  // stiffness and one jaw face's x moved, fitted back from noisy regenerated matrices
  const std::string base = slurp(fs::path(FLEXGRIP_TEST_SOURCE) / ".." / "examples" / "parallel-jaw.toml");
  const std::string truth = replaced(replaced(replaced(base, "stiffness = \"0.1 N*m\"", "stiffness = \"0.13 N*m\""),
                                              "contact_stiffness = \"3 N/mm\"", "contact_stiffness = \"4 N/mm\""),
                                     "point = { unit = \"mm\", values = [35, -100] }", "point = { unit = \"mm\", values = [36, -100] }");
  const fs::path truth_path = temp_path("calibrate-jaw-truth.toml");
  write(truth_path, truth);
  constexpr double s = 0.002;
  Noise noise;
  auto noisy = [&](double v, double scale) { return v + s * std::sqrt(3.0) * scale * noise.next(); };
  const fs::path dataset_path = temp_path("calibrate-jaw-data.json");
  (void)write_noisy_dataset(truth_path, dataset_path, noisy);
  const fs::path study_path = temp_path("calibrate-jaw-start.toml");
  write(study_path, base + R"(
[calibrate]
[[calibrate.free]]
key = "springs[1].stiffness"
min = "0.05 N*m"
max = "0.3 N*m"
[[calibrate.free]]
key = "gripper.contact_stiffness"
min = "1 N/mm"
max = "10 N/mm"
[[calibrate.free]]
key = "mechanism.contacts[right jaw].point[1]"
min = "30 mm"
max = "40 mm"
[[calibrate.data]]
kind = "matrices"
file = ")" + dataset_path.string() +
                        "\"\n");
  const auto r = run("--study " + study_path.string() + " --json calibrate --study-out " + temp_path("calibrate-jaw-fitted.toml").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["converged"].get<bool>()) << j["message"];
  EXPECT_EQ(j["difference_jacobians"].get<int>(), 0);
  expect_recovered(j, {0.13, 4.0, 36.0});
}

TEST(Calibrate, MeasuredLeavesOfAPrintAreFittedAndWrittenBackAsLeafOffsets) {
  // hinge 3 printed with its leaves 0.1 mm thicker, 0.2 mm thinner and 0.25 mm thicker than its
  // 0.79 mm; a micrometer reads each leaf twice (σ 10 µm). The fit of the three leaf offsets to
  // the readings alone is their mean less the drawing, with standard error σ/√2, and the
  // calibrated study reads back with those leaves.
  const fs::path dir = temp_path("calibrate-leaves");
  fs::create_directories(dir);
  const double truth[3] = {0.1, -0.2, 0.25}, sigma = 0.01;
  Noise noise;
  std::string csv = "hinge, leaf, thickness [mm], sigma [mm]  # a micrometer, two readings a leaf\n";
  double mean[3] = {0.0, 0.0, 0.0};
  for (int leaf = 1; leaf <= 3; ++leaf)
    for (int k = 0; k < 2; ++k) {
      const double t = 0.79 + truth[leaf - 1] + sigma * noise.next();
      mean[leaf - 1] += t / 2.0;
      char row[96];
      std::snprintf(row, sizeof row, "3, %d, %.17g, %g\n", leaf, t, sigma);
      csv += row;
    }
  write(dir / "leaves.csv", csv);
  std::string table = "\n[calibrate]\nmax_iterations = 20\n";
  for (int leaf = 1; leaf <= 3; ++leaf)
    table +=
        "\n[[calibrate.free]]\nkey = \"hinges[3].leaf_offsets[" + std::to_string(leaf) + "]\"\nmin = \"-0.35 mm\"\nmax = \"0.35 mm\"\n";
  table += "\n[[calibrate.data]]\nkind = \"thickness\"\nfile = \"leaves.csv\"\n";
  const std::string study_text =
      replaced(run("config").out, "id = 3\n", "id = 3\nleaf_offsets = { unit = \"mm\", values = [0, 0, 0] }\n") + table;
  const fs::path study = dir / "study.toml", out = dir / "printed.toml";
  write(study, study_text);
  const auto r = run("--json --study " + study.string() + " calibrate --study-out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["free"].size(), 3u);
  EXPECT_EQ(j["std_errors_from"], "stated sigmas");
  for (std::size_t i = 0; i < 3; ++i) {
    const double fitted = j["free"][i]["fitted"].get<double>(), se = j["free"][i]["std_error"].get<double>();
    EXPECT_NEAR(fitted, mean[i] - 0.79, 1e-6) << "leaf " << i + 1;
    EXPECT_NEAR(std::abs(fitted - truth[i]), 0.0, 0.02) << "leaf " << i + 1;
    EXPECT_LT(std::abs(fitted - truth[i]), 3.0 * se) << "leaf " << i + 1;
    EXPECT_NEAR(se, sigma / std::sqrt(2.0), 1e-6) << "leaf " << i + 1;
  }
  // the printed study's hinge 3 has those leaves, and its FEM meshes them
  const auto hinges = run("--json --study " + out.string() + " hinges --hinge 3 --intervals 1 --max-angle 1deg");
  ASSERT_EQ(hinges.code, 0) << hinges.err;
  const double k0 = json::parse(hinges.out)["hinges"][0]["small_angle_stiffness"].get<double>();
  const double formula = json::parse(hinges.out)["hinges"][0]["formula_stiffness"].get<double>();
  double t3 = 0.0;  // Σ wᵢ tᵢ³ / Σ wᵢ of the fitted leaves, mm³
  for (std::size_t i = 0; i < 3; ++i) t3 += (i == 0 ? 0.5 : 0.25) * std::pow(0.79 + j["free"][i]["fitted"].get<double>(), 3);
  EXPECT_NEAR(formula, 1.42e9 * 39e-3 * t3 * 1e-9 / (12 * 22e-3), 1e-9 * formula);
  EXPECT_NEAR(k0 / formula, 1.0, 0.01);
}

TEST(Calibrate, TableIvIsADataKindWhoseResidualsAreTheValidationsDifferences) {
  // `kind = "table-iv"`: the control law on the study's own BLM for the thesis's three objects,
  // against the measured Table IV; its residuals before the fit are what `flexgrip validate`
  // reports, model − measured for each of the 15 values
  const auto v = run("--json validate");
  ASSERT_EQ(v.code, 0) << v.err;
  std::vector<double> expected;
  const json validation = json::parse(v.out);
  for (const auto& e : validation["control_experiments"])
    for (std::size_t k = 0; k < 5; ++k) expected.push_back(e["flexgrip"][k].get<double>() - e["measured"][k].get<double>());
  const fs::path dir = temp_path("calibrate-table-iv");
  fs::create_directories(dir);
  write(dir / "study.toml", run("config").out +
                                "\n[calibrate]\nmax_iterations = 1\n\n[[calibrate.free]]\nkey = \"gripper.contact_stiffness\"\nmin = \"1 "
                                "N/mm\"\nmax = \"10 N/mm\"\n\n[[calibrate.data]]\nkind = \"table-iv\"\n");
  const auto r = run("--json --study " + (dir / "study.toml").string() + " calibrate --study-out " + (dir / "out.toml").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json misfit = json::parse(r.out)["misfits"][0];
  EXPECT_EQ(misfit["measure"], "RMS N");
  ASSERT_EQ(misfit["entries_before"].size(), 15u);
  double rms = 0.0;
  for (std::size_t i = 0; i < 15; ++i) {
    EXPECT_NEAR(misfit["entries_before"][i].get<double>(), expected[i], 1e-9) << misfit["entries"][i];
    rms += expected[i] * expected[i] / 15.0;
  }
  // docs/validation.md's 3.80 N as drawn
  EXPECT_NEAR(misfit["before"].get<double>(), std::sqrt(rms), 1e-9);
  EXPECT_NEAR(std::sqrt(rms), 3.80, 0.005);
}
