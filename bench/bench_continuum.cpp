// The whole-gripper continuum model (issue 35): the thesis gripper's nominal grasp with every
// hinge its own 2-D FEM, against the PRBM; timings of the solve.
//   ./build/bench/bench_continuum [runs]
#include "reduction/continuum_gripper.hpp"
#include "study/models.hpp"
#include "study/study_file.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>

using namespace flexgrip;

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 3;
  const study::Study s = study::parse_study(study::default_study_text(), "<default>");
  double t = now();
  const auto m = study::frictionless(study::gripper_mechanism(s));
  const auto nominal = study::nominal_grasp(s, m);
  fmt::print("PRBM (hinge models and nominal grasp): {:.2f} s\n", now() - t);
  std::vector<reduction::ContinuumHingeDesign> designs;
  for (const auto& h : s.hinges) designs.push_back({h, 1.0});
  for (int r = 0; r < runs; ++r) {
    t = now();
    reduction::ContinuumGripper<2> g(m, designs, study::material_law(s.material));
    const double built = now() - t;
    const auto c = g.solve(s.x_bar, s.u_nominal, nominal.q);
    fmt::print("2-D continuum: meshed {:.3f} s, solved {:.3f} s, {} iterations, {} FEM unknowns in {} hinges, converged {} {}\n", built,
               c.seconds, c.equilibrium.iterations, c.hinge_dofs, c.hinges.size(), c.equilibrium.converged, c.equilibrium.message);
    if (r + 1 < runs) continue;
    for (Eigen::Index k = 0; k < nominal.contact_forces.size(); ++k)
      fmt::print("  contact {}: PRBM {:8.4f} N, continuum {:8.4f} N, error {:+.2f} %\n", study::contact_name(m, static_cast<int>(k)),
                 nominal.contact_forces(k), c.equilibrium.contact_forces(k),
                 100 * (nominal.contact_forces(k) - c.equilibrium.contact_forces(k)) / c.equilibrium.contact_forces(k));
    for (Eigen::Index k = 0; k < nominal.sensor_readings.size(); ++k)
      fmt::print("  sensor {} {}: PRBM {:.6g}, continuum {:.6g}\n", k + 1, m.sensors[static_cast<std::size_t>(k)].name,
                 nominal.sensor_readings(k), c.equilibrium.sensor_readings(k));
  }
}
