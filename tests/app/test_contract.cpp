// The exit-code contract (docs/exit-codes.md) on inputs no one wrote by hand, and the fault
// probes of docs/reliability.md: every key of `flexgrip config` mutated, random studies within the
// documented ranges (the soak), a killed run, a full disk, concurrent runs, too little memory.
#include "tests/app/cli_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <future>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using flexgrip::test::Result;
using flexgrip::test::run;
using flexgrip::test::slurp;
using flexgrip::test::temp_path;
using flexgrip::test::write;

constexpr int kHangSeconds = 60;  // no cheap command takes a tenth of this

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

/// "inf", "-inf", "nan", "-nan" as a word: how fmt and iostreams print a number that is not finite.
bool shows_non_finite(const std::string& text) {
  static const std::regex word(R"((^|[^A-Za-z_])-?(inf|nan)([^A-Za-z_]|$))", std::regex::icase);
  return std::regex_search(text, word);
}

/// The contract every command keeps, whatever the input: a documented exit code, within the time
/// limit; stderr of one `flexgrip: error:` line and nothing on stdout for bad input; no inf or NaN
/// on stdout. Returns an empty string or what was broken.
std::string broken_contract(const Result& r) {
  if (r.code == 124) return "hang: no answer within " + std::to_string(kHangSeconds) + " s";
  if (r.code != 0 && r.code != 3 && r.code != 4 && r.code != 5 && r.code != 6) return "exit " + std::to_string(r.code) + ": " + r.err;
  if (r.code == 6 && (std::count(r.err.begin(), r.err.end(), '\n') != 1 || !r.out.empty())) return "exit 6 without one line: " + r.err;
  if (shows_non_finite(r.out)) return "inf or NaN on stdout (exit " + std::to_string(r.code) + ")";
  if (r.code == 3) {
    if (!r.out.empty()) return "exit 3 with output on stdout";
    if (std::count(r.err.begin(), r.err.end(), '\n') != 1 || r.err.rfind("flexgrip: error: ", 0) != 0)
      return "exit 3 without exactly one error line: " + r.err;
  }
  if (r.code == 4 && r.err.find("flexgrip: error: ") == std::string::npos) return "exit 4 without an error on stderr";
  if ((r.code == 0 || r.code == 5) && r.out.empty()) return "exit " + std::to_string(r.code) + " with nothing on stdout";
  return "";
}

/// Runs `jobs` (flexgrip arguments) two at a time, the machine's cores.
std::vector<Result> run_all(const std::vector<std::string>& jobs) {
  std::vector<Result> results(jobs.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) results[i] = run(jobs[i], kHangSeconds);
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  return results;
}

// ---------------------------------------------------------------- the mutation corpus

struct KeyLine {
  std::string section;  ///< "material", "hinges", ...
  int index = 0;        ///< of an array of tables ([[hinges]]), else 0
  std::string key;
  std::size_t line = 0;
  std::string value;  ///< without its comment
};

/// Every `key = value` line of a study as `flexgrip config` prints it.
std::vector<KeyLine> key_lines(const std::vector<std::string>& lines) {
  static const std::regex table(R"(^\[([a-z_.]+)\]\s*$)"), array(R"(^\[\[([a-z_.]+)\]\]\s*$)"), pair(R"(^([a-z_]+) = (.*)$)");
  std::vector<KeyLine> out;
  std::map<std::string, int> seen;
  std::string section;
  int index = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::smatch m;
    if (std::regex_match(lines[i], m, table)) {
      section = m[1];
      index = 0;
    } else if (std::regex_match(lines[i], m, array)) {
      section = m[1];
      index = seen[section]++;
    } else if (std::regex_match(lines[i], m, pair)) {
      std::string v = m[2];
      bool quoted = false;
      for (std::size_t c = 0; c < v.size(); ++c) {
        if (v[c] == '"') quoted = !quoted;
        if (v[c] == '#' && !quoted) {
          v.resize(c);
          break;
        }
      }
      while (!v.empty() && v.back() == ' ') v.pop_back();
      out.push_back({section, index, m[1], i, v});
    }
  }
  return out;
}

struct Mutation {
  std::string kind;
  std::string value;  ///< empty: the line deleted
};

/// The mutations of one value: deleted, a wrong unit, a wrong type, and its first number replaced
/// by 0, its negative, 1e308, 5e-324 and NaN.
std::vector<Mutation> mutations_of(const std::string& v) {
  std::vector<Mutation> out{{"deleted", ""}};
  static const std::regex unit_field(R"(unit = "([^"]*)\")"), quantity(R"(^"(-?[0-9.eE+-]+) ([^"]+)\"$)");
  std::smatch m;
  if (std::regex_search(v, m, unit_field))
    out.push_back({"wrong unit", m.prefix().str() + "unit = \"" + (m[1] == "kg" ? "mm" : "kg") + "\"" + m.suffix().str()});
  else if (std::regex_match(v, m, quantity))
    out.push_back({"wrong unit", "\"" + m[1].str() + (m[2].str().find("kg") != std::string::npos ? " mm" : " kg") + "\""});
  else
    out.push_back({"wrong unit", "\"5 mm\""});
  out.push_back({"wrong type", v.front() == '"' ? "[1, 2]" : "\"text\""});
  static const std::regex number(R"(-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?)");
  // numbers: bare, quantities ("20 mm"), arrays and unit tables; not the digits of a name ("PA2200")
  const bool numeric = v.front() != '"' || std::regex_match(v, quantity);
  if (numeric && std::regex_search(v, m, number)) {
    const std::string before = m.prefix(), after = m.suffix(), n = m.str();
    auto with = [&](const std::string& token) { return before + token + after; };
    out.push_back({"zero", with("0")});
    out.push_back({"negative", with(n.front() == '-' ? n.substr(1) : "-" + n)});
    out.push_back({"1e308", with("1e308")});
    out.push_back({"5e-324", with("5e-324")});
    out.push_back({"NaN", with("nan")});
  }
  return out;
}

/// `lines` with the line of `k` deleted (an empty mutation) or given the mutated value.
std::vector<std::string> mutated(std::vector<std::string> lines, const KeyLine& k, const Mutation& mu) {
  if (mu.value.empty())
    lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(k.line));
  else
    lines[k.line] = k.key + " = " + mu.value;
  return lines;
}

/// The cheap command that reads the mutated key.
std::string command_for(const std::string& section) {
  if (section == "material" || section == "hinges") return "hinges --hinge 1";
  if (section == "gripper") return "prbm";
  if (section == "creep") return "creep hold";
  if (section == "sensors" || section == "selection" || section == "monte_carlo") return "sensors";
  return "control";  // study, object, inputs, confidence
}

TEST(Contract, EveryKeyOfTheDefaultStudyMutatedKeepsTheContract) {
  const auto base = lines_of(run("config").out);
  ASSERT_GT(base.size(), 100u);
  struct Case {
    std::string name, kind, key;
  };
  std::vector<Case> cases;
  std::vector<std::string> jobs;
  for (const auto& k : key_lines(base)) {
    // the first hinge and the first two sensors (a noise and a noise variance) stand for the rest
    if ((k.section == "hinges" && k.index > 0) || (k.section == "sensors" && k.index > 1)) continue;
    for (const auto& mu : mutations_of(k.value)) {
      const auto lines = mutated(base, k, mu);
      const std::string name = k.section + (k.index ? "[" + std::to_string(k.index) + "]" : "") + "." + k.key + " " + mu.kind;
      const fs::path study = temp_path("mutation-" + std::to_string(cases.size()) + ".toml");
      write(study, joined(lines));
      cases.push_back({name, mu.kind, k.key});
      jobs.push_back("--study " + study.string() + " " + command_for(k.section));
    }
  }
  const auto results = run_all(jobs);
  std::map<int, int> by_code;
  int refused_naming_the_key = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& r = results[i];
    const auto& c = cases[i];
    ++by_code[r.code];
    EXPECT_EQ(broken_contract(r), "") << c.name << " (" << jobs[i] << ")";
    if (std::getenv("FLEXGRIP_VERBOSE") && r.code != 3)  // what was accepted, and how it ended
      std::cout << "  exit " << r.code << "  " << c.name << (r.err.empty() ? "" : "  " + r.err.substr(0, r.err.find('\n'))) << "\n";
    // a NaN or a value of the wrong type is never a valid study
    if (c.kind == "NaN" || c.kind == "wrong type") {
      EXPECT_EQ(r.code, 3) << c.name << ": " << r.err;
    }
    if (r.code == 3) {
      EXPECT_NE(r.err.find(c.key), std::string::npos) << c.name << ": the error does not name the key: " << r.err;
      refused_naming_the_key += r.err.find(c.key) != std::string::npos ? 1 : 0;
    }
  }
  std::string summary;
  for (const auto& [code, n] : by_code) summary += " exit " + std::to_string(code) + ": " + std::to_string(n) + ";";
  std::cout << "[ mutations ] " << cases.size() << " mutated studies;" << summary << " refused naming the key: " << refused_naming_the_key
            << "\n";
  EXPECT_GE(cases.size(), 250u);  // every key of the default study, about eight mutations each
}

TEST(Contract, EveryKeyOfAMechanismMutatedKeepsTheContract) {
  // the [mechanism] of examples/parallel-jaw.toml: its table and the first entry of each of its
  // arrays (bodies, hinges, guides, contacts, sensors), each value mutated as above, read by prbm
  std::ifstream in(std::string(FLEXGRIP_TEST_SOURCE) + "/../examples/parallel-jaw.toml");
  const auto base = lines_of(std::string((std::istreambuf_iterator<char>(in)), {}));
  ASSERT_GT(base.size(), 100u);
  std::vector<std::string> names, keys, kinds, jobs;
  for (const auto& k : key_lines(base)) {
    if (k.section.rfind("mechanism", 0) != 0 || k.index > 0) continue;
    for (const auto& mu : mutations_of(k.value)) {
      const auto lines = mutated(base, k, mu);
      const fs::path study = temp_path("mechanism-mutation-" + std::to_string(jobs.size()) + ".toml");
      write(study, joined(lines));
      names.push_back(k.section + "." + k.key + " " + mu.kind);
      keys.push_back(k.key);
      kinds.push_back(mu.kind);
      jobs.push_back("--study " + study.string() + " prbm");
    }
  }
  const auto results = run_all(jobs);
  std::map<int, int> by_code;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const auto& r = results[i];
    ++by_code[r.code];
    EXPECT_EQ(broken_contract(r), "") << names[i] << " (" << jobs[i] << ")";
    if (std::getenv("FLEXGRIP_VERBOSE") && r.code != 3)  // what was accepted, and how it ended
      std::cout << "  exit " << r.code << "  " << names[i] << (r.err.empty() ? "" : "  " + r.err.substr(0, r.err.find('\n'))) << "\n";
    if (kinds[i] == "NaN" || kinds[i] == "wrong type") {
      EXPECT_EQ(r.code, 3) << names[i] << ": " << r.err;
    }
    // (a name changed is a valid name: what it breaks is the reference to it, which is named)
    if (r.code == 3 && keys[i] != "name") {
      EXPECT_NE(r.err.find(keys[i]), std::string::npos) << names[i] << ": the error does not name the key: " << r.err;
    }
  }
  std::string summary;
  for (const auto& [code, n] : by_code) summary += " exit " + std::to_string(code) + ": " + std::to_string(n) + ";";
  std::cout << "[ mutations ] " << jobs.size() << " mutated mechanisms;" << summary << "\n";
  EXPECT_GE(jobs.size(), 100u);
}

// ---------------------------------------------------------------- the soak

/// A study drawn within the documented ranges (docs/input-format.md) around the default one.
std::string random_study(const std::vector<std::string>& base, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto between = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  auto fmt = [](double v) {
    std::ostringstream o;
    o.precision(4);
    o << v;
    return o.str();
  };
  auto scaled_quantity = [&](const std::string& value, double lo, double hi) {  // "20 mm" → "22.1 mm"
    const auto space = value.find(' ');
    return "\"" + fmt(std::stod(value.substr(1, space - 1)) * between(lo, hi)) + value.substr(space);
  };
  std::vector<std::string> out = base;
  const bool table_springs = u(rng) < 0.3;  // thesis Table VI: only for the thesis's own hinges
  for (const auto& k : key_lines(base)) {
    std::string& line = out[k.line];
    const std::string& v = k.value;
    auto set = [&](const std::string& value) { line = k.key + " = " + value; };
    if (k.section == "material" && k.key == "youngs_modulus") set("\"" + fmt(between(0.5, 5.0)) + " GPa\"");
    if (k.section == "material" && k.key == "poisson_ratio") set(fmt(between(0.25, 0.45)));
    if (!table_springs && k.section == "hinges" && (k.key == "length" || k.key == "height")) set(scaled_quantity(v, 0.85, 1.15));
    if (!table_springs && k.section == "hinges" && k.key == "thickness") set(scaled_quantity(v, 0.8, 1.25));
    if (k.key == "hinge_model") set(table_springs ? "\"table\"" : "\"fem\"");
    if (k.key == "contact_radius") set("\"" + fmt(between(32, 44)) + " mm\"");
    if (k.key == "contact_stiffness") set("\"" + fmt(between(1, 10)) + " N/mm\"");
    if (k.key == "load_dependence") set(u(rng) < 0.5 ? "true" : "false");
    if (k.key == "friction") set(fmt(between(0, 0.5)));
    if (k.section == "creep" && k.key == "weights") {
      std::string w = "[";
      for (int i = 0; i < 5; ++i) w += (i ? ", " : "") + fmt(between(0.0, 0.15));
      set(w + "]");
    }
    if (k.key == "x_bar") {  // each circle moved by up to ±0.2 mm, the object by up to ±0.5 mm: all five contacts stay closed
      static const double nominal[12] = {0, -102.0, -4.8, 1.5, -2.9, -4.0, 4.8, 1.5, 2.9, -4.0, 0, 5.0};
      std::string x = "{ unit = \"mm\", values = [";
      for (int i = 0; i < 12; ++i) x += (i ? ", " : "") + fmt(nominal[i] + (i < 2 ? between(-0.5, 0.5) : between(-0.2, 0.2)));
      set(x + "] }");
    }
    if (k.key == "sigma") {
      std::string s = "{ unit = \"mm\", values = [";
      for (int i = 0; i < 12; ++i) s += (i ? ", " : "") + fmt(between(0.3, 3));
      set(s + "] }");
    }
    if (k.key == "force_bound") set("\"" + fmt(between(5, 30)) + " N\"");
    if (k.key == "mass") set("\"" + fmt(between(0.05, 0.5)) + " kg\"");
    if (k.key == "safety_factor") set(fmt(between(1, 2)));
    if (k.key == "nominal") set("{ unit = \"N\", values = [0, 0, " + fmt(between(10, 40)) + "] }");
    if (k.key == "noise") set(scaled_quantity(v, 0.3, 3));
    if (k.key == "noise_variance") set(scaled_quantity(v, 0.1, 10));
    if (k.key == "mode" && k.section == "confidence") set(u(rng) < 0.5 ? "\"per_constraint\"" : "\"joint\"");
    if (k.key == "level") set(fmt(between(0.8, 0.99)));
    if (k.key == "max_subset_size") set(std::to_string(1 + static_cast<int>(rng() % 3)));
    if (k.key == "rank_direction") set(u(rng) < 0.5 ? "\"x\"" : "\"y\"");
    if (k.key == "greedy_size") set(std::to_string(1 + static_cast<int>(rng() % 5)));
    if (k.key == "samples") set(std::to_string(static_cast<int>(rng() % 2000)));
    if (k.key == "seed") set(std::to_string(static_cast<int>(rng() % 1000)));
  }
  return joined(out);
}

TEST(Contract, RandomStudiesWithinTheDocumentedRangesNeverCrashHangOrPrintNonFiniteNumbers) {
  // FLEXGRIP_SOAK=N for a longer soak (docs/reliability.md records one)
  const int studies = std::getenv("FLEXGRIP_SOAK") ? std::atoi(std::getenv("FLEXGRIP_SOAK")) : 200;
  const auto base = lines_of(run("config").out);
  std::mt19937 rng(20261215);
  static const char* commands[] = {
      "prbm", "control", "sensors", "hinges --hinge 3", "creep hold", "estimate --readings 2=-10.05N,8=-11.4N,10=-0.6N"};
  std::vector<std::string> jobs;
  for (int i = 0; i < studies; ++i) {
    const fs::path study = temp_path("soak-" + std::to_string(i) + ".toml");
    write(study, random_study(base, rng));
    jobs.push_back("--study " + study.string() + " " + commands[i % std::size(commands)]);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto results = run_all(jobs);
  std::map<int, int> by_code;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    ++by_code[results[i].code];
    if (std::getenv("FLEXGRIP_VERBOSE") && results[i].code != 0) std::cout << "  exit " << results[i].code << "  " << results[i].err;
    EXPECT_EQ(broken_contract(results[i]), "") << jobs[i] << "\n" << slurp(jobs[i].substr(8, jobs[i].find(' ', 8) - 8));
  }
  std::string summary;
  for (const auto& [code, n] : by_code) summary += " exit " + std::to_string(code) + ": " + std::to_string(n) + ";";
  std::cout << "[ soak ] " << studies << " random studies in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s;" << summary << "\n";
  // the studies are designs a user could try: most of them must run, or the soak tests only the refusals
  EXPECT_GE(by_code[0] + by_code[5], studies * 3 / 4) << summary;
}

}  // namespace

// ---------------------------------------------------------------- fault probes

namespace {

/// flexgrip started in the background with `args` (no shell); its pid.
pid_t spawn(const std::vector<std::string>& args) {
  std::vector<std::string> all{FLEXGRIP_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

/// Entries of `dir` whose names start with `prefix`.
int entries_starting(const fs::path& dir, const std::string& prefix) {
  int n = 0;
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().rfind(prefix, 0) == 0 ? 1 : 0;
  return n;
}

/// Every file the manifest of a run's folder lists exists, and so do the reports.
std::string incomplete_run_folder(const fs::path& out) {
  if (!fs::exists(out / "manifest.json")) return "no manifest.json";
  if (!fs::exists(out / "report.md") || !fs::exists(out / "report.html")) return "no report";
  const auto m = nlohmann::json::parse(slurp(out / "manifest.json"));
  for (const auto& s : m.at("stages"))
    for (const auto& f : s.at("files"))
      if (!fs::exists(out / f.get<std::string>())) return "missing " + f.get<std::string>();
  return "";
}

}  // namespace

TEST(FaultProbe, ARunKilledMidwayLeavesNoOutputAndTheNextRunCleansUpAndSucceeds) {
  const fs::path root = temp_path("killed"), out = root / "out", cache = root / "cache";
  fs::create_directories(root);
  const pid_t pid = spawn({"run", "--out", out.string(), "--cache-dir", cache.string(), "--no-cache", "--stages", "hinges,blm,control"});
  ASSERT_GT(pid, 0);
  // kill it once it is at work in its scratch folder
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (entries_starting(root, ".out.run-") == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed; the probe needs a longer run";
  EXPECT_FALSE(fs::exists(out)) << "a killed run must leave no output folder";
  EXPECT_EQ(entries_starting(root, ".out.run-"), 1) << "the killed run's scratch folder";
  const auto r = run("run --out " + out.string() + " --cache-dir " + cache.string() + " --stages hinges,blm,control");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(incomplete_run_folder(out), "");
  EXPECT_EQ(entries_starting(root, ".out."), 0) << "the dead run's scratch folder is removed";
  EXPECT_EQ(entries_starting(cache, ".tmp-"), 0) << "no half-stored cache entry is left";
  // a single command's staging folder, left by the same dead process, goes too
  fs::create_directories(root / (".single.partial-" + std::to_string(pid)));
  const auto h = run("hinges --hinge 1 --out " + (root / "single").string());
  ASSERT_EQ(h.code, 0) << h.err;
  EXPECT_TRUE(fs::exists(root / "single" / "hinges.json"));
  EXPECT_EQ(entries_starting(root, ".single."), 0) << "the dead command's staging folder is removed";
}

TEST(FaultProbe, ConcurrentRunsIntoOneFolderLeaveOneCompleteResult) {
  const fs::path root = temp_path("concurrent"), out = root / "out";
  fs::create_directories(root);
  std::vector<std::future<Result>> runs;
  for (int i = 0; i < 2; ++i)
    runs.push_back(std::async(std::launch::async, [&, i] {
      return run("run --out " + out.string() + " --cache-dir " + (root / ("cache" + std::to_string(i))).string() + " --stages blm,control");
    }));
  for (auto& f : runs) {
    const auto r = f.get();
    EXPECT_EQ(r.code, 0) << r.err;
  }
  EXPECT_EQ(incomplete_run_folder(out), "");
  EXPECT_EQ(entries_starting(root, ".out."), 0) << "no scratch or set-aside folder is left";
}

TEST(FaultProbe, AFullDiskIsAnIoErrorThatNamesTheFileAndWritesNothing) {
  // RLIMIT_FSIZE (ulimit -f) makes every write past 20 KB fail with EFBIG, as a full disk fails
  // with ENOSPC; SIGXFSZ is ignored so that the write returns the error instead of killing
  const fs::path root = temp_path("full"), out = root / "out";
  fs::create_directories(root);
  const std::string limited = "bash -c 'trap \"\" XFSZ; ulimit -f 20; exec " + std::string(FLEXGRIP_EXE) + " \"$@\"' flexgrip ";
  auto r = flexgrip::test::run_exe(limited, "run --out " + out.string() + " --cache-dir " + (root / "cache").string() + " --stages hinges");
  EXPECT_EQ(r.code, 6) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("flexgrip: error: "), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(".run-"), std::string::npos) << "names a scratch path that no longer exists: " << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(entries_starting(root, ".out."), 0);
  // a single command's --out the same way
  r = flexgrip::test::run_exe(limited, "hinges --out " + out.string());
  EXPECT_EQ(r.code, 6) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(entries_starting(root, ".out."), 0);
}

TEST(FaultProbe, TooLittleMemoryIsExitSevenWithOneLine) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space; a limit on it cannot be set";
#else
  // 10^6 Monte-Carlo objects need about 620 MB; 300 MB of address space cannot hold them. The
  // thread counts are pinned so that the start-up footprint (OpenBLAS reserves a buffer per
  // thread) does not grow with the machine's cores.
  const std::string limited =
      "bash -c 'ulimit -v 300000; exec env OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=2 " + std::string(FLEXGRIP_EXE) + " \"$@\"' flexgrip ";
  const auto r = flexgrip::test::run_exe(limited, "sensors --samples 1000000 --max-size 1");
  EXPECT_EQ(r.code, 7) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("flexgrip: error: out of memory"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  // a command that fits the limit ends with its result: the process no longer waits at exit
  // for OpenBLAS's worker threads, which could not allocate their buffers (it hung for ever)
  const std::string plain = "bash -c 'ulimit -v 300000; exec " + std::string(FLEXGRIP_EXE) + " \"$@\"' flexgrip ";
  const auto c = flexgrip::test::run_exe(plain, "control", 60);
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("f_a"), std::string::npos) << c.out;
#endif
}

TEST(FaultProbe, AFullTmpfsIsAnIoErrorAndTheFolderIsLeftAsItWas) {
  // a real ENOSPC: a 300 KB tmpfs, where the machine lets this process mount one (root in a
  // container with CAP_SYS_ADMIN); the run's hinge stage writes about 1 MB
  const fs::path mnt = temp_path("tmpfs");
  fs::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=300k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << "); the RLIMIT_FSIZE probe stands in";
  struct Unmount {
    const fs::path& at;
    ~Unmount() { ::umount2(at.c_str(), MNT_DETACH); }
  } unmount{mnt};
  const auto r = run("run --out " + (mnt / "out").string() + " --cache-dir " + temp_path("tmpfs-cache").string() + " --stages hinges");
  EXPECT_EQ(r.code, 6) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(mnt / "out"));
  EXPECT_EQ(entries_starting(mnt, ".out."), 0) << "the scratch folder is removed, and the space with it";
}

// ---------------------------------------------------------------- exit 4, command by command

TEST(Contract, ANonConvergenceIsExitFourWithOneLineAndNothingPrintedOrWrittenByEveryCommand) {
  // a gap just under h/2 leaves hinge 1 leaves of 5 µm: its FEM stops early under axial load
  std::string study = run("config").out;
  const std::string at = "thickness = \"0.900 mm\"";
  study.replace(study.find(at), at.size(), at + "\ngap = \"14.995 mm\"");
  const fs::path file = temp_path("thin-gap.toml"), out = temp_path("exit4-out");
  write(file, study);
  const std::string thin = "--study " + file.string() + " --dataset thesis --out " + out.string() + " ";
  struct Call {
    std::string args, says;
  };
  const std::vector<Call> calls{
      {thin + "hinges", "hinge 1: axial load"},
      {thin + "run --stages hinges --no-cache --cache-dir " + temp_path("exit4-cache").string(), "run: stage hinges did not converge"},
      {"--out " + out.string() + " prbm --u \"0,0,1e7 N\"", "of the way to the requested (x, u)"},
      {"--out " + out.string() + " leaf --force-x -1e4N", "last converged load factor"},
      {"render gripper --fa 200N --fe -500N --out " + (out / "g.png").string(), "render gripper: no equilibrium found"},
      {thin + "reduction-error --samples 0", "hinge 1: axial load"},  // the PRBM's hinge models fail before the continuum
      {"--out " + out.string() + " render gripper --model continuum --fa 200N --fe -500N --out " + (out / "g.png").string(),
       "render gripper: no equilibrium found"},
  };
  for (const auto& c : calls) {
    const auto r = run(c.args);
    if (c.args.find(" hinges") != std::string::npos) {  // hinges and run --stages hinges
      EXPECT_NE(
          r.err.find("hinge 1: axial load -1 N: no convergence: load increments cut back below 0.0001; last converged load factor 0."),
          std::string::npos)
          << r.err;
      EXPECT_NE(r.err.find("; the hinges that converged are 2,3,4,5,6,7 (flexgrip hinges --hinge ID)\n"), std::string::npos) << r.err;
    }
    EXPECT_EQ(r.code, 4) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << ": printed " << r.out.substr(0, 200);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n') - (r.err.find("warning: dataset") != std::string::npos ? 1 : 0), 1)
        << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(shows_non_finite(r.err)) << c.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args << ": wrote " << out;
  }
}
