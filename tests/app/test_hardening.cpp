// Fault probes of the hardening rounds (issue 31), each as a careless user or an attacker would
// try it: an --out folder that holds the user's files, a disk that fills part-way (a file-size
// limit), a report whose study name carries markup, error messages pointed at another file, an
// edited or truncated sweep cache, and the manifests' provenance.
#include "tests/app/cli_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using flexgrip::test::run;
using flexgrip::test::run_exe;
using flexgrip::test::slurp;
using flexgrip::test::table_study;
using flexgrip::test::table_sweep;
using flexgrip::test::temp_path;
using flexgrip::test::write;
using json = nlohmann::json;

namespace {

fs::path fresh(const std::string& name) {
  const fs::path p = temp_path(name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

/// Every file under `dir`, relative to it.
std::set<std::string> files_under(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (!e.is_directory()) out.insert(fs::relative(e.path(), dir).generic_string());
  return out;
}

/// flexgrip under a file-size limit of `kib` KiB (bash's ulimit -f), as a disk that fills up.
flexgrip::test::Result run_limited(int kib, const std::string& args) {
  return run_exe("bash -c 'ulimit -f " + std::to_string(kib) + " && exec \"$0\" \"$@\"' " FLEXGRIP_EXE, args);
}

/// The commit --version names ("flexgrip 0.1.0 (commit d570d0dd85cd)").
std::string version_commit() {
  const std::string v = run("--version").out;
  const auto at = v.find("(commit ");
  return at == std::string::npos ? std::string() : v.substr(at + 8, v.find(')', at) - at - 8);
}

}  // namespace

TEST(Hardening, RunReplacesOnlyAFolderItWroteAndItsManifestNamesEveryFileAndTheCommit) {
  const fs::path base = fresh("harden-run"), user = base / "P", out = base / "out";
  fs::create_directories(user);
  write(user / "study.toml", run("config").out);
  // --out the folder that holds the study: refused before any work, the study untouched
  auto r = run("--quiet run --study " + (user / "study.toml").string() + " --out " + user.string() + " --stages control --no-cache");
  EXPECT_EQ(r.code, 6);
  EXPECT_EQ(r.err, "flexgrip: error: --out " + user.string() +
                       ": the folder is not empty and holds no flexgrip manifest.json; flexgrip replaces only a folder it wrote: name a "
                       "new or empty folder\n");
  EXPECT_EQ(files_under(user), std::set<std::string>{"study.toml"});
  // the same from inside the folder, by its absolute path
  r = run_exe("bash -c 'cd \"$1\" && exec \"$0\" --quiet run --study study.toml --out \"$PWD\" --stages control --no-cache' " FLEXGRIP_EXE,
              user.string());
  EXPECT_EQ(r.code, 6) << r.err;
  EXPECT_EQ(files_under(user), std::set<std::string>{"study.toml"});

  // a folder of flexgrip's own is replaced whole: the second run's stages only
  r = run("--quiet --out " + out.string() + " run --stages control --no-cache");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out / "manifest.json");
  const json m = json::parse(in);
  EXPECT_EQ(m["source_commit"].get<std::string>(), version_commit());
  EXPECT_EQ(m["source_modified"].get<bool>(), version_commit().ends_with("-dirty"));
  EXPECT_EQ(m["files"].get<std::set<std::string>>(), files_under(out));
  r = run("--quiet --out " + out.string() + " run --stages sensors --no-cache");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "control"));
  EXPECT_TRUE(fs::exists(out / "sensors" / "sensors.md"));
  // ... until the user puts a file of theirs in it
  write(out / "sensors" / "notes.txt", "my notes");
  r = run("--quiet --out " + out.string() + " run --stages control --no-cache");
  EXPECT_EQ(r.code, 6);
  EXPECT_EQ(r.err, "flexgrip: error: --out " + out.string() +
                       ": holds sensors/notes.txt, which flexgrip did not write; flexgrip replaces only a folder it wrote: move the file "
                       "or name a new or empty folder\n");
  EXPECT_EQ(slurp(out / "sensors" / "notes.txt"), "my notes");
  EXPECT_TRUE(fs::exists(out / "sensors" / "sensors.md"));
}

TEST(Hardening, ASweepFolderIsReplacedWholeNeverMerged) {
  const std::string study = table_study();
  const fs::path base = fresh("harden-sweep"), out = base / "sweep";
  const fs::path a = table_sweep("harden-sweep-a", "\"2 N/mm\"");
  // a second sweep of other parameters: the first one's plots must not stay beside its table
  const fs::path b = temp_path("harden-sweep-b.toml");
  write(b, "[sweep]\nmetrics = [\"f_bar\"]\n\n[[sweep.parameters]]\nkey = \"object.mass\"\nvalues = [\"0.1 kg\", \"0.2 kg\"]\n");
  auto r = run(study + "--quiet --out " + out.string() + " sweep --no-cache --sweep " + a.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto first = files_under(out);
  EXPECT_TRUE(first.count("manifest.json"));
  r = run(study + "--quiet --out " + out.string() + " sweep --no-cache --sweep " + b.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto second = files_under(out);
  for (const auto& f : second) EXPECT_EQ(f.find("friction"), std::string::npos) << f << " is the first sweep's";
  std::ifstream in(out / "manifest.json");
  const json m = json::parse(in);
  EXPECT_EQ(m["files"].get<std::set<std::string>>(), second);
  EXPECT_EQ(m["command"], "sweep");
  EXPECT_EQ(m["source_commit"].get<std::string>(), version_commit());
  // the user's folder is refused before a case is solved
  write(base / "mine" / "data.csv", "1,2\n");
  r = run(study + "--quiet --out " + (base / "mine").string() + " sweep --no-cache --sweep " + a.string());
  EXPECT_EQ(r.code, 6);
  EXPECT_NE(r.err.find("--out " + (base / "mine").string() + ": the folder is not empty and holds no flexgrip manifest.json"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(files_under(base / "mine"), std::set<std::string>{"data.csv"});
}

TEST(Hardening, AFullDiskLeavesTheEarlierStudyAndNoHalfWrittenFile) {
  const fs::path base = fresh("harden-disk"), study = base / "study.toml", calibrated = base / "calibrated.toml";
  write(study, slurp(std::string(FLEXGRIP_TEST_SOURCE) + "/../examples/calibrate-thesis.toml"));
  const std::string earlier = "# an earlier calibration, longer than the limit lets through\n" + std::string(6000, '#') + "\n";
  write(calibrated, earlier);
  const auto r = run_limited(4, "--quiet --study " + study.string() + " calibrate --study-out " + calibrated.string());
  EXPECT_EQ(r.code, 6);
  EXPECT_EQ(r.err, "flexgrip: error: " + calibrated.string() + ": cannot write the file (File too large); nothing was changed\n");
  EXPECT_EQ(slurp(calibrated), earlier) << "truncated to what fitted";
  EXPECT_EQ(files_under(base), (std::set<std::string>{"calibrated.toml", "study.toml"})) << "a temporary was left";
  EXPECT_TRUE(r.out.empty());
}

TEST(Hardening, AFullDiskLeavesEverySweepCacheEntryWholeOrAbsentAndNoOutput) {
  const std::string study = table_study();
  const fs::path base = fresh("harden-sweep-disk"), cache = base / "cache", out = base / "out";
  const fs::path sweep = table_sweep("harden-sweep-disk", "\"2 N/mm\", \"4 N/mm\"");
  const auto r =
      run_limited(1, study + "--quiet --out " + out.string() + " sweep --sweep " + sweep.string() + " --cache-dir " + cache.string());
  EXPECT_EQ(r.code, 6);
  // one line: the figure that could not be written, named where the user would find it
  EXPECT_TRUE(std::regex_match(r.err, std::regex("flexgrip: error: " + out.string() +
                                                 "/plots/[^ ]+\\.png: cannot write the plot \\(libpng failed while writing \\(File "
                                                 "too large\\)\\); nothing was changed\n")))
      << r.err;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& f : files_under(base)) {  // only whole cache entries: no output, no staging folder, no empty entry
    EXPECT_EQ(f.rfind("cache/sweep/", 0), 0u) << f;
    EXPECT_FALSE(json::parse(slurp(base / f), nullptr, false).is_discarded()) << f << " is not a whole entry";
  }
}

TEST(Hardening, ACacheThatCannotBeWrittenIsSaidOnce) {
  const std::string study = table_study();
  const fs::path base = fresh("harden-sweep-unwritable"), cache = base / "cache";
  write(cache / "sweep", "a file where the cache's folder goes");
  const fs::path sweep = table_sweep("harden-sweep-unwritable", "\"2 N/mm\", \"4 N/mm\"");
  const auto r =
      run(study + "--quiet --out " + (base / "out").string() + " sweep --sweep " + sweep.string() + " --cache-dir " + cache.string());
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(std::regex_match(r.err, std::regex("flexgrip: warning: sweep: 4 cases could not be stored in the cache \\(.*Not a "
                                                 "directory.*\\); they are solved again next time\n")))
      << r.err;
  EXPECT_TRUE(fs::exists(base / "out" / "sweep.csv"));
}

TEST(Hardening, AnEditedOrTruncatedSweepCacheEntryIsNeverReused) {
  const std::string study = table_study();
  const fs::path base = fresh("harden-cache"), cache = base / "cache";
  const fs::path sweep = table_sweep("harden-cache", "\"2 N/mm\", \"4 N/mm\"");
  const std::string args = " sweep --sweep " + sweep.string() + " --cache-dir " + cache.string();
  auto r = run(study + "--quiet --out " + (base / "first").string() + args);
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(cache / "sweep")) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end());
  ASSERT_EQ(entries.size(), 4u);
  // one entry's first metric edited (its JSON still valid), another cut short
  json edited = json::parse(slurp(entries[0]));
  edited["case"]["metrics"][0][1] = 9.9999999999;
  write(entries[0], edited.dump());
  write(entries[1], slurp(entries[1]).substr(0, 100));
  r = run(study + "--out " + (base / "second").string() + " --json" + args);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["cached"], 2);
  EXPECT_NE(r.err.find("flexgrip: warning: sweep: 2 cache entries were damaged (edited or truncated), not reused: solved again and "
                       "stored again (first: "),
            std::string::npos)
      << r.err;
  EXPECT_EQ(slurp(base / "second" / "sweep.csv"), slurp(base / "first" / "sweep.csv"));
  EXPECT_EQ(slurp(base / "second" / "sweep.csv").find("9.9999999999"), std::string::npos);
  // stored again: a third run takes every case from the cache, without a word
  r = run(study + "--quiet --out " + (base / "third").string() + " --json" + args);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["cached"], 4);
  EXPECT_EQ(r.err, "");
  // every row says who solved it and when
  const json rows = json::parse(slurp(base / "third" / "sweep.json"))["cases"];
  for (const auto& row : rows)
    EXPECT_TRUE(std::regex_match(row["solved_by"].get<std::string>(),
                                 std::regex("build [0-9a-f]{12}, commit " + version_commit() +
                                            ", study [0-9a-f]{12}, host .+, rank 0, [0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9:]{8}Z")))
        << row["solved_by"];
}

TEST(Hardening, TheReportShowsUserTextAsTextAndEmbedsOnlyItsOwnFigures) {
  const fs::path base = fresh("harden-report"), canary = base / "canary.txt", out = base / "out";
  write(canary, "CANARY-7f3a secret\n");
  std::string text = run("config").out;
  const std::string name = "name = \"thesis gripper\"";
  ASSERT_NE(text.find(name), std::string::npos);
  text.replace(text.find(name), name.size(),
               "name = \"<script>alert(1)</script> ![x](figures/../../../../../../../../../" + canary.relative_path().string() + ")\"");
  write(base / "study.toml", text);
  const auto r = run("--quiet run --study " + (base / "study.toml").string() + " --out " + out.string() + " --stages control,figures");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = slurp(out / "report.html"), md = slurp(out / "report.md");
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_NE(html.find("<title>flexgrip study: &lt;script&gt;alert(1)&lt;/script&gt; ![x](figures/"), std::string::npos);
  EXPECT_EQ(html.find("CANARY"), std::string::npos);
  EXPECT_EQ(html.find("Q0FOQVJZ"), std::string::npos) << "the canary file embedded as base64";
  EXPECT_EQ(md.find("# flexgrip study: \\<script\\>alert(1)\\</script\\> \\!\\[x\\]("), 0u) << md.substr(0, 200);
  // every image of the page is a figure the run wrote, inlined
  std::size_t images = 0;
  for (std::size_t at = html.find("<img src=\""); at != std::string::npos; at = html.find("<img src=\"", at + 1), ++images)
    EXPECT_EQ(html.compare(at + 10, 22, "data:image/png;base64,"), 0) << html.substr(at, 80);
  EXPECT_GE(images, 5u);
}

TEST(Hardening, ANameInAStudyLinksNowhereAndShowsNoImage) {
  // examples/parallel-jaw.toml with its left jaw (a body and a contact) named with Markdown
  const fs::path base = fresh("harden-names"), out = base / "out";
  std::string text = slurp(std::string(FLEXGRIP_TEST_SOURCE) + "/../examples/parallel-jaw.toml");
  const std::string jaw = "\"left jaw\"", named = "\"[click](https://example.invalid/x) ![y](../../x.png) <b>jaw</b>\"";
  for (auto at = text.find(jaw); at != std::string::npos; at = text.find(jaw, at + named.size())) text.replace(at, jaw.size(), named);
  write(base / "study.toml", text);
  const auto r = run("--quiet run --study " + (base / "study.toml").string() + " --out " + out.string() + " --stages blm");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = slurp(out / "report.html");
  EXPECT_NE(html.find("click"), std::string::npos) << "the name is not in the report";  // (the BLM's table of contacts)
  EXPECT_EQ(html.find("<a href"), std::string::npos);
  EXPECT_EQ(html.find("example.invalid"), std::string::npos);
  EXPECT_EQ(html.find("<b>"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos) << "the blm stage has no figure; an image is the name's";
  EXPECT_NE(html.find("<td>1 click y"), std::string::npos) << "the image's alt text stands in its place";
}

TEST(Hardening, ErrorsNameWhereAnotherFileIsWrongNeverWhatItHolds) {
  const fs::path base = fresh("harden-quote");
  write(base / "secret.json", "root:CANARY-91c2:19000:0:99999:7:::\n");
  auto r = run("--dataset " + (base / "secret.json").string() + " sensors");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "flexgrip: error: " + (base / "secret.json").string() +
                       ": malformed JSON at byte 1; a dataset is a JSON object as `flexgrip dataset --json` writes\n");
  // a JSON file of someone else's: its keys are not quoted either
  write(base / "keys.json", R"({"CANARY-5d0e": 1})");
  r = run("--dataset " + (base / "keys.json").string() + " sensors");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err.find("CANARY"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("key 1 of the object (in sorted order) is not a dataset key; known keys: name, units"), std::string::npos) << r.err;
  // nor are the rows of a creep curve
  write(base / "relax.csv", "0, 1\n1, 0.9\nroot:CANARY-aa10:19000\n");
  r = run("creep fit --relaxation " + (base / "relax.csv").string());
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "flexgrip: error: " + (base / "relax.csv").string() +
                       ":3: the row is not valid; expected two finite comma-separated numbers (time s, relaxation modulus)\n");
  // a dataset entry beyond any gripper's is bad input (exit 3), not a solver failure
  json d = json::parse(run("dataset --json").out);
  d["J_f"][0][0] = 1e308;
  write(base / "huge.json", d.dump());
  r = run("--dataset " + (base / "huge.json").string() + " sensors");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "flexgrip: error: " + (base / "huge.json").string() +
                       ": J_f[0][0]: 1e+308 is out of range; expected a magnitude up to 1e+15 (SI units)\n");
  // a device is refused at once, not read for ever
  r = run("--dataset /dev/zero sensors", 20);
  EXPECT_EQ(r.code, 6);
  EXPECT_EQ(r.err, "flexgrip: error: /dev/zero: is not a regular file; expected a file holding a BLM dataset (JSON; or use \"thesis\")\n");
}

TEST(Hardening, ASetNamesItselfTakesOptionalKeysAndBooleans) {
  // a refused value names --set KEY, not the line the study was edited on
  auto r = run("--set gripper.friction=5 sensors");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "flexgrip: error: --set gripper.friction: 5 is not valid; expected a Coulomb coefficient in [0, 2]\n");
  // an optional key the study leaves out is set as if the file had it
  const std::string example = std::string(FLEXGRIP_TEST_SOURCE) + "/../examples/parallel-jaw.toml";
  std::string text = slurp(example);
  ASSERT_EQ(text.find("\nfriction ="), std::string::npos);
  const auto at = text.find("[gripper]\n");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 10, "friction = 0.3\n");
  const fs::path edited = temp_path("harden-friction.toml");
  write(edited, text);
  const auto by_set = run("--study " + example + " --set gripper.friction=0.3 --json prbm");
  const auto by_file = run("--study " + edited.string() + " --json prbm");
  ASSERT_EQ(by_file.code, 0) << by_file.err;
  ASSERT_EQ(by_set.code, 0) << by_set.err;
  EXPECT_EQ(by_set.out, by_file.out);
  EXPECT_NE(by_set.out, run("--study " + example + " --json prbm").out) << "the friction changed nothing";
  // a boolean, as the file writes it
  const auto off = run("--set gripper.load_dependence=false config");
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_NE(off.out.find("\nload_dependence = false "), std::string::npos);
  r = run("--set gripper.load_dependence=no prbm");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err,
            "flexgrip: error: --set gripper.load_dependence: \"no\" is not valid; expected true or false (the value is a boolean)\n");
}

TEST(Hardening, ACommandPrintsEachWarningOnceAndTheExamplesNone) {
  // the documented workflow: the printed mechanism pasted after the default study
  const fs::path study = temp_path("harden-pasted.toml");
  write(study, run("config").out + "\n" + run("prbm --print-mechanism").out);
  auto r = run("--study " + study.string() + " --json prbm");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("flexgrip: warning: gripper.link_lengths, gripper.proximal_contact_angle, ", 0), 0u) << r.err;
  for (const char* example : {"thesis", "gauges"}) {
    r = run("--study " + std::string(FLEXGRIP_TEST_SOURCE) + "/../examples/" + example + ".toml --json cases");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "") << example;
  }
  // a hinge is never refused by a check of the grasp it takes no part in
  r = run("--set object.x_bar[3]=\"500 mm\" --json hinges --hinge 1 --intervals 0");
  EXPECT_EQ(r.code, 0) << r.err;
}
