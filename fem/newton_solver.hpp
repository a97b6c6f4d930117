#pragma once
/// @file Newton's method with an energy line search and adaptive load stepping.
///
/// Linear systems: supernodal CHOLMOD (SuiteSparse) with an optimised BLAS; the symbolic
/// analysis is done once per problem and reused for every iteration and load step. A tangent
/// that is not positive definite (past a bifurcation, or far from equilibrium) is shifted by a
/// multiple of its mean diagonal until the factorisation succeeds, which keeps the step a descent
/// direction of the energy (docs/solver.md).

#include "fem/nonlinear_problem.hpp"

#include <memory>
#include <string>
#include <vector>

namespace flexgrip::fem {

/// Which corrector solves each load step.
enum class NonlinearBackend {
  energy_newton,  ///< flexgrip's Newton: energy line search, CHOLMOD (default, docs/solver.md)
  kinsol          ///< SUNDIALS KINSOL (line search on ‖F‖²) with KLU, for comparison
};

struct NewtonOptions {
  NonlinearBackend backend = NonlinearBackend::energy_newton;
  int max_iterations = 25;             ///< per load step
  double relative_tolerance = 1e-8;    ///< ‖∂Π/∂q‖ ≤ tol · force scale
  double absolute_tolerance = 1e-12;   ///< N, for unloaded states
  double decrement_tolerance = 1e-13;  ///< or: Newton decrement −gᵀΔq ≤ tol · energy scale
  int max_line_search = 30;            ///< step halvings
};

struct LoadStepOptions {
  double initial_step = 0.05;  ///< first increment of λ (later steps use a secant predictor)
  double max_step = 0.5;
  double min_step = 1e-4;   ///< below this the solve stops and reports how far it got
  int easy_iterations = 5;  ///< a step that converges in fewer grows the next by 1.5
};

enum class SolveStatus { converged, failed };

/// Schur complements of a problem's tangent onto some of its unknowns, K_c = (Eᵀ H⁻¹ E)⁻¹: the
/// stiffness those DOFs feel with every other unknown relaxed. The symbolic analysis and the
/// tangent's storage are kept between calls on the same problem.
class Condenser {
 public:
  Condenser();
  ~Condenser();
  Condenser(const Condenser&) = delete;
  Condenser& operator=(const Condenser&) = delete;
  /// Throws std::runtime_error when the tangent is not positive definite at (q, λ).
  [[nodiscard]] Eigen::MatrixXd stiffness(const NonlinearProblem& problem, const Eigen::VectorXd& q, double load,
                                          const std::vector<int>& dofs);

 private:
  struct Factor;
  std::unique_ptr<Factor> factor_;
  SparseMatrix H_;
};

/// What a solve did, for reports and benchmarks.
struct SolveStats {
  int newton_iterations = 0;
  int load_steps = 0;
  int cut_backs = 0;
  int shifted_factorisations = 0;
  double assembly_seconds = 0.0;
  double factorisation_seconds = 0.0;
  double condensation_seconds = 0.0;  ///< condensed stiffnesses (assembly, factorisation, solves)
};

struct SolveResult {
  SolveStatus status = SolveStatus::failed;
  double load_reached = 0.0;  ///< last converged λ
  std::string message;        ///< why it stopped short, empty when converged
};

class NewtonSolver {
 public:
  NewtonSolver(NewtonOptions newton = {}, LoadStepOptions steps = {});
  ~NewtonSolver();
  NewtonSolver(const NewtonSolver&) = delete;
  NewtonSolver& operator=(const NewtonSolver&) = delete;

  /// Follows λ from `from` to `to` (q holds the converged state at `from` and receives the state
  /// at the last converged λ). Each step starts from a secant prediction (kept across calls on
  /// the same path) and cuts the increment back on failure.
  SolveResult solve(const NonlinearProblem& problem, Eigen::VectorXd& q, double from, double to);

  /// Forgets the symbolic analysis and the predictor (call when the problem changes).
  void reset_pattern();

  [[nodiscard]] const SolveStats& stats() const { return stats_; }

 private:
  /// Newton at fixed λ; returns true on convergence.
  bool newton(const NonlinearProblem& problem, Eigen::VectorXd& q, double load, int& iterations);

  struct Factor;
  NewtonOptions newton_;
  LoadStepOptions steps_;
  SolveStats stats_;
  std::unique_ptr<Factor> factor_;
  SparseMatrix H_;            // tangent storage, reused across iterations and steps
  Eigen::VectorXd rate_;      // dq/dλ of the last converged step: secant predictor across calls
  double shift_ratio_ = 0.0;  // last diagonal shift that made the tangent factorisable, / mean diagonal
};

}  // namespace flexgrip::fem
