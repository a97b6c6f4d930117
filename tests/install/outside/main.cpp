// Built against an installed flexgrip (find_package or pkg-config): the small-angle stiffness
// of thesis hinge 1 from the 2-D FEM, N·m/rad, and f̄ of the thesis's BLM, N, one per line.
#include "blm/thesis_dataset.hpp"
#include "fem/hinge_analysis.hpp"
#include "fem/material/neo_hookean.hpp"

#include <cstdio>
#include <memory>

int main() {
  namespace ff = flexgrip::fem;
  const auto law = std::make_shared<ff::NeoHookean>(ff::lame_parameters(1.42e9, 0.4));
  ff::HingeAnalysisOptions o;
  o.angle_intervals = 0;  // K0 only
  std::printf("%.17g\n", ff::analyse_hinge_2d(flexgrip::mesh::thesis_hinges()[0], law, 1.42e9, 0.4, o).small_angle_stiffness);
  const auto d = flexgrip::blm::thesis_dataset();
  for (Eigen::Index i = 0; i < d.f_bar.size(); ++i) std::printf("%.17g\n", d.f_bar(i));
}
