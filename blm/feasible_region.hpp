#pragma once
/// @file The control law's feasible region in the (f_a, f_e) plane (thesis Fig. 6): the largest
/// admissible external force over a range of actuator forces, and the line where each chance
/// constraint closes. Constraints whose lines coincide (a symmetric gripper's left and right
/// contacts) are one line, named by all of them.

#include "blm/control_law.hpp"

#include <vector>

namespace flexgrip::blm {

struct FeasibleRegion {
  std::vector<double> fa, fe;  ///< the envelope: f_e = max_external_force(f_a) where ≥ 0, N
  /// A constraint that caps f_e: where it closes, f_e(f_a), over the f_a where that lies in
  /// [0, fe_max]. `constraints` are 0-based indices j (contact j/2, its lower bound for even j,
  /// upper for odd), every one whose line this is.
  struct Bound {
    std::vector<int> constraints;
    std::vector<double> fa, fe;
  };
  std::vector<Bound> bounds;
  /// A constraint that does not depend on f_e: the actuator force where it closes.
  struct Wall {
    std::vector<int> constraints;
    double fa = 0.0;
  };
  std::vector<Wall> walls;
};

/// The region over f_a in [fa0, fa1] at `steps` + 1 points. Lines within `tolerance` (N) of each
/// other at every point are merged.
[[nodiscard]] FeasibleRegion feasible_region(const ControlProblem& cp, double fa0, double fa1, int steps = 200, double fe_max = 20.0,
                                             double tolerance = 1e-9);

}  // namespace flexgrip::blm
