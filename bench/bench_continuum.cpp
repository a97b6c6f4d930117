// The whole-gripper continuum model (issue 35) on the thesis gripper: the 2-D nominal grasp from
// the PRBM's (cold: every hinge placed from the unloaded state), its BLM, a 200-object check
// (warm starts), and the 3-D nominal grasp; each `runs` times, with the peak memory.
//   ./build/bench/bench_continuum [runs] [--no-3d]
#include "reduction/blm_validation.hpp"
#include "reduction/continuum_gripper.hpp"
#include "study/models.hpp"
#include "study/stages.hpp"
#include "study/study_file.hpp"

#include <fmt/format.h>

#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <cstring>

using namespace flexgrip;

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
double peak_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}
}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 3;
  const bool solid = !(argc > 2 && std::strcmp(argv[2], "--no-3d") == 0);
  const study::Study s = study::parse_study(study::default_study_text(), "<default>");
  double t = now();
  const auto m = study::frictionless(study::gripper_mechanism(s));
  const auto nominal = study::nominal_grasp(s, m);
  const auto prbm_blm = study::linearise_nominal(s, m, nominal);
  fmt::print("PRBM (hinge models, gripper, nominal grasp, BLM): {:.2f} s\n", now() - t);
  std::vector<reduction::ContinuumHingeDesign> designs;
  for (const auto& h : s.hinges) designs.push_back({h, 1.0});
  const auto law = study::material_law(s.material);
  const auto comparison = reduction::compare_blm_with_prbm(m, prbm_blm, nominal, study::comparison_options(s, 200));
  for (int r = 0; r < runs; ++r) {
    reduction::ContinuumGripper<2> g(m, designs, law);
    const auto c = g.solve(s.x_bar, s.u_nominal, nominal.q);
    t = now();
    const auto b = g.linearise(s.x_bar, s.u_nominal, c);
    const double blm = now() - t;
    t = now();
    int solved = 0, failed = 0;
    for (const auto& sample : comparison.samples) {
      if (!sample.converged || !sample.all_contacts) continue;
      const auto e = reduction::solve_equilibrium(m, sample.x, sample.u, &nominal, &s.x_bar, &s.u_nominal);
      const auto cs = g.solve(sample.x, sample.u, e.q);
      ++(cs.equilibrium.converged ? solved : failed);
    }
    fmt::print(
        "2-D run {}: nominal grasp {:.3f} s ({} iterations, {} unknowns in {} hinges); BLM {:.3f} s ({:.2f}x the grasp); {} objects {:.1f} "
        "s "
        "({} failed); peak {:.0f} MB\n",
        r + 1, c.seconds, c.equilibrium.iterations, c.hinge_dofs, c.hinges.size(), blm, blm / c.seconds, solved, now() - t, failed,
        peak_mb());
    (void)b;
  }
  if (!solid) return 0;
  for (int r = 0; r < runs; ++r) {
    reduction::ContinuumGripper<3> g(m, designs, law);
    const auto c = g.solve(s.x_bar, s.u_nominal, nominal.q);
    fmt::print("3-D run {}: nominal grasp {:.2f} s ({} iterations, {} unknowns), converged {}; peak {:.0f} MB\n", r + 1, c.seconds,
               c.equilibrium.iterations, c.hinge_dofs, c.equilibrium.converged, peak_mb());
  }
}
