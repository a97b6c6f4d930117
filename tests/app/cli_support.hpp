#pragma once
// Running the flexgrip executable from a test: its exit code, stdout and stderr, within a time
// limit. Shared by the end-to-end tests (test_cli.cpp, test_contract.cpp).

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

}  // namespace flexgrip::test
