// `flexgrip sweep` end to end: every case equals the single run of its values, a rerun and a
// restarted sweep take what is cached, a failing case is recorded with its exit class, the MPI
// run's table equals the serial one, and the corpus of bad sweeps (one line, exit 3).
#include "tests/app/cli_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using flexgrip::test::corpus_rows;
using flexgrip::test::run;
using flexgrip::test::run_exe;
using flexgrip::test::slurp;
using flexgrip::test::table_study;
using flexgrip::test::table_sweep;
using flexgrip::test::temp_path;
using flexgrip::test::write;
using json = nlohmann::json;

TEST(Sweep, WithoutOutItPrintsTheSummaryAndWritesNoFile) {
  // the files and plots only where --out asks for them: run in an empty folder, nothing appears
  const fs::path here = temp_path("sweep-no-out"), cache = temp_path("sweep-no-out-cache");
  fs::remove_all(here);
  fs::create_directories(here);
  const fs::path sweep = table_sweep("sweep-no-out-grid", "\"2 N/mm\"");
  const auto r = run_exe(std::string("env -C ") + here.string() + " " + FLEXGRIP_EXE,
                         table_study() + "sweep --sweep " + sweep.string() + " --cache-dir " + cache.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("# Sweep of"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("give `--out DIR`"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("Files:"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_empty(here)) << fs::directory_iterator(here)->path();
}

TEST(Sweep, EveryCaseIsTheSingleRunOfItsValuesAndARerunTakesThemFromTheCache) {
  const std::string study = table_study();
  const fs::path sweep = table_sweep("sweep-grid", "\"2 N/mm\", \"4 N/mm\"");
  const fs::path out = temp_path("sweep-out"), cache = temp_path("sweep-cache");
  const std::string args = study + "--out " + out.string() + " --json sweep --sweep " + sweep.string() + " --cache-dir " + cache.string();
  const auto r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["cases"].size(), 4u);  // 2 × 2, the last parameter fastest
  EXPECT_EQ(j["failed"], 0);
  EXPECT_EQ(j["cached"], 0);
  const std::vector<std::pair<std::string, double>> expected{{"2 N/mm", 0.0}, {"2 N/mm", 0.2}, {"4 N/mm", 0.0}, {"4 N/mm", 0.2}};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& c = j["cases"][i];
    EXPECT_EQ(c["values"]["gripper.friction"].get<double>(), expected[i].second) << i;
    // the nominal contact forces (the BLM's f̄: frictionless whatever the friction) are those of
    // `flexgrip prbm` with the same stiffness set and no friction
    const auto p = run(study + "--set gripper.contact_stiffness=\"" + expected[i].first +
                       "\" --set gripper.friction=0 --dataset regenerated --json prbm");
    ASSERT_EQ(p.code, 0) << p.err;
    const json forces = json::parse(p.out)["contact_forces"];
    const std::vector<std::string> names{"1 left proximal", "2 left distal", "3 right proximal", "4 right distal", "5 palm"};
    for (std::size_t k = 0; k < 5; ++k)
      EXPECT_NEAR(c["metrics"]["f_bar[" + names[k] + "] [N]"].get<double>(), forces[k].get<double>(), 1e-9) << i << " " << k;
    EXPECT_GE(c["metrics"]["held [%]"].get<double>(), 0.0);
    EXPECT_GT(c["metrics"]["pull_out [N]"].get<double>(), 0.0);
  }
  // the apple's stiffness changes the grasp, the friction only the closed loop (held)
  EXPECT_NE(j["cases"][0]["metrics"]["f_bar[5 palm] [N]"], j["cases"][2]["metrics"]["f_bar[5 palm] [N]"]);
  EXPECT_EQ(j["cases"][0]["metrics"]["f_bar[5 palm] [N]"], j["cases"][1]["metrics"]["f_bar[5 palm] [N]"]);
  const std::string csv = slurp(out / "sweep.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "case,gripper.contact_stiffness [N/mm],gripper.friction,f_bar[1 left proximal] [N],f_bar[2 left distal] [N],"
            "f_bar[3 right proximal] [N],f_bar[4 right distal] [N],f_bar[5 palm] [N],held [%],pull_out [N],pull_out f_a [N],exit_code,"
            "error");
  EXPECT_TRUE(fs::exists(out / "sweep.md"));
  EXPECT_TRUE(fs::exists(out / "plots" / "pull_out-vs-gripper_contact_stiffness.png"));

  // a rerun takes every case from the cache, with the same table
  const auto again = run(args);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(json::parse(again.out)["cached"], 4);
  EXPECT_EQ(slurp(out / "sweep.csv"), csv);
  // a sweep killed half-way: two cases lost from the cache are solved again, the others not
  int removed = 0;
  for (const auto& e : fs::directory_iterator(cache / "sweep"))
    if (removed < 2 && fs::remove(e.path())) ++removed;
  ASSERT_EQ(removed, 2);
  const auto restarted = run(args);
  ASSERT_EQ(restarted.code, 0) << restarted.err;
  EXPECT_EQ(json::parse(restarted.out)["cached"], 2);
  EXPECT_EQ(slurp(out / "sweep.csv"), csv);
  // a study value --set outside the swept ones makes other cases
  const auto other = run(study + "--set object.mass=\"0.2 kg\" --out " + out.string() + " --json sweep --sweep " + sweep.string() +
                         " --cache-dir " + cache.string());
  ASSERT_EQ(other.code, 0) << other.err;
  EXPECT_EQ(json::parse(other.out)["cached"], 0);
}

TEST(Sweep, AFailingCaseIsRecordedWithItsExitClassAndTheSweepGoesOn) {
  const fs::path sweep = table_sweep("sweep-failing", "\"3 N/mm\", \"-1 N/mm\"");
  const fs::path out = temp_path("sweep-failing-out");
  const auto r = run(table_study() + "--out " + out.string() + " --json sweep --no-cache --sweep " + sweep.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["failed"], 2);
  for (std::size_t i = 2; i < 4; ++i) {
    EXPECT_EQ(j["cases"][i]["exit_code"], 3) << i;
    EXPECT_NE(j["cases"][i]["error"].get<std::string>().find("gripper.contact_stiffness: must be > 0 N/m"), std::string::npos)
        << j["cases"][i]["error"];
    EXPECT_TRUE(j["cases"][i]["metrics"]["held [%]"].is_null());
  }
  EXPECT_EQ(j["cases"][0]["exit_code"], 0);
  EXPECT_NE(slurp(out / "sweep.md").find("## Failed cases"), std::string::npos);
  // every case failing leaves a table of failures (and no Pareto front to draw), still exit 0
  const fs::path none = table_sweep("sweep-all-failing", "\"-1 N/mm\"", "pareto = [\"held\", \"pull_out\"]\n");
  const auto all =
      run(table_study() + "--out " + temp_path("sweep-all-failing-out").string() + " --json sweep --no-cache --sweep " + none.string());
  ASSERT_EQ(all.code, 0) << all.err;
  const json k = json::parse(all.out);
  EXPECT_EQ(k["failed"], 2);
  EXPECT_TRUE(k["pareto_front"].empty());
}

TEST(Sweep, RerunFailedSolvesAgainOnlyTheCasesThatFailed) {
  const fs::path sweep = table_sweep("sweep-rerun", "\"3 N/mm\", \"-1 N/mm\"");
  const std::string args =
      table_study() + "--quiet --json sweep --sweep " + sweep.string() + " --cache-dir " + temp_path("sweep-rerun-cache").string();
  auto r = run("--out " + temp_path("sweep-rerun-1").string() + " " + args);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("--out " + temp_path("sweep-rerun-2").string() + " " + args + " --rerun-failed");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["cached"], 2);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(j["cases"][i]["cached"].get<bool>(), i < 2) << i;
  EXPECT_EQ(j["failed"], 2);  // (the same input fails the same way)
}

TEST(Sweep, ARankThatStopsAnsweringLosesItsCaseToAnotherAndTheTableIsWhole) {
  const std::string study = table_study();
  const fs::path sweep = table_sweep("sweep-frozen", "\"2 N/mm\", \"4 N/mm\"", "case_timeout = \"2 s\"\n");
  const fs::path serial = temp_path("sweep-frozen-serial"), mpi = temp_path("sweep-frozen-mpi");
  auto r = run(study + "--quiet --out " + serial.string() + " sweep --no-cache --sweep " + sweep.string());
  ASSERT_EQ(r.code, 0) << r.err;
  // rank 1 stops answering on its first case (it waits for a signal, as a hung node would); rank 0
  // takes the case back after the 2 s time-out, finishes the sweep with rank 2 and ends the job
  ::setenv("FLEXGRIP_TEST_FREEZE_RANK", "1", 1);
  const auto t0 = std::chrono::steady_clock::now();
  r = run_exe("mpirun",
              "--allow-run-as-root --oversubscribe -np 3 " + std::string(FLEXGRIP_EXE) + " " + study + "--quiet --out " + mpi.string() +
                  " --json sweep --no-cache --sweep " + sweep.string(),
              60);
  ::unsetenv("FLEXGRIP_TEST_FREEZE_RANK");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(seconds, 30.0);
  EXPECT_NE(r.err.find("flexgrip: warning: sweep: rank 1 has not answered for 2 s (case "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("it gets no more cases, and case "), std::string::npos) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["failed"], 0);
  EXPECT_EQ(slurp(mpi / "sweep.csv"), slurp(serial / "sweep.csv"));
}

TEST(Sweep, AHingeThatDidNotChangeIsNotSolvedAgain) {
  // five thicknesses of hinge 3 with the FEM hinges: the six others are solved once, hinge 3 five times
  const fs::path sweep = temp_path("sweep-hinge.toml");
  write(sweep,  // the key as --set writes it, hinges.3 for hinges[3]
        "[sweep]\nmetrics = [\"K0\"]\n[[sweep.parameters]]\nkey = \"hinges.3.thickness\"\nmin = \"0.6 mm\"\nmax = \"1.0 mm\"\ncount = 5\n");
  const auto r = run("--out " + temp_path("sweep-hinge-out").string() + " --json sweep --no-cache --sweep " + sweep.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["hinges_solved"], 6 + 5);
  EXPECT_EQ(j["hinges_reused"], 5 * 7 - 11);
  // K0 of a leaf spring grows as t³: hinge 3's at 1.0 mm over 0.6 mm within 2 % of (1/0.6)³
  const double k06 = j["cases"][0]["metrics"]["K0[3] [N·m/rad]"].get<double>();
  const double k10 = j["cases"][4]["metrics"]["K0[3] [N·m/rad]"].get<double>();
  EXPECT_NEAR(k10 / k06, std::pow(1.0 / 0.6, 3), 0.02 * std::pow(1.0 / 0.6, 3));
  EXPECT_EQ(j["cases"][0]["metrics"]["K0[1] [N·m/rad]"], j["cases"][4]["metrics"]["K0[1] [N·m/rad]"]);
}

TEST(Sweep, SampledDesignsAreReproducibleAndTheMpiTableEqualsTheSerialOne) {
  const std::string study = table_study();
  const fs::path sweep = temp_path("sweep-sobol.toml");
  write(sweep,
        "[sweep]\ndesign = \"sobol\"\ncases = 6\nmetrics = [\"f_bar\", \"pull_out\"]\n[[sweep.parameters]]\nkey = "
        "\"gripper.contact_stiffness\"\nmin = \"2 N/mm\"\nmax = \"6 N/mm\"\n[[sweep.parameters]]\nkey = \"object.mass\"\n"
        "distribution = \"normal\"\nmean = \"150 g\"\nsigma = \"10 g\"\n");
  const fs::path serial = temp_path("sweep-serial"), threads = temp_path("sweep-threads"), mpi = temp_path("sweep-mpi");
  auto r = run(study + "--out " + serial.string() + " --json sweep --no-cache --threads 1 --sweep " + sweep.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  // GSL's Sobol sequence in 2-D starts (½, ½), (¾, ¼), (¼, ¾): the stiffness at 2 + 4u N/mm, the
  // mass (in the study's kg) at the normal quantile of u
  const std::vector<std::pair<double, double>> u{{0.5, 0.5}, {0.75, 0.25}, {0.25, 0.75}};
  const std::vector<double> z{0.0, -0.6744897501960817, 0.6744897501960817};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["cases"][i]["values"]["gripper.contact_stiffness"].get<double>(), 2.0 + 4.0 * u[i].first, 1e-12) << i;
    EXPECT_NEAR(j["cases"][i]["values"]["object.mass"].get<double>(), 0.150 + 0.010 * z[i], 1e-12) << i;
  }
  r = run(study + "--out " + threads.string() + " sweep --no-cache --threads 2 --sweep " + sweep.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(threads / "sweep.csv"), slurp(serial / "sweep.csv"));
  // under mpirun with two ranks (CI runs as root: OpenMPI wants to be told)
  r = run_exe("mpirun", "--allow-run-as-root --oversubscribe -np 2 " + std::string(FLEXGRIP_EXE) + " " + study + "--out " + mpi.string() +
                            " sweep --no-cache --sweep " + sweep.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(mpi / "sweep.md").find("2 MPI ranks"), std::string::npos);
  EXPECT_EQ(slurp(mpi / "sweep.csv"), slurp(serial / "sweep.csv"));
}

TEST(Sweep, BadInputCorpus) {
  for (const auto& f : corpus_rows("bad_sweeps", 4)) {
    const fs::path sweep = temp_path("bad-sweep-" + f[0] + ".toml");
    write(sweep, f[1] + "\n");
    const fs::path out = temp_path("bad-sweep-out-" + f[0]);
    const auto r = run("--out " + out.string() + " sweep --no-cache --sweep " + sweep.string());
    EXPECT_EQ(r.code, std::stoi(f[2])) << f[0] << ": " << r.err;
    EXPECT_NE(r.err.find(f[3]), std::string::npos) << f[0] << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << f[0] << ": not one line: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << f[0] << ": wrote its output";
  }
}

TEST(Sweep, SlicesOfAJobArrayFillTheCacheAndTheGatheringRunTakesEveryCaseFromIt) {
  const std::string study = table_study();
  const fs::path sweep = table_sweep("sweep-slices", "\"2 N/mm\", \"3 N/mm\", \"4 N/mm\"");
  const fs::path cache = temp_path("sweep-slices-cache"), direct = temp_path("sweep-slices-direct"), gathered = temp_path("sweep-gathered");
  for (const char* slice : {"0/2", "1/2"}) {
    const auto r = run(study + "sweep --sweep " + sweep.string() + " --cache-dir " + cache.string() + " --slice " + slice);
    ASSERT_EQ(r.code, 0) << r.err;
    // "sweep slice 0/2: 3 of 6 cases solved into …"
    EXPECT_NE(r.out.find(std::string("sweep slice ") + slice + ": 3 of 6 cases solved"), std::string::npos) << r.out;
  }
  const auto g = run(study + "--out " + gathered.string() + " --json sweep --sweep " + sweep.string() + " --cache-dir " + cache.string());
  ASSERT_EQ(g.code, 0) << g.err;
  EXPECT_EQ(json::parse(g.out)["cached"], 6);
  const auto d = run(study + "--out " + direct.string() + " sweep --no-cache --sweep " + sweep.string());
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_EQ(slurp(gathered / "sweep.csv"), slurp(direct / "sweep.csv"));
  // a slice that died (1/2 never ran): the gathering run solves its cases, takes the others
  const fs::path half = temp_path("sweep-slices-half-cache");
  ASSERT_EQ(run(study + "sweep --sweep " + sweep.string() + " --cache-dir " + half.string() + " --slice 0/2").code, 0);
  const auto h = run(study + "--out " + temp_path("sweep-gathered-half").string() + " --json sweep --sweep " + sweep.string() +
                     " --cache-dir " + half.string());
  ASSERT_EQ(h.code, 0) << h.err;
  EXPECT_EQ(json::parse(h.out)["cached"], 3);
  EXPECT_EQ(json::parse(h.out)["failed"], 0);
  EXPECT_EQ(slurp(temp_path("sweep-gathered-half") / "sweep.csv"), slurp(direct / "sweep.csv"));
  // a slice needs K < N, and a cache to put its cases in
  for (const std::string& bad : {std::string("--slice 2/2"), std::string("--slice 1"), std::string("--no-cache --slice 0/2")}) {
    const auto r = run(study + "sweep --sweep " + sweep.string() + " --cache-dir " + cache.string() + " " + bad);
    EXPECT_EQ(r.code, 3) << bad;
    EXPECT_NE(r.err.find("--slice"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}
