// flexgrip sweep at scale (issue 15's targets, docs/performance.md): a Latin hypercube over two
// hinges' thicknesses with the 2-D hinge table, the grasp check and the control metrics, run on
// one thread, two threads and two MPI ranks; the per-case cost of a 3-D case; and from them the
// wall time of 10⁵ 3-D cases on a 64-node cluster.
//   ./build/bench/bench_sweep [cases = 200] [3-D cases = 3, or 0 for none] [cores per node = 32]
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

/// Runs `command` (stdout to a file), returns its wall time; the JSON it printed in `out`.
double timed(const std::string& command, nlohmann::json& out) {
  const fs::path json = fs::temp_directory_path() / "bench-sweep.json";
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = std::system((command + " > " + json.string()).c_str());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rc != 0) {
    fmt::print(stderr, "bench_sweep: failed ({}): {}\n", rc, command);
    std::exit(1);
  }
  std::ifstream in(json);
  out = nlohmann::json::parse(in);
  return s;
}

std::string sweep_file(const std::string& name, int cases, const std::string& hinge_model, const std::string& metrics) {
  const fs::path f = fs::temp_directory_path() / name;
  std::ofstream(f) << fmt::format(
      "[sweep]\ndesign = \"latin_hypercube\"\ncases = {}\nseed = 1\nhinge_model = \"{}\"\nmetrics = [{}]\ngrasp_samples = 200\n\n"
      "[[sweep.parameters]]\nkey = \"hinges[3].thickness\"\nmin = \"0.6 mm\"\nmax = \"1.0 mm\"\n\n"
      "[[sweep.parameters]]\nkey = \"hinges[1].thickness\"\nmin = \"0.7 mm\"\nmax = \"1.1 mm\"\n",
      cases, hinge_model, metrics);
  return f.string();
}

}  // namespace

int main(int argc, char** argv) {
  const int cases = argc > 1 ? std::atoi(argv[1]) : 200;
  const int cases_3d = argc > 2 ? std::atoi(argv[2]) : 3;  // 0: the 2-D runs only
  const int cores_per_node = argc > 3 ? std::atoi(argv[3]) : 32;
  const std::string exe = FLEXGRIP_EXE;
  const std::string out = (fs::temp_directory_path() / "bench-sweep-out").string();
  const std::string two_d = sweep_file("bench-sweep-2d.toml", cases, "2d", R"("K0", "strain_margin", "held", "pull_out", "acceleration")");
  const std::string common = " --quiet --json --out " + out + " sweep --no-cache --cache-dir " + out + "-cache --sweep ";
  nlohmann::json j;
  const double t1 = timed(exe + common + two_d + " --threads 1", j);
  const int failed = j["failed"].get<int>();
  fmt::print("2-D sweep, {} cases (hinges 1 and 3 new in each, 200-object grasp check, pull-out): {} failed, {} hinges solved\n", cases,
             failed, j["hinges_solved"].get<int>());
  fmt::print("  1 thread:  {:7.1f} s  ({:.3f} s per case)\n", t1, t1 / cases);
  const double t2 = timed(exe + common + two_d + " --threads 2", j);
  fmt::print("  2 threads: {:7.1f} s  (speed-up {:.2f}, efficiency {:.0f} %)\n", t2, t1 / t2, 50.0 * t1 / t2);
  double tm = 0.0;
  if (std::system("command -v mpirun > /dev/null") == 0) {
    tm = timed("mpirun --allow-run-as-root --oversubscribe -np 2 " + exe + common + two_d, j);
    fmt::print("  2 MPI ranks: {:5.1f} s  (speed-up {:.2f} over 1 thread, efficiency {:.0f} %)\n", tm, t1 / tm, 50.0 * t1 / tm);
  }
  fmt::print("  1000 cases at this rate on 2 cores: {:.0f} s (target 120 s)\n", 1000.0 * (tm > 0.0 ? std::min(t2, tm) : t2) / cases);

  if (cases_3d < 2) {
    fs::remove_all(out);
    fs::remove_all(out + "-cache");
    return 0;
  }
  // a 3-D case's own cost: what n cases take beyond one (whose five unchanged hinges every later
  // case reuses)
  nlohmann::json j1;
  const double t3_one = timed(
      exe + common + sweep_file("bench-sweep-3d1.toml", 1, "3d", R"("K0", "strain_margin", "held", "pull_out")") + " --threads 1", j1);
  const double t3 = timed(
      exe + common + sweep_file("bench-sweep-3d.toml", cases_3d, "3d", R"("K0", "strain_margin", "held", "pull_out")") + " --threads 1", j);
  const double per_3d = (t3 - t3_one) / (cases_3d - 1);
  fmt::print(
      "3-D sweep: 1 case {:.1f} s (seven 3-D hinges and the gripper's 2-D ones), {} cases {:.1f} s: {:.2f} s per further case "
      "(two new 3-D hinges; {:.1f}× a 2-D case)\n",
      t3_one, cases_3d, t3, per_3d, per_3d / (t1 / cases));
  const double efficiency = tm > 0.0 ? t1 / tm / 2.0 : t1 / t2 / 2.0;
  const double cluster = 1e5 * per_3d / (64.0 * cores_per_node * efficiency);
  fmt::print("10⁵ 3-D cases on 64 nodes × {} cores at this per-core rate and {:.0f} % efficiency: {:.0f} s ({:.1f} h)\n", cores_per_node,
             100.0 * efficiency, cluster, cluster / 3600.0);
  fs::remove_all(out);
  fs::remove_all(out + "-cache");
}
