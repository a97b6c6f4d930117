// Benchmarks of the blm layer on the thesis dataset. Figures go to docs/performance.md.
//   ./build/bench/bench_blm
#include "blm/control_law.hpp"
#include "blm/sensor_selection.hpp"
#include "blm/thesis_dataset.hpp"

#include <benchmark/benchmark.h>

namespace fb = flexgrip::blm;

namespace {

fb::Gaussian prior() { return fb::make_prior(fb::thesis_dataset().x_bar, fb::ParamVector::Constant(12, fb::thesis_parameter_sigma)); }

// The target: all 175 subsets of up to 3 of 10 sensors (plus the empty set), 10,000
// Monte-Carlo objects each, eigenvalues and both control optima per subset. Target < 0.5 s.
void all_subsets(benchmark::State& state) {
  const auto model = fb::thesis_dataset();
  const auto cands = fb::thesis_sensor_candidates();
  fb::SelectionOptions opt;
  opt.monte_carlo.samples = static_cast<int>(state.range(0));
  std::size_t n = 0;
  for (auto _ : state) {
    auto all = fb::evaluate_all_subsets(model, prior(), cands, opt);
    n = all.size();
    benchmark::DoNotOptimize(all);
  }
  state.counters["subsets"] = static_cast<double>(n);
}
BENCHMARK(all_subsets)->Arg(10000)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void draw_samples(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(fb::draw_samples(prior(), 10, {10000, 1}));
}
BENCHMARK(draw_samples)->Unit(benchmark::kMillisecond);

void kalman_update(benchmark::State& state) {
  const auto model = fb::thesis_dataset();
  const auto s = fb::make_sensor_model(model, fb::thesis_sensor_candidates(), {2, 8, 10});
  const auto p = prior();
  for (auto _ : state) benchmark::DoNotOptimize(fb::estimate_parameters(p, s, Eigen::VectorXd()));
}
BENCHMARK(kalman_update)->Unit(benchmark::kMicrosecond);

void control_law(benchmark::State& state) {
  const auto model = fb::thesis_dataset();
  const auto s = fb::make_sensor_model(model, fb::thesis_sensor_candidates(), {2, 8, 10});
  const auto post = fb::estimate_parameters(prior(), s, Eigen::VectorXd());
  int steps = 0;
  for (auto _ : state) {
    auto r = fb::solve_control(model, post.mean, post.cov, fb::Direction::y, {});
    steps = r.iterations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["bisection_steps"] = steps;
}
BENCHMARK(control_law)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
