// PRBM benchmarks: one equilibrium, the BLM regeneration, the 180-sample study.
//   ./build/bench/bench_prbm
#include "blm/thesis_dataset.hpp"
#include "reduction/planar_mechanism.hpp"
#include "reduction/thesis_gripper.hpp"

#include <fmt/format.h>

#include <chrono>
#include <iostream>

using namespace flexgrip;

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}  // namespace

int main() {
  const auto m = reduction::thesis_gripper(reduction::thesis_table_hinge_models());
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
  fmt::print("warm equilibrium: {:.3f} ms\n", 1e3 * (now() - t0) / reps);
  t0 = now();
  const auto b = reduction::linearise(m, x, u, e);
  fmt::print("linearise: {:.3f} ms\n", 1e3 * (now() - t0));
  std::cout << "J_f^T=\n" << b.J_f.transpose() << "\nH_f^T=\n" << b.H_f.transpose() << "\nL_f^T=\n" << b.L_f.transpose() << "\nJ_z^T=\n" << b.J_z.transpose() << "\n";
}
