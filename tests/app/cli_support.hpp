#pragma once
// Running the flexgrip executable from a test: its exit code, stdout and stderr, within a time
// limit, and the corpora of bad inputs. Shared by the end-to-end tests (test_cli.cpp,
// test_contract.cpp, test_calibrate.cpp).

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace flexgrip::test {

namespace fs = std::filesystem;

struct Result {
  int code;  ///< the exit code; 124 when the time limit ended it, -1 for a signal
  std::string out;
  std::string err;
};

/// This process's scratch folder; removed when the test program ends.
inline const fs::path& scratch() {
  static const fs::path dir = fs::temp_directory_path() / ("flexgrip-test-" + std::to_string(::getpid()));
  static const struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup;
  return dir;
}

inline fs::path temp_path(const std::string& name) { return scratch() / name; }

/// `exe args` through the shell, stopped (exit 124) after `seconds`. Each call has its own
/// stderr file, so that calls may run on several threads.
inline Result run_exe(const std::string& exe, const std::string& args, int seconds = 600) {
  static std::atomic<int> calls{0};
  const fs::path& dir = scratch();
  fs::create_directories(dir);
  const std::string err_file = (dir / ("stderr-" + std::to_string(calls++))).string();
  const std::string cmd = "timeout -k 5 " + std::to_string(seconds) + " " + exe + " " + args + " 2>" + err_file;
  Result r{};
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  fs::remove(err_file);
  return r;
}

inline Result run(const std::string& args, int seconds = 600) { return run_exe(FLEXGRIP_EXE, args, seconds); }

inline void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The rows of a tab-separated corpus (tests/app/NAME.tsv; '#' lines are comments), each with
/// `fields` fields and "\n" in them turned into newlines.
inline std::vector<std::vector<std::string>> corpus_rows(const std::string& name, std::size_t fields) {
  std::ifstream in(std::string(FLEXGRIP_TEST_SOURCE) + "/app/" + name + ".tsv");
  EXPECT_TRUE(in.good()) << name;
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, '\t')) {
      for (std::size_t p = field.find("\\n"); p != std::string::npos; p = field.find("\\n", p + 1)) field.replace(p, 2, "\n");
      f.push_back(field);
    }
    EXPECT_EQ(f.size(), fields) << line;
    if (f.size() == fields) rows.push_back(f);
  }
  return rows;
}

/// `base` with `find` replaced by `replace`, written to a scratch study file named after the case.
inline fs::path edited_study(const std::string& base, const std::string& name, const std::string& find, const std::string& replace) {
  std::string text = base;
  const auto at = text.find(find);
  EXPECT_NE(at, std::string::npos) << name << ": the study has no \"" << find << "\"";
  if (at != std::string::npos) text.replace(at, find.size(), replace);
  const fs::path study = temp_path(name + ".toml");
  write(study, text);
  return study;
}

/// A sweep file over the apple's stiffness (`values`, e.g. "\"2 N/mm\", \"4 N/mm\"") and the
/// friction, with `extra` in its [sweep] table; beside table_study() its cases take milliseconds.
inline fs::path table_sweep(const std::string& name, const std::string& values, const std::string& extra = "") {
  const fs::path f = temp_path(name + ".toml");
  write(f, "[sweep]\nmetrics = [\"f_bar\", \"held\", \"pull_out\"]\ngrasp_samples = 20\n" + extra +
               "\n[[sweep.parameters]]\nkey = \"gripper.contact_stiffness\"\nvalues = [" + values +
               "]\n\n[[sweep.parameters]]\nkey = \"gripper.friction\"\nvalues = [0, 0.2]\n");
  return f;
}

/// "--study F " for the thesis gripper on Table VI springs (no hinge FEM).
inline std::string table_study() {
  const fs::path s = temp_path("sweep-table-study.toml");
  std::string text = run("config").out;
  const auto at = text.find("hinge_model = \"fem\"");
  EXPECT_NE(at, std::string::npos);
  text.replace(at, 19, "hinge_model = \"table\"");
  write(s, text);
  return "--study " + s.string() + " ";
}

}  // namespace flexgrip::test
