// Viscoelastic FEM benchmarks: one hinge's relaxation curve (0.1 s to 1e5 s) with the 2-D and
// the 3-D model, and a creep curve, each against the Prony series / the reduced IDA model.
// Figures go to docs/performance.md.   ./build/bench/bench_creep [2d|3d|creep|hold|spring|springs]
#include "blm/thesis_dataset.hpp"
#include "fem/hinge_viscoelastic.hpp"
#include "fem/material/neo_hookean.hpp"
#include "reduction/gripper_hold.hpp"
#include "reduction/hinge_model.hpp"
#include "reduction/thesis_gripper.hpp"
#include "reduction/viscoelastic_hinge.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

using namespace flexgrip;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

template <int Dim>
void relaxation(double angle_deg) {
  const auto law = std::make_shared<fem::NeoHookean>(fem::lame_parameters(1.42e9, 0.4));
  const auto series = fem::assumed_pa2200_series();
  const auto times = reduction::log_times(0.1, 1e5, 31);
  const double t0 = now();
  const auto r = fem::hinge_time_response<Dim>(mesh::thesis_hinges()[0], law, series, fem::HeldQuantity::angle,
                                               angle_deg * std::numbers::pi / 180.0, times);
  const double seconds = now() - t0;
  double worst = 0.0;
  for (std::size_t k = 0; k < r.times.size(); ++k)
    worst = std::max(worst, std::abs(r.moments[k] / r.instantaneous_moment / series.relaxation(r.times[k]) - 1.0));
  fmt::print(
      "{}-D relaxation, hinge 1 held at {:g} deg, 31 times 0.1 s..1e5 s: {:.3f} s; {} DOFs, {} time steps ({} rejected), "
      "{} Newton iterations; M(0+) = {:.5g} N·m, M(1e5 s)/M(0+) = {:.4f}; max |M(t)/M(0+) / g(t) - 1| = {:.2e}\n",
      Dim, angle_deg, seconds, r.dofs, r.time_steps, r.rejected_steps, r.newton_iterations, r.instantaneous_moment,
      r.moments.back() / r.instantaneous_moment, worst);
}

void creep_2d(double moment) {
  const auto law = std::make_shared<fem::NeoHookean>(fem::lame_parameters(1.42e9, 0.4));
  const auto series = fem::assumed_pa2200_series();
  const auto times = reduction::log_times(0.1, 1e5, 31);
  const double t0 = now();
  const auto r = fem::hinge_time_response<2>(mesh::thesis_hinges()[0], law, series, fem::HeldQuantity::moment, moment, times);
  const double seconds = now() - t0;
  if (!r.converged) {
    fmt::print("2-D creep under {:g} N·m stopped: {}\n", moment, r.message);
    return;
  }
  const double k0 = r.instantaneous_moment / r.instantaneous_angle;
  const auto ida = reduction::hinge_creep(k0, series, moment, times);
  double worst = 0.0;
  for (std::size_t k = 0; k < r.times.size(); ++k) worst = std::max(worst, std::abs(r.angles[k] / ida.values[k] - 1.0));
  fmt::print(
      "2-D creep, hinge 1 under {:g} N·m, 31 times 0.1 s..1e5 s: {:.3f} s; {} time steps ({} rejected), {} Newton iterations; "
      "θ(0+) = {:.4f} deg, θ(1e5 s)/θ(0+) = {:.4f}; max |θ_FEM/θ_IDA - 1| = {:.2e}\n",
      moment, seconds, r.time_steps, r.rejected_steps, r.newton_iterations, r.instantaneous_angle * 180 / std::numbers::pi,
      r.angles.back() / r.instantaneous_angle, worst);
}

/// The gripper holding the nominal object for 1e5 s, IDA with dense LU and with KLU: best of 5.
void hold() {
  const auto m = reduction::thesis_gripper(reduction::fem_hinge_models(mesh::thesis_hinges(), 1.42e9, 0.4, 2));
  const blm::BlmModel d = blm::thesis_dataset();
  for (auto solver : {reduction::HoldLinearSolver::dense, reduction::HoldLinearSolver::klu}) {
    double best = 1e300;
    reduction::HoldResult r;
    for (int rep = 0; rep < 5; ++rep) {
      const double t0 = now();
      r = reduction::hold_grasp(m, fem::assumed_pa2200_series(), d.x_bar, d.u_bar, reduction::HoldMode::force, {10.0, 60.0, 3600.0, 1e5},
                                solver);
      best = std::min(best, now() - t0);
    }
    fmt::print(
        "gripper hold to 1e5 s, IDA + {}: {:.4f} s (best of 5); {} steps, {} residuals, {} Jacobians, {} stored Jacobian entries; "
        "f1(1e5 s) = {:.6f} N\n",
        solver == reduction::HoldLinearSolver::klu ? "KLU (sparse)" : "dense LU", best, r.steps, r.residual_evaluations,
        r.jacobian_evaluations, r.jacobian_nonzeros, r.states.back().contact_forces(0));
  }
}

/// One hinge's relaxation curve from its reduced spring (IDA), 31 times: best of 20.
void spring() {
  const auto series = fem::assumed_pa2200_series();
  const auto times = reduction::log_times(0.1, 1e5, 31);
  double best = 1e300;
  reduction::TimeCurve c;
  for (int rep = 0; rep < 20; ++rep) {
    const double t0 = now();
    c = reduction::hinge_relaxation(0.1298, series, 1e-3, times);
    best = std::min(best, now() - t0);
  }
  double worst = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k)
    worst = std::max(worst, std::abs(c.values[k] / (0.1298e-3 * series.relaxation(times[k])) - 1.0));
  fmt::print(
      "reduced spring (IDA), hinge 1's relaxation, 31 times 0.1 s..1e5 s: {:.2f} ms (best of 20); max |M/(K0 θ g(t)) - 1| = {:.1e}\n",
      1e3 * best, worst);
}

/// `flexgrip creep`'s computation: the seven hinges' 2-D FEM relaxations, fits and springs.
void springs_from_fem() {
  const double t0 = now();
  const auto law = std::make_shared<fem::NeoHookean>(fem::lame_parameters(1.42e9, 0.4));
  const auto s = reduction::fem_viscoelastic_springs(mesh::thesis_hinges(), law, fem::assumed_pa2200_series());
  std::size_t points = s.empty() ? 0 : s.front().fem_times.size();
  fmt::print("seven hinges' 2-D viscoelastic FEM relaxations ({} times each), NNLS fits, springs: {:.3f} s\n", points, now() - t0);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "all";
  if (what == "all" || what == "2d") {
    relaxation<2>(1.0);
    relaxation<2>(15.0);
  }
  if (what == "all" || what == "creep") {
    creep_2d(2e-3);
    creep_2d(3e-2);
  }
  if (what == "all" || what == "hold") hold();
  if (what == "all" || what == "spring") spring();
  if (what == "all" || what == "springs") springs_from_fem();
  if (what == "all" || what == "3d") relaxation<3>(1.0);
  return 0;
}
