// Built against an installed flexgrip (find_package or pkg-config): the small-angle stiffness
// of thesis hinge 1 from the 2-D FEM, N·m/rad, f̄ of the thesis's BLM, N, and K0 of hinge 3 of
// the study file given as the argument (read by the installed study reader), one per line.
#include "blm/thesis_dataset.hpp"
#include "fem/hinge_analysis.hpp"
#include "fem/material/neo_hookean.hpp"
#include "study/study_file.hpp"

#include <cstdio>
#include <memory>

int main(int argc, char** argv) {
  namespace ff = flexgrip::fem;
  const auto law = std::make_shared<ff::NeoHookean>(ff::lame_parameters(1.42e9, 0.4));
  ff::HingeAnalysisOptions o;
  o.angle_intervals = 0;  // K0 only
  std::printf("%.17g\n", ff::analyse_hinge_2d(flexgrip::mesh::thesis_hinges()[0], law, 1.42e9, 0.4, o).small_angle_stiffness);
  const auto d = flexgrip::blm::thesis_dataset();
  for (Eigen::Index i = 0; i < d.f_bar.size(); ++i) std::printf("%.17g\n", d.f_bar(i));
  if (argc < 2) return 0;
  const auto s = flexgrip::study::load_study(argv[1]);
  const auto& m = s.material;
  const auto own = std::make_shared<ff::NeoHookean>(ff::lame_parameters(m.youngs_modulus, m.poisson_ratio));
  for (const auto& h : s.hinges)
    if (h.id == 3) std::printf("%.17g\n", ff::analyse_hinge_2d(h, own, m.youngs_modulus, m.poisson_ratio, o).small_angle_stiffness);
}
