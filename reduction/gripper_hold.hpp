#pragma once
/// @file The gripper holding an object over time with viscoelastic hinges: the PRBM's
/// equilibrium with each hinge's rotation resisted by g∞ times its elastic model plus Maxwell
/// arms K_i = g_i·K0 (τ_i), integrated with SUNDIALS IDA as a DAE of index 1.

#include "fem/material/prony.hpp"
#include "reduction/planar_mechanism.hpp"

#include <vector>

namespace flexgrip::reduction {

enum class HoldMode {
  force,    ///< the actuator force is held (the slider follows)
  position  ///< the slider is held where the grasp put it (the actuator force relaxes)
};

struct HoldState {
  double time = 0.0;                ///< s
  blm::ForceVector contact_forces;  ///< n_c, N
  Eigen::VectorXd sensor_readings;  ///< SI
  double actuator_force = 0.0;      ///< N (held, or the slider's reaction)
};

struct HoldResult {
  std::vector<HoldState> states;  ///< t = 0⁺ first, then each requested time
  long steps = 0, residual_evaluations = 0, jacobian_evaluations = 0;
  int jacobian_nonzeros = 0;  ///< stored entries of the Jacobian (n² when dense)
};

/// How IDA solves its Newton systems: SUNDIALS dense LU, or the sparse Jacobian (fixed
/// pattern, CSC) with SuiteSparse KLU (docs/creep.md: both measured).
enum class HoldLinearSolver { dense, klu };

/// Holds the grasp of (x, u) for `times` (s, increasing, > 0). Throws std::runtime_error when
/// the initial grasp has no equilibrium or IDA fails, std::invalid_argument for a bad series.
[[nodiscard]] HoldResult hold_grasp(const Mechanism& m, const fem::PronySeries& prony, const blm::ParamVector& x, const blm::InputVector& u,
                                    HoldMode mode, const std::vector<double>& times, HoldLinearSolver linear = HoldLinearSolver::klu);

/// The mechanism with every hinge's rotational stiffness relaxed by `factor` (g(t) at time t,
/// g∞ for the long term): the quasi-elastic gripper after a hold, whose BLM is "the BLM at t".
[[nodiscard]] Mechanism relaxed(const Mechanism& m, double factor);

}  // namespace flexgrip::reduction
