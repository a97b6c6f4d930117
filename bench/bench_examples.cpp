// The grippers of examples/: equilibrium of a new object, the BLM at the nominal grasp, and sensor
// selection over 30 candidates. Figures go to docs/performance.md.
//   ./build/bench/bench_examples [examples folder]
#include "blm/sensor_selection.hpp"
#include "reduction/planar_mechanism.hpp"
#include "study/models.hpp"
#include "study/study_file.hpp"

#include <fmt/format.h>

#include <chrono>
#include <random>
#include <string>

using namespace flexgrip;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

/// 200 new objects x ~ N(x̄, σ²) at the nominal inputs, each solved from the nominal grasp (what
/// the grasp check and the Fig. 11 study do), then the BLM at the nominal grasp, 100 times.
void time_gripper(const std::string& label, const study::Study& s) {
  const auto m = study::frictionless(study::gripper_mechanism(s));
  const auto nominal = study::nominal_grasp(s, m);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 200;
  int iterations = 0, converged = 0;
  double t0 = now();
  for (int k = 0; k < n; ++k) {
    blm::ParamVector x = s.x_bar;
    for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += s.sigma(i) * normal(rng);
    const auto e = reduction::solve_equilibrium(m, x, s.u_nominal, &nominal, &s.x_bar, &s.u_nominal);
    iterations += e.iterations;
    converged += e.converged;
  }
  const double equilibrium = (now() - t0) / n;
  const int reps = 100;
  t0 = now();
  for (int k = 0; k < reps; ++k) (void)reduction::linearise(m, s.x_bar, s.u_nominal, nominal);
  const double blm = (now() - t0) / reps;
  fmt::print("{}: {} bodies ({} unknowns), {} contacts, {} parameters, {} sensors\n", label, m.bodies.size(), m.unknowns(),
             m.contacts.size(), m.param_count(), m.sensors.size());
  fmt::print("  equilibrium of a new object from the nominal grasp: {:.3f} ms ({:.1f} Newton steps on average, {}/{} converged)\n",
             1e3 * equilibrium, static_cast<double>(iterations) / n, converged, n);
  fmt::print("  BLM at the nominal grasp (f̄, J_f, H_f, L_f, s̄, J_s): {:.3f} ms\n", 1e3 * blm);
}

/// Every subset of up to 3 of 30 candidates (4 526 with the empty set), then greedy to 6, on the
/// thesis gripper's regenerated BLM with 30 sensor rows: its 10 and 20 more (random combinations
/// of them, as strain gauges along the leaves read mixtures of angle and load).
void time_selection(const study::Study& s, int samples) {
  const auto m = study::frictionless(study::gripper_mechanism(s));
  auto b = study::linearise_nominal(s, m, study::nominal_grasp(s, m));
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Index base = b.sensor_count();
  Eigen::MatrixXd J(30, b.param_count());
  Eigen::VectorXd z(30);
  J.topRows(base) = b.J_z;
  z.head(base) = b.s_bar;
  std::vector<blm::SensorCandidate> c = s.sensors;
  for (Eigen::Index r = base; r < 30; ++r) {
    const Eigen::Index a = static_cast<Eigen::Index>(rng() % static_cast<std::uint64_t>(base));
    const Eigen::Index d = static_cast<Eigen::Index>(rng() % static_cast<std::uint64_t>(base));
    const double wa = normal(rng), wd = normal(rng);
    J.row(r) = wa * b.J_z.row(a) + wd * b.J_z.row(d);
    z(r) = wa * b.s_bar(a) + wd * b.s_bar(d);
    const auto& ca = s.sensors[static_cast<std::size_t>(a)];
    c.push_back({static_cast<int>(r + 1), ca.kind, ca.unit, ca.sigma, "mixture " + std::to_string(r + 1)});
  }
  b.J_z = J;
  b.s_bar = z;
  b.sensor_names.clear();
  auto o = s.selection_options();
  o.max_subset_size = 3;
  o.monte_carlo.samples = samples;
  double t0 = now();
  const auto all = blm::evaluate_all_subsets(b, s.prior(), c, o);
  const double t_all = now() - t0;
  t0 = now();
  const auto greedy = blm::greedy_selection(b, s.prior(), c, 6, o);
  const double t_greedy = now() - t0;
  fmt::print(
      "sensor selection over 30 candidates, {} Monte-Carlo objects: all {} subsets up to 3 in {:.3f} s, greedy to 6 in {:.3f} s, "
      "total {:.3f} s\n",
      samples, all.size(), t_all, t_greedy, t_all + t_greedy);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "examples";
  const auto thesis = study::load_study("");
  time_gripper("thesis gripper (embedded default)", thesis);
  time_gripper("examples/three-phalanx.toml", study::load_study(dir + "/three-phalanx.toml"));
  time_gripper("examples/parallel-jaw.toml", study::load_study(dir + "/parallel-jaw.toml"));
  time_gripper("examples/thumb.toml", study::load_study(dir + "/thumb.toml"));
  for (int samples : {0, 2000, 10000}) time_selection(thesis, samples);
}
