// PRBM benchmarks: one equilibrium, the BLM regeneration, the 180-sample study.
//   ./build/bench/bench_prbm
#include "blm/confidence.hpp"
#include "blm/thesis_dataset.hpp"
#include "mesh/hinge_geometry.hpp"
#include "reduction/blm_validation.hpp"
#include "reduction/planar_mechanism.hpp"
#include "reduction/pull_out.hpp"
#include "reduction/thesis_gripper.hpp"
#include "study/grasp_check.hpp"

#include <fmt/format.h>

#include <chrono>
#include <iostream>
#include <random>

using namespace flexgrip;

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}  // namespace

int main() {
  double tm = now();
  const auto models = reduction::fem_hinge_models(mesh::thesis_hinges(), 1.42e9, 0.4, 2);
  fmt::print("hinge models from the 2-D FEM: {:.3f} s\n", now() - tm);
  tm = now();
  const auto m = reduction::thesis_gripper(models);
  fmt::print("gripper (unloaded pose): {:.3f} ms\n", 1e3 * (now() - tm));
  const blm::BlmModel thesis = blm::thesis_dataset();
  const blm::ParamVector x = thesis.x_bar;
  const blm::InputVector u = thesis.u_bar;
  double t0 = now();
  const auto e = reduction::solve_equilibrium(m, x, u);
  fmt::print("cold equilibrium: {:.3f} ms, {} iterations, converged {}, {}\n", 1e3 * (now() - t0), e.iterations, e.converged, e.message);
  std::cout << "f = " << e.contact_forces.transpose() << "\ns = " << e.sensor_readings.transpose() << "\n";
  t0 = now();
  const int reps = 100;
  for (int i = 0; i < reps; ++i) (void)reduction::solve_equilibrium(m, x, u, &e);
  fmt::print("re-solve from its own converged state (the floor: one residual and tangent): {:.3f} ms\n", 1e3 * (now() - t0) / reps);
  // 200 new objects and inputs (x ~ N(x̄, 1 mm²), f_a ~ U(12, 30) N), the same draw each time,
  // solved from the gripper's default start or from the nominal grasp's equilibrium (what the
  // grasp check and the Fig. 11 study do: a neighbouring equilibrium, not the solution itself)
  const auto new_objects = [&](const char* start, const reduction::Equilibrium* from) {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> normal(0.0, 1e-3);
    std::uniform_real_distribution<double> fa(12.0, 30.0);
    int iterations = 0, converged = 0;
    const int n = 200;
    const double t1 = now();
    for (int k = 0; k < n; ++k) {
      blm::ParamVector xs = x;
      for (int i = 0; i < 12; ++i) xs(i) += normal(rng);
      blm::InputVector us = u;
      us(2) = fa(rng);
      const auto es = from ? reduction::solve_equilibrium(m, xs, us, from, &x, &u) : reduction::solve_equilibrium(m, xs, us);
      iterations += es.iterations;
      converged += es.converged;
    }
    fmt::print(
        "equilibrium of a new object (x ~ N(x̄, 1 mm²), f_a ~ U(12, 30) N) from {}: {:.3f} ms, {:.1f} Newton iterations on "
        "average, {}/{} converged\n",
        start, 1e3 * (now() - t1) / n, static_cast<double>(iterations) / n, converged, n);
  };
  new_objects("the default start", nullptr);
  new_objects("the nominal grasp's equilibrium", &e);
  t0 = now();
  const auto b = reduction::linearise(m, x, u, e);
  fmt::print("linearise: {:.3f} ms\n", 1e3 * (now() - t0));
  std::cout << "J_f^T=\n"
            << b.J_f.transpose() << "\nH_f^T=\n"
            << b.H_f.transpose() << "\nL_f^T=\n"
            << b.L_f.transpose() << "\nJ_z^T=\n"
            << b.J_z.transpose() << "\n";
  t0 = now();
  const auto c = reduction::compare_blm_with_prbm(m, b, e);
  fmt::print("180-sample study: {:.3f} s; kept all contacts {}, lost a contact {}, failed {}\n", now() - t0, c.kept_all, c.lost_contact,
             c.failed);
  const auto prior = blm::make_prior(b.x_bar, blm::ParamVector::Constant(b.x_bar.size(), 1e-3));
  // the study's confidence settings, 95 % per constraint and 95 % jointly over the ten; seed 2 is
  // what `flexgrip run` draws with (the study's seed + 1), seed 7 another draw of 200 objects
  const double per_constraint = blm::z_score(0.95, blm::ConfidenceMode::per_constraint, 10);
  const double joint = blm::z_score(0.95, blm::ConfidenceMode::joint, 10);
  for (const auto& [z, seed] : {std::pair{per_constraint, 2}, std::pair{joint, 2}, std::pair{per_constraint, 7}, std::pair{joint, 7}}) {
    study::GraspCheckOptions go;
    go.control.z_score = z;
    go.seed = static_cast<std::uint64_t>(seed);
    t0 = now();
    const auto g = study::check_grasps(m, b, e, prior, blm::thesis_sensor_candidates(), go);
    fmt::print(
        "grasp check, sensors 2,8,10, s = {:.6g}, seed {}: {} samples in {:.3f} s: held {}, crushed {}, dropped {}, infeasible {}, "
        "failed {}; forces {:.2f}..{:.2f} N, mean f_e {:.2f} N\n",
        z, seed, g.samples, now() - t0, g.held, g.crushed, g.dropped, g.infeasible, g.failed, g.min_force, g.max_force,
        g.mean_external_force);
  }
  fmt::print("options (docs/gripper-model.md): nominal forces [N] and the pull-out force f_e,y at which the palm lets go\n");
  for (double mu : {0.0, 0.1, 0.3, 0.5}) {
    auto mf = m;
    mf.friction = mu;
    t0 = now();
    const auto ef = reduction::solve_equilibrium(mf, x, u);
    const double release = reduction::palm_release_force(mf, x, u, ef);
    fmt::print("  friction {:.1f}: f = {:.3f} {:.3f} {:.3f} {:.3f} {:.3f}; palm released at f_e,y = {:.3f} N ({:.3f} s)\n", mu,
               ef.contact_forces(0), ef.contact_forces(1), ef.contact_forces(2), ef.contact_forces(3), ef.contact_forces(4), release,
               now() - t0);
  }
  {
    auto ml = m;
    ml.load_dependence = false;
    const auto el = reduction::solve_equilibrium(ml, x, u);
    const auto bl = reduction::linearise(ml, x, u, el);
    fmt::print(
        "  load dependence off: f = {:.3f} {:.3f} {:.3f} {:.3f} {:.3f}; max |ΔJ_f| {:.2f} N/m of {:.2f}; max |ΔH_f| {:.3f} 1/m of {:.3f}; "
        "palm released at {:.3f} N\n",
        el.contact_forces(0), el.contact_forces(1), el.contact_forces(2), el.contact_forces(3), el.contact_forces(4),
        (bl.J_f - b.J_f).cwiseAbs().maxCoeff(), b.J_f.cwiseAbs().maxCoeff(), (bl.H_f - b.H_f).cwiseAbs().maxCoeff(),
        b.H_f.cwiseAbs().maxCoeff(), reduction::palm_release_force(ml, x, u, el));
    const auto mt = reduction::thesis_gripper(reduction::thesis_table_hinge_models());
    const auto et = reduction::solve_equilibrium(mt, x, u);
    const auto bt = reduction::linearise(mt, x, u, et);
    fmt::print("  Table VI hinge models: f = {:.3f} {:.3f} {:.3f} {:.3f} {:.3f}; max |ΔJ_f| {:.2f} N/m\n", et.contact_forces(0),
               et.contact_forces(1), et.contact_forces(2), et.contact_forces(3), et.contact_forces(4),
               (bt.J_f - b.J_f).cwiseAbs().maxCoeff());
  }
  for (int i = 0; i < 5; ++i) {
    const auto& s = c.errors[static_cast<std::size_t>(i)];
    fmt::print("  f{}: errors / f̄: linear mean {:.2f} % p90 {:.2f} %, bi-linear mean {:.2f} % p90 {:.2f} % max {:.3f} N\n", i + 1,
               100 * s.mean_linear, 100 * s.p90_linear, 100 * s.mean_bilinear, 100 * s.p90_bilinear, s.max_bilinear_abs);
  }
}
