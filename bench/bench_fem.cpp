// FEM benchmarks: the 2-D hinge table and one leaf spring. Figures go to docs/performance.md.
//   ./build/bench/bench_fem
#include "fem/hinge_analysis.hpp"
#include "fem/leaf_spring.hpp"
#include "fem/material/neo_hookean.hpp"
#include "fem/threads.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

using namespace flexgrip;

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}  // namespace

/// One 3-D hinge as `flexgrip hinges --hinge N` solves it: through analyse_hinges, which holds
/// OpenBLAS at one thread (two threads double the CPU and are slower: docs/performance.md).
fem::HingeResponse as_the_cli(const mesh::HingeGeometry& h, const std::shared_ptr<const fem::MaterialLaw>& law,
                              const fem::HingeAnalysisOptions& o) {
  return fem::analyse_hinges<3>({h}, law, 1.42e9, 0.4, o, 1).front();
}

/// `bench_fem sweep A C L`: the full 3-D characterisation of hinge 1 on an A×C×L mesh per leaf;
/// `bench_fem k0 A C L`: its small-angle stiffness only; `bench_fem gap A C L`: the same with a
/// 0.5 mm gap between the leaves (the refinement study of docs/performance.md).
int sweep_3d(int along, int across, int layers, bool k0_only, double gap = 0.0) {
  const auto law = std::make_shared<fem::NeoHookean>(fem::lame_parameters(1.42e9, 0.4));
  fem::HingeAnalysisOptions o;
  if (k0_only) o.angle_intervals = 0;
  o.mesh_3d = {along, across, layers, 2.0};
  o.support_angles = {0.0};
  const double t0 = now();
  auto h = mesh::thesis_hinges()[0];
  h.leaf_gap = gap;
  const auto r = as_the_cli(h, law, o);
  fmt::print(
      "gap {:g} mm, {}x{}x{}: {} DOFs, K0/formula {:.5f}, M(20 deg)/(K0 theta) {:.5f}, {} Newton iterations ({} on a kept factor), {} "
      "steps, {} shifted, {} condensations, assembly {:.2f} s, factorisation {:.2f} s, condensation {:.2f} s, total {:.2f} s\n",
      gap * 1e3, along, across, layers, r.dofs, r.small_angle_stiffness / r.formula_stiffness,
      k0_only ? 1.0 : r.curve.back().moment / (r.small_angle_stiffness * r.curve.back().angle), r.stats.newton_iterations,
      r.stats.kept_factorisations, r.stats.load_steps, r.stats.shifted_factorisations, r.stats.condensations, r.stats.assembly_seconds,
      r.stats.factorisation_seconds, r.stats.condensation_seconds, now() - t0);
  return 0;
}

/// `bench_fem char2d N`: what a sweep asks of each 2-D hinge (K0, the ±20° curve, K(N) at ±1 N,
/// support stiffness at 0° and 10°), the seven thesis hinges N times over; best pass printed.
/// `bench_fem char2d N full-newton`: the same without modified-Newton iterations.
int characterise_2d(int passes, bool keep_factors) {
  const auto law = std::make_shared<fem::NeoHookean>(fem::lame_parameters(1.42e9, 0.4));
  fem::HingeAnalysisOptions o;
  o.axial_loads = {-1.0, 1.0};
  o.support_angles = {0.0, 10.0 * std::numbers::pi / 180.0};
  if (!keep_factors) o.newton.reuse_decrement = 0.0;
  double best = 1e300, worst = 0.0;
  fem::SolveStats s;
  for (int pass = 0; pass < passes; ++pass) {
    s = {};
    const double t0 = now();
    for (const auto& h : mesh::thesis_hinges()) {
      s += fem::analyse_hinge_2d(h, law, 1.42e9, 0.4, o).stats;
    }
    const double t = (now() - t0) / 7.0;
    best = std::min(best, t);
    worst = std::max(worst, t);
  }
  fmt::print(
      "2-D characterisation per hinge (K0, ±20° curve, K(±1 N), support at 0° and 10°), 1 thread: best {:.1f} ms, worst {:.1f} ms over {} "
      "passes; per hinge: {:.1f} Newton iterations ({:.1f} on a kept factor), {:.1f} steps, {:.1f} condensations, assembly {:.1f} ms, "
      "factorisation {:.1f} ms, condensation {:.1f} ms\n",
      1e3 * best, 1e3 * worst, passes, s.newton_iterations / 7.0, s.kept_factorisations / 7.0, s.load_steps / 7.0, s.condensations / 7.0,
      1e3 * s.assembly_seconds / 7.0, 1e3 * s.factorisation_seconds / 7.0, 1e3 * s.condensation_seconds / 7.0);
  return 0;
}

int main(int argc, char** argv) {
  if ((argc == 3 || argc == 4) && std::string(argv[1]) == "char2d") {
    const fem::SerialOpenMp serial;
    const fem::BlasThreads blas(1);
    return characterise_2d(std::stoi(argv[2]), !(argc == 4 && std::string(argv[3]) == "full-newton"));
  }
  if (argc == 5 && (std::string(argv[1]) == "sweep" || std::string(argv[1]) == "k0" || std::string(argv[1]) == "gap"))
    return sweep_3d(std::stoi(argv[2]), std::stoi(argv[3]), std::stoi(argv[4]), std::string(argv[1]) != "sweep",
                    std::string(argv[1]) == "gap" ? 0.5e-3 : 0.0);
  const auto law = std::make_shared<fem::NeoHookean>(fem::lame_parameters(1.42e9, 0.4));
  fmt::print("2-D hinge table, 7 hinges of thesis Table VI: K0, 11-point curve over ±20°, support stiffness at 0°\n");
  fmt::print("{:>6} {:>6} {:>8} {:>8} {:>8} {:>10} {:>10} {:>10}\n", "mesh", "dofs", "K0 err", "Newton", "steps", "assembly", "factor",
             "total");
  for (auto [along, across, grading] : {std::tuple{20, 4, 1.0}, std::tuple{12, 4, 2.0}}) {
    fem::HingeAnalysisOptions o;
    o.mesh = {along, across, grading};
    o.support_angles = {0.0};
    double best = 1e300;
    fem::SolveStats stats;
    int dofs = 0;
    double err = 0;
    for (int rep = 0; rep < 3; ++rep) {
      const double t0 = now();
      stats = {};
      for (const auto& h : mesh::thesis_hinges()) {
        const auto r = fem::analyse_hinge_2d(h, law, 1.42e9, 0.4, o);
        stats += r.stats;
        dofs = r.dofs;
        if (h.id == 1) err = r.small_angle_stiffness / (r.formula_stiffness * 1.000845) - 1.0;  // vs the graded-mesh limit
      }
      best = std::min(best, now() - t0);
    }
    fmt::print("{:>6} {:>6} {:>7.3f}% {:>8} {:>8} {:>9.3f}s {:>9.3f}s {:>9.3f}s   ({}x{}, grading {:g})\n",
               fmt::format("{}x{}", along, across), dofs, 100 * err, stats.newton_iterations, stats.load_steps, stats.assembly_seconds,
               stats.factorisation_seconds, best, along, across, grading);
  }
  fmt::print("\n3-D T10 model (three leaf plates per hinge, gap 0.5 mm), K0 only\n");
  fmt::print("{:>10} {:>7} {:>12} {:>10}\n", "mesh", "dofs", "K0/formula", "time");
  auto h1 = mesh::thesis_hinges()[0];
  h1.leaf_gap = 0.5e-3;
  for (auto m : {mesh::PlateMeshOptions{5, 4, 2, 2.0}, mesh::PlateMeshOptions{10, 8, 2, 2.0}, mesh::PlateMeshOptions{20, 16, 2, 2.0}}) {
    fem::HingeAnalysisOptions o;
    o.angle_intervals = 0;
    o.mesh_3d = m;
    const double t0 = now();
    const auto r = as_the_cli(h1, law, o);
    fmt::print("{:>10} {:>7} {:>12.5f} {:>9.3f}s\n", fmt::format("{}x{}x{}", m.divisions_along, m.divisions_across, m.layers), r.dofs,
               r.small_angle_stiffness / r.formula_stiffness, now() - t0);
  }
  {
    double t0 = now();
    for (auto h : mesh::thesis_hinges()) {
      fem::HingeAnalysisOptions o;
      o.angle_intervals = 0;
      (void)as_the_cli(h, law, o);
    }
    fmt::print("7 hinges, K0 only, default mesh 10x8x2: {:.2f} s\n", now() - t0);
    fem::HingeAnalysisOptions o;
    o.support_angles = {0.0};
    t0 = now();
    const auto r = as_the_cli(h1, law, o);
    fmt::print(
        "hinge 1, full 3-D characterisation (K0, 11-point curve, support stiffness): {:.2f} s, {} Newton iterations, "
        "assembly {:.2f} s, factorisation {:.2f} s; M(20 deg)/(K0 theta) = {:.4f}\n",
        now() - t0, r.stats.newton_iterations, r.stats.assembly_seconds, r.stats.factorisation_seconds,
        r.curve.back().moment / (r.small_angle_stiffness * r.curve.back().angle));
  }
  {
    fem::HingeAnalysisOptions o;
    o.support_angles = {0.0};
    const double t0 = now();
    const int threads = fem::default_solve_threads();
    const auto table = fem::analyse_hinges<3>(mesh::thesis_hinges(), law, 1.42e9, 0.4, o, threads);
    fem::SolveStats s;
    for (const auto& r : table) s += r.stats;
    fmt::print(
        "full 3-D table, 7 hinges (K0, 11-point curve, support stiffness), {} workers: {:.2f} s; summed over hinges: "
        "{} Newton iterations, {} shifted factorisations, assembly {:.2f} s, factorisation {:.2f} s, condensation {:.2f} s\n",
        threads, now() - t0, s.newton_iterations, s.shifted_factorisations, s.assembly_seconds, s.factorisation_seconds,
        s.condensation_seconds);
  }
  fmt::print("\nLeaf spring 100 x 10 x 1 mm, tip force alpha = 10, mesh 100x4 (3593 DOFs)\n");
  const fem::LeafSpring leaf{0.1, 0.01, 0.001};
  const double EI = 1.42e9 * leaf.width * std::pow(leaf.thickness, 3) / 12.0;
  const double t0 = now();
  const auto r = fem::solve_leaf_spring(leaf, law, Eigen::Vector2d(0.0, 10.0 * EI / (leaf.length * leaf.length)), 0.0);
  fmt::print(
      "  v/L = {:.6f} (elastica 0.810609), {} Newton iterations, {} steps, {} cut-backs, assembly {:.3f} s, factorisation {:.3f} s, total "
      "{:.3f} s\n",
      r.tip_displacement.y() / leaf.length, r.stats.newton_iterations, r.stats.load_steps, r.stats.cut_backs, r.stats.assembly_seconds,
      r.stats.factorisation_seconds, now() - t0);
}
