#pragma once
/// @file The Newton corrector through SUNDIALS KINSOL (line search on ‖F‖²) with KLU, for
/// comparison with flexgrip's own energy-line-search Newton (docs/solver.md).

#include "fem/nonlinear_problem.hpp"

namespace flexgrip::fem {

struct KinsolResult {
  bool converged = false;
  long iterations = 0;  ///< nonlinear iterations
  long function_evaluations = 0;
  int flag = 0;  ///< KINSol's return flag
};

/// Solves ∂Π/∂q (q, λ) = 0 from q with KINSOL (KIN_LINESEARCH, exact Newton: the Jacobian is
/// re-evaluated every iteration) and SUNLinSol_KLU on the sparse tangent. An inadmissible trial
/// state (an inverted element) is reported to KINSOL as a recoverable error.
/// @param relative_tolerance  stop when ‖∂Π/∂q‖∞ ≤ tol · ‖internal forces‖ at the start
[[nodiscard]] KinsolResult kinsol_correct(const NonlinearProblem& problem, Eigen::VectorXd& q, double load,
                                          double relative_tolerance = 1e-9, int max_iterations = 25);

}  // namespace flexgrip::fem
