#pragma once
// The thesis gripper's PRBM as the tests of the reduction and of the grasp check use it: hinge
// models from the 2-D FEM of Table VI's hinges, Appendix C's x̄ and ū, the nominal grasp solved tight.
#include "blm/thesis_dataset.hpp"
#include "mesh/hinge_geometry.hpp"
#include "reduction/hinge_model.hpp"
#include "reduction/planar_mechanism.hpp"
#include "reduction/thesis_gripper.hpp"

namespace flexgrip::test_support {

inline const reduction::Mechanism& gripper() {
  static const reduction::Mechanism m = reduction::thesis_gripper(reduction::fem_hinge_models(mesh::thesis_hinges(), 1.42e9, 0.4, 2));
  return m;
}

inline blm::ParamVector x_bar() { return blm::thesis_dataset().x_bar; }
inline blm::InputVector u_bar() { return blm::thesis_dataset().u_bar; }

inline reduction::SolveOptions tight() {
  reduction::SolveOptions o;
  o.tolerance = 1e-11;
  return o;
}

inline const reduction::Equilibrium& nominal() {
  static const reduction::Equilibrium e = reduction::solve_equilibrium(gripper(), x_bar(), u_bar(), nullptr, nullptr, nullptr, tight());
  return e;
}

}  // namespace flexgrip::test_support
