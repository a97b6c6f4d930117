// The thesis gripper calibrated to Appendix C (examples/calibrate-thesis.toml, and with the Table V
// lengths free, calibrate-thesis-lengths.toml): wall time of the whole fit, model evaluations, and
// the cost of one evaluation, with the implicit derivatives (the default) and with central
// differences of re-solved models. Figures go to docs/performance.md (issue 14's target: < 30 s on
// 2 cores).
//   ./build/bench/bench_calibrate [examples folder] [runs]
#include "app/calibrate_command.hpp"
#include "app/commands.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using namespace flexgrip;

int main(int argc, char** argv) {
  const std::string folder = argc > 1 ? argv[1] : "examples";
  const int runs = argc > 2 ? std::stoi(argv[2]) : 3;
  const std::string out = (std::filesystem::temp_directory_path() / "bench-calibrate.toml").string();
  for (const char* example : {"calibrate-thesis", "calibrate-thesis-lengths"})
    for (const char* derivatives : {"implicit", "differences"})
      for (int k = 0; k < runs; ++k) {
        // the example with its [calibrate] table asking for these derivatives, beside it
        const std::string path = folder + "/" + example + ".toml";
        std::ifstream in(path);
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const auto at = text.find("[calibrate]\n");
        if (at == std::string::npos) {
          fmt::print(stderr, "{}: no [calibrate] table\n", path);
          return 1;
        }
        text.insert(at + 12, fmt::format("derivatives = \"{}\"\n", derivatives));
        const std::string variant = folder + "/.bench-" + example + ".toml";
        std::ofstream(variant) << text;
        app::GlobalOptions g;
        g.study_path = variant;
        g.json = true;
        g.quiet = true;
        std::ostringstream report, err;
        const auto t0 = std::chrono::steady_clock::now();
        app::Context ctx = app::make_context(g, report, err, false);
        app::CalibrateArgs a;
        a.study_out = out;
        const auto code = app::run_calibrate(ctx, a);
        std::filesystem::remove(variant);
        if (code != app::ExitCode::ok) {
          fmt::print(stderr, "calibration failed: {}\n", err.str());
          return 1;
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const auto j = nlohmann::json::parse(report.str());
        const double fit = j["seconds"].get<double>();
        const int evaluations = j["evaluations"].get<int>();
        std::string misfits;
        for (const auto& m : j["misfits"])
          misfits += fmt::format(" {} {:.2f} %", m["data"].get<std::string>(), 100 * m["after"].get<double>());
        fmt::print(
            "{} ({}) run {}: {:.2f} s wall (study read, hinge FEM, fit, report), fit {:.2f} s, {} iterations, {} evaluations ({:.2f} ms "
            "each);{}\n",
            example, derivatives, k + 1, wall, fit, j["iterations"].get<int>(), evaluations, 1e3 * fit / evaluations, misfits);
      }
  std::filesystem::remove(out);
}
