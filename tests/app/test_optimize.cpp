// `flexgrip optimize` end to end: a small optimisation of the thesis gripper improves the pull-out
// force with every constraint met, no neighbour is better and feasible, the optimised study
// reads back and `flexgrip control` on it gives the reported optimum; the corpus of bad
// optimisations (one line, exit 3 or 5, nothing written); the optimised thesis gripper's hinges
// against the range their models are fitted over.
#include "tests/app/cli_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using flexgrip::test::corpus_rows;
using flexgrip::test::run;
using flexgrip::test::slurp;
using flexgrip::test::temp_path;
using flexgrip::test::write;
using json = nlohmann::json;

TEST(Optimize, TwoHingesOfTheThesisGripperGiveMorePullOutWithEveryConstraintMet) {
  const fs::path file = temp_path("optimize-two.toml"), out = temp_path("optimize-two-out"), study = temp_path("optimize-two-study.toml");
  write(file, "[optimize]\nhinges = [3, 7]\ngeometry = [\"length\", \"thickness\"]\ngrasp_samples = 50\n");
  const auto r = run("--out " + out.string() + " --json optimize --optimize " + file.string() + " --study-out " + study.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  const double before = j["start"]["pull_out"], after = j["optimised"]["pull_out"];
  EXPECT_GT(after, before * 1.01) << "the optimiser moved nothing";
  for (const auto& c : j["optimised"]["constraints"]) EXPECT_GE(c["margin"].get<double>(), 0.0) << c["name"];
  EXPECT_GE(j["optimised"]["held"].get<double>(), 0.95);
  EXPECT_EQ(j["variables"].size(), 4u);
  // the bounds hold, the thickness above the printable minimum
  for (std::size_t i = 0; i < 4; ++i) {
    const double v = j["optimised"]["values"][i];
    EXPECT_GE(v, j["variables"][i]["lower"].get<double>());
    EXPECT_LE(v, j["variables"][i]["upper"].get<double>());
  }
  EXPECT_GE(j["variables"][1]["lower"].get<double>(), 0.7);  // mm
  // the sweep around the optimum: each value ± 1 % of its range (one side at a bound), none
  // better and feasible
  EXPECT_GE(j["neighbours"].get<int>(), 4);
  EXPECT_EQ(j["better_neighbours"], 0);
  EXPECT_LE(j["neighbours"].get<int>(), 8);
  // the optimised study is the user's file with the values in place: the control law on its
  // regenerated BLM gives the optimum the optimiser reported
  const auto c = run("--study " + study.string() + " --dataset regenerated --json control --sensors 2,8,10");
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NEAR(json::parse(c.out)["external_force"].get<double>(), after, 1e-9 * after);
  EXPECT_EQ(slurp(out / "optimized.toml"), slurp(study));
  EXPECT_TRUE(fs::exists(out / "optimize.md"));
}

TEST(Optimize, TheOptimisedGrippersHingesStayInTheirFitAndAreNamedWhenTheFitIsNarrower) {
  // the optimiser's operating point: the whole default optimisation (21 hinge sizes) turns the
  // link-crank hinges past 20 deg in the grasp check. Within the default +-30 deg fit nothing is
  // said; fitted over +-20 deg (the stroke when the optimised design was found to leave its fit)
  // the blm command names every hinge beyond, on stderr and in its JSON
  constexpr double deg = std::numbers::pi / 180.0;
  const fs::path out = temp_path("optimize-all-out"), study = temp_path("optimize-all-study.toml");
  const auto o = run("--quiet --out " + out.string() + " --json optimize --study-out " + study.string());
  ASSERT_EQ(o.code, 0) << o.err;
  const auto wide = run("--quiet --study " + study.string() + " --json blm");
  ASSERT_EQ(wide.code, 0) << wide.err;
  EXPECT_EQ(wide.err, "");
  const json g = json::parse(wide.out)["grasp_check"];
  EXPECT_TRUE(g["beyond_fit"].empty()) << g;
  const double most = std::abs(g["most_deflected"]["deflection"].get<double>());
  EXPECT_GT(most, 20 * deg);
  EXPECT_LT(most, g["most_deflected"]["fitted_range"].get<double>());
  EXPECT_NEAR(g["most_deflected"]["fitted_range"].get<double>(), 30 * deg, 1e-12);
  const auto narrow = run("--quiet --study " + study.string() + " --set gripper.hinge_stroke=20deg --json blm");
  ASSERT_EQ(narrow.code, 0) << narrow.err;
  const json n = json::parse(narrow.out)["grasp_check"];
  ASSERT_FALSE(n["beyond_fit"].empty()) << n;
  EXPECT_GT(n["beyond_fit_samples"].get<int>(), 0);
  bool named = false;  // the hinge deflected most is among those named
  for (const auto& b : n["beyond_fit"]) {
    EXPECT_GT(std::abs(b["deflection"].get<double>()), b["fitted_range"].get<double>()) << b;
    EXPECT_NEAR(b["fitted_range"].get<double>(), 20 * deg, 1e-12) << b;
    named = named || b["hinge"] == n["most_deflected"]["hinge"];
  }
  EXPECT_TRUE(named) << n;
  EXPECT_EQ(std::count(narrow.err.begin(), narrow.err.end(), '\n'), 1) << narrow.err;
  const std::size_t count = n["beyond_fit"].size();  // (and the advice at the end of the line)
  EXPECT_NE(narrow.err.find(" (the largest over the samples); widen gripper.hinge_stroke\n"), std::string::npos) << narrow.err;
  EXPECT_EQ(narrow.err.rfind("flexgrip: warning: blm: in " + std::to_string(n["beyond_fit_samples"].get<int>()) + " of " +
                                 std::to_string(n["samples"].get<int>()) + " grasps of the grasp check under their chosen inputs " +
                                 std::to_string(count) + (count == 1 ? " hinge is" : " hinges are") + " deflected beyond the range",
                             0),
            0u)
      << narrow.err;
}

TEST(Optimize, BadInputCorpus) {
  for (const auto& f : corpus_rows("bad_optimizes", 4)) {
    const fs::path file = temp_path("bad-optimize-" + f[0] + ".toml");
    write(file, f[1] + "\n");
    const fs::path out = temp_path("bad-optimize-out-" + f[0]), study = temp_path("bad-optimize-study-" + f[0] + ".toml");
    const auto r = run("--out " + out.string() + " optimize --optimize " + file.string() + " --study-out " + study.string());
    EXPECT_EQ(r.code, std::stoi(f[2])) << f[0] << ": " << r.err;
    EXPECT_NE(r.err.find(f[3]), std::string::npos) << f[0] << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << f[0] << ": not one line: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << f[0] << ": wrote its output";
    EXPECT_FALSE(fs::exists(study)) << f[0] << ": wrote a study";
  }
}

TEST(Optimize, PlacedSensorsAreWrittenIntoTheStudyAndGiveTheReportedOptimum) {
  // the geometry first, then the best-ranked 3 of the 10 candidates on the optimised design's BLM
  const fs::path file = temp_path("optimize-place.toml"), study = temp_path("optimize-place-study.toml");
  // with the actuator's upper limit as a further value (any study value by its --set key)
  write(file,
        "[optimize]\nhinges = [3]\ngeometry = [\"thickness\"]\nsensors = \"place\"\ngrasp_samples = 50\n\n[[optimize.variables]]\n"
        "key = \"inputs.actuator_range[2]\"\nmin = \"30 N\"\nmax = \"100 N\"\n");
  const auto r = run("--json optimize --optimize " + file.string() + " --study-out " + study.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  const auto placed = j["optimised"]["sensors"].get<std::vector<int>>();
  ASSERT_EQ(placed.size(), 3u);
  EXPECT_NE(placed, (std::vector<int>{2, 8, 10})) << "the thesis's sensors are not the best on the thinner hinge";
  EXPECT_EQ(j["better_neighbours"], 0);
  ASSERT_EQ(j["variables"].size(), 2u);
  EXPECT_EQ(j["variables"][1]["key"], "inputs.actuator_range[2]");
  EXPECT_EQ(j["variables"][1]["unit"], "N");
  const double fa_max = j["optimised"]["values"][1];
  EXPECT_GE(fa_max, 30.0);
  EXPECT_LE(fa_max, 100.0);
  EXPECT_LE(j["optimised"]["actuator_force"].get<double>(), fa_max + 1e-9);  // the control law keeps within the range
  const std::string text = slurp(study);
  const std::string list =
      "best_sensors = [" + std::to_string(placed[0]) + ", " + std::to_string(placed[1]) + ", " + std::to_string(placed[2]) + "]";
  EXPECT_NE(text.find(list), std::string::npos) << text;
  // `flexgrip control` on the written study (its best_sensors) gives the optimum
  const auto c = run("--study " + study.string() + " --json control");
  ASSERT_EQ(c.code, 0) << c.err;
  const double after = j["optimised"]["pull_out"];
  EXPECT_NEAR(json::parse(c.out)["external_force"].get<double>(), after, 1e-9 * after);
  EXPECT_GT(after, j["start"]["pull_out"].get<double>());
}
