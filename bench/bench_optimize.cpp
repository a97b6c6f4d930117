// flexgrip optimize at its issue's scale (issue 15, docs/performance.md): the thesis gripper's 21
// hinge geometry values (L, h, t of seven hinges) for the largest vertical pull-out force, run
// `runs` times; wall time, designs and gradients, and the pull-out before and after.
//   ./build/bench/bench_optimize [runs = 3]
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const fs::path json = fs::temp_directory_path() / "bench-optimize.json", study = fs::temp_directory_path() / "bench-optimized.toml";
  std::vector<double> walls;
  for (int k = 0; k < runs; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string command = fmt::format("{} --quiet --json optimize --study-out {} > {}", FLEXGRIP_EXE, study.string(), json.string());
    if (const int rc = std::system(command.c_str()); rc != 0) {
      fmt::print(stderr, "bench_optimize: failed ({}): {}\n", rc, command);
      return 1;
    }
    walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::ifstream in(json);
    const auto j = nlohmann::json::parse(in);
    const double seconds = j["seconds"];
    const int gradients = j["gradients"], evaluations = j["evaluations"];
    fmt::print(
        "run {}: {:.1f} s wall ({:.1f} s in the optimiser), {} designs, {} with gradients (21 values each); pull-out {:.4f} → {:.4f} N, "
        "acceleration {:.2f} → {:.2f} m/s², held {:.0f} %, compass moves {}, neighbours better {}/{}\n",
        k + 1, walls.back(), seconds, evaluations, gradients, j["start"]["pull_out"].get<double>(),
        j["optimised"]["pull_out"].get<double>(), j["start"]["acceleration"].get<double>(), j["optimised"]["acceleration"].get<double>(),
        100.0 * j["optimised"]["held"].get<double>(), j["compass_moves"].get<int>(), j["better_neighbours"].get<int>(),
        j["neighbours"].get<int>());
  }
  fmt::print("21-value optimisation of the thesis gripper: {:.1f}–{:.1f} s wall over {} runs (target < 300 s)\n",
             *std::min_element(walls.begin(), walls.end()), *std::max_element(walls.begin(), walls.end()), runs);
  return 0;
}
