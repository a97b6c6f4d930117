#pragma once
/// @file Pulling the object out of the PRBM's grasp: the vertical force at which the palm lets go,
/// frictionless or along a loading path with friction (thesis Fig. 15's experiment).

#include "blm/blm_model.hpp"
#include "reduction/planar_mechanism.hpp"

#include <functional>
#include <string>
#include <vector>

namespace flexgrip::reduction {

/// The vertical pull-out force f_e,y at which the palm contact opens (the object leaves the
/// palm), found by bisection to `tolerance` N between 0 and `limit`; the other inputs as `u`.
/// Returns `limit` when the palm still holds there, and −1 when the PRBM fails on the way.
[[nodiscard]] double palm_release_force(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u, const Equilibrium& start,
                                        double limit = 20.0, double tolerance = 1e-3);

/// A pull-out along a loading path with friction that follows it (thesis Fig. 15's experiment):
/// the gripper closes on the object from `start` (a frictionless equilibrium at the inputs
/// `start_u`, every closed contact stuck there) to the actuator force u(2) in steps of
/// `actuator_step`, then the vertical pull-out force f_e,y rises in steps of `pull_step` until the
/// contact `palm` opens; the opening increment is bisected to `tolerance`.
struct PathPullOut {
  double release = -1.0;   ///< f_e,y at which the palm opens, N; `limit` when it still holds there
  bool converged = false;  ///< every increment converged (else `message` says where it stopped)
  int increments = 0;
  std::string message;
};
struct PathPullOutOptions {
  double actuator_step = 0.5;  ///< N
  double pull_step = 0.05;     ///< N
  double limit = 30.0;         ///< N
  double tolerance = 1e-8;     ///< N: fine enough that the release is smooth in the model's parameters (a calibration differences it)
  int palm = 4;                ///< the contact whose opening is the release
};
[[nodiscard]] PathPullOut palm_release_along_path(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u,
                                                  const std::vector<double>& mu, const Equilibrium& start, const blm::InputVector& start_u,
                                                  const PathPullOutOptions& options = {});

/// One increment of the path for the same pull-out on another model of the gripper (the whole
/// gripper as a continuum): the equilibrium at inputs u from the converged state `from`, with
/// `history` moved on when it converged (and left as it was when not), as solve_increment does.
using PathIncrement = std::function<Equilibrium(const blm::InputVector& u, const Equilibrium& from, FrictionHistory& history)>;
/// The same path as above, each increment solved by `increment`; `m` gives the contacts' kinematics
/// (the bodies' poses are the increment's unknowns too).
[[nodiscard]] PathPullOut palm_release_along_path(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u,
                                                  const Equilibrium& start, const blm::InputVector& start_u, const PathIncrement& increment,
                                                  const PathPullOutOptions& options = {});

}  // namespace flexgrip::reduction
