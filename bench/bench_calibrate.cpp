// The thesis gripper calibrated to Appendix C (examples/calibrate-thesis.toml, and with the Table V
// lengths free, calibrate-thesis-lengths.toml): wall time of the whole fit, model evaluations, and
// the cost of one evaluation. Figures go to docs/performance.md
// (issue 14's target: < 30 s on 2 cores).
//   ./build/bench/bench_calibrate [examples folder] [runs]
#include "app/calibrate_command.hpp"
#include "app/commands.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>

using namespace flexgrip;

int main(int argc, char** argv) {
  const std::string folder = argc > 1 ? argv[1] : "examples";
  const int runs = argc > 2 ? std::stoi(argv[2]) : 3;
  const std::string out = (std::filesystem::temp_directory_path() / "bench-calibrate.toml").string();
  for (const char* example : {"calibrate-thesis", "calibrate-thesis-lengths"})
    for (int k = 0; k < runs; ++k) {
      app::GlobalOptions g;
      g.study_path = folder + "/" + example + ".toml";
      g.json = true;
      g.quiet = true;
      std::ostringstream text, err;
      const auto t0 = std::chrono::steady_clock::now();
      app::Context ctx = app::make_context(g, text, err, false);
      app::CalibrateArgs a;
      a.study_out = out;
      if (app::run_calibrate(ctx, a) != app::ExitCode::ok) {
        fmt::print(stderr, "calibration failed: {}\n", err.str());
        return 1;
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const auto j = nlohmann::json::parse(text.str());
      const double fit = j["seconds"].get<double>();
      const int evaluations = j["evaluations"].get<int>();
      std::string misfits;
      for (const auto& m : j["misfits"])
        misfits += fmt::format(" {} {:.2f} %", m["data"].get<std::string>(), 100 * m["after"].get<double>());
      fmt::print(
          "{} run {}: {:.2f} s wall (study read, hinge FEM, fit, report), fit {:.2f} s, {} iterations, {} evaluations ({:.2f} ms "
          "each);{}\n",
          example, k + 1, wall, fit, j["iterations"].get<int>(), evaluations, 1e3 * fit / evaluations, misfits);
    }
  std::filesystem::remove(out);
}
