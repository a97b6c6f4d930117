// The thesis gripper calibrated to Appendix C (examples/calibrate-thesis.toml, and with the Table V
// lengths free, calibrate-thesis-lengths.toml): wall time of the whole fit, model evaluations, and
// the cost of one evaluation, with the implicit derivatives (the default) and with central
// differences of re-solved models; and the leaves of a printed thesis gripper fitted to readings of
// each (21 free leaf offsets, every hinge's FEM meshing its own leaves). Figures go to
// docs/performance.md (target: < 30 s on 2 cores).
//   ./build/bench/bench_calibrate [examples folder] [runs]
#include "study/calibration.hpp"
#include "study/calibration_file.hpp"
#include "study/study_file.hpp"

#include <fmt/format.h>

#include <Eigen/Core>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

using namespace flexgrip;

namespace {

/// The 21 leaves of the thesis gripper off the drawing by ±0.2 mm (alternating), each read once
/// exactly (σ 10 µm): the fit's time is the hinges' FEM, one hinge per Jacobian column.
void printed_leaves(int run) {
  const study::Study drawn = study::parse_study(std::string(study::default_study_text()), "default");
  study::CalibrationProblem p;
  study::ThicknessTarget readings;
  readings.name = "micrometer";
  for (const auto& h : drawn.hinges)
    for (int leaf = 1; leaf <= 3; ++leaf) {
      p.free.push_back({fmt::format("hinges[{}].leaf_offsets[{}]", h.id, leaf), "mm", 0.0, -0.35, 0.35, {}, {}});
      readings.readings.push_back({h.id, leaf, h.thickness + (p.free.size() % 2 ? 2e-4 : -2e-4), 1e-5});
    }
  p.thicknesses.push_back(readings);
  p.study_at = [drawn](const Eigen::VectorXd& v) {
    study::Study s = drawn;
    for (std::size_t i = 0; i < s.hinges.size(); ++i)
      for (std::size_t leaf = 0; leaf < 3; ++leaf) s.hinges[i].leaf_offsets[leaf] = v(static_cast<Eigen::Index>(3 * i + leaf)) * 1e-3;
    return s;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = study::calibrate(p);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print("printed leaves (21 free, 21 readings) run {}: {:.2f} s wall, {} iterations, {} evaluations, cost {:.3g}\n", run, wall,
             r.iterations, r.evaluations, r.cost_after);
}

}  // namespace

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
        const auto t0 = std::chrono::steady_clock::now();
        study::CalibrationResult r;
        try {
          const study::Study st = study::load_study(variant);
          const auto setup = study::read_calibration_setup(st, text, variant, variant);
          r = study::calibrate(setup.problem);
          std::ofstream(out) << study::calibrated_study_text(setup, r);
        } catch (const std::exception& e) {
          std::filesystem::remove(variant);
          fmt::print(stderr, "calibration failed: {}\n", e.what());
          return 1;
        }
        std::filesystem::remove(variant);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::string misfits;
        for (const auto& m : r.misfits) misfits += fmt::format(" {} {:.2f} %", m.name, 100 * m.after);
        fmt::print(
            "{} ({}) run {}: {:.2f} s wall (study read, hinge FEM, fit, calibrated study), fit {:.2f} s, {} iterations, {} evaluations "
            "({:.2f} ms each);{}\n",
            example, derivatives, k + 1, wall, r.seconds, r.iterations, r.evaluations, 1e3 * r.seconds / r.evaluations, misfits);
      }
  std::filesystem::remove(out);
  for (int k = 0; k < runs; ++k) printed_leaves(k + 1);
}
