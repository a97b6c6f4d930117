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
  /// Modified Newton: after an iteration whose decrement −gᵀΔq is below this fraction of the
  /// energy scale, the next iterations keep its factor while each cuts ‖g‖ tenfold (0: never).
  double reuse_decrement = 1e-3;
  /// A kept-factor iteration converges linearly and would stop right at the tolerances, where a
  /// full Newton step overshoots them by orders: it stops only at this fraction of the residual
  /// tolerance, and at its square of the decrement's (the decrement goes as ‖g‖²). 1 ends kept
  /// iterations like full ones (the converged numbers then move at the tolerance: 3e-8 of the
  /// hinges' moments, tests/fem/test_hinge_pins.cpp).
  double kept_tolerance = 1e-3;
};

/// How a load step's first guess is extrapolated from the path's converged states.
enum class Predictor {
  secant,    ///< through the last two (force-driven paths: the leaf spring, 153 → 337 iterations with the quadratic)
  quadratic  ///< through the last three (a hinge's displacement-driven stroke: 4 → 2 iterations per step)
};

struct LoadStepOptions {
  double initial_step = 0.05;  ///< first increment of λ (later steps use a secant predictor)
  double max_step = 0.5;
  double min_step = 1e-4;   ///< below this the solve stops and reports how far it got
  int easy_iterations = 5;  ///< a step that converges in fewer grows the next by 1.5
  Predictor predictor = Predictor::secant;
};

/// The Lagrange polynomial through states[i] at loads[i] (distinct), evaluated at `load`: an
/// interpolation between converged states or an extrapolation beyond them.
[[nodiscard]] Eigen::VectorXd lagrange_point(const std::vector<double>& loads, const std::vector<const Eigen::VectorXd*>& states,
                                             double load);

/// The cubic Hermite through (load0, q0) and (load1, q1) with the rates dq/dλ there, evaluated
/// at `load` (between them: an interpolation to O(h⁴); beyond: an extrapolation).
[[nodiscard]] Eigen::VectorXd hermite_point(double load0, const Eigen::VectorXd& q0, const Eigen::VectorXd& rate0, double load1,
                                            const Eigen::VectorXd& q1, const Eigen::VectorXd& rate1, double load);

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
  /// The condensed stiffness K_c and, with it, X = H⁻¹ E: column k is every unknown's response
  /// to a unit generalised force on dofs[k] (so X K_c e_k is the relaxed response to a unit
  /// displacement of dofs[k] with the other chosen DOFs held).
  struct Condensed {
    Eigen::MatrixXd stiffness;  ///< dofs × dofs
    Eigen::MatrixXd response;   ///< unknowns × dofs
  };
  [[nodiscard]] Condensed condense(const NonlinearProblem& problem, const Eigen::VectorXd& q, double load, const std::vector<int>& dofs);
  /// H⁻¹ rhs with the factor of the last condensed tangent.
  [[nodiscard]] Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const;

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
  int kept_factorisations = 0;  ///< modified-Newton iterations that solved with the previous factor
  double assembly_seconds = 0.0;
  double factorisation_seconds = 0.0;
  double condensation_seconds = 0.0;  ///< condensed stiffnesses (assembly, factorisation, solves)
  int condensations = 0;              ///< condensed stiffnesses, a factorisation each

  /// Sums another solve's statistics into these (a table's, a benchmark's).
  SolveStats& operator+=(const SolveStats& o) {
    newton_iterations += o.newton_iterations;
    load_steps += o.load_steps;
    cut_backs += o.cut_backs;
    shifted_factorisations += o.shifted_factorisations;
    kept_factorisations += o.kept_factorisations;
    assembly_seconds += o.assembly_seconds;
    factorisation_seconds += o.factorisation_seconds;
    condensation_seconds += o.condensation_seconds;
    condensations += o.condensations;
    return *this;
  }
};

struct SolveResult {
  bool converged = false;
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
  /// at the last converged λ). Each step starts from a prediction extrapolated through the
  /// path's last converged states (kept across calls that continue the path; the options'
  /// predictor) and cuts the increment back on failure.
  SolveResult solve(const NonlinearProblem& problem, Eigen::VectorXd& q, double from, double to);
  /// As solve(), the first increment `first_step` (e.g. the whole of to − from for a near-linear
  /// load, halved on failure as any step).
  SolveResult solve(const NonlinearProblem& problem, Eigen::VectorXd& q, double from, double to, double first_step);

  /// Forgets the symbolic analysis and the predictor. (A tangent of another size or number of
  /// nonzeros is analysed anew by itself; a path whose last state is not the given one restarts.)
  void reset_pattern();
  /// Forgets the predictor only: the next solve follows another path with the same tangent pattern.
  void reset_path() { path_.clear(); }
  /// Begins a path at (λ, q) with its known rate dq/dλ (e.g. from a condensed tangent), so that
  /// the first steps are predicted along it (then by a quadratic through it and the next state);
  /// with its curvature d²q/dλ² too, the first step is predicted by the Taylor quadratic.
  void begin_path(double load, const Eigen::VectorXd& q, const Eigen::VectorXd& rate, const Eigen::VectorXd& curvature = {}) {
    path_ = {{load, q, rate, curvature}};
  }

  /// The rate dq/dλ of the path at its last converged state (e.g. from the condensed tangent
  /// there): the next steps are predicted by the cubic Hermite through the last two states with
  /// their rates.
  void set_rate(const Eigen::VectorXd& rate) {
    if (!path_.empty()) path_.back().rate = rate;
  }

  [[nodiscard]] const SolveStats& stats() const { return stats_; }

 private:
  /// Newton at fixed λ; returns true on convergence.
  bool newton(const NonlinearProblem& problem, Eigen::VectorXd& q, double load, int& iterations);

  struct Factor;
  NewtonOptions newton_;
  LoadStepOptions steps_;
  SolveStats stats_;
  std::unique_ptr<Factor> factor_;
  SparseMatrix H_;  // tangent storage, reused across iterations and steps
  struct PathPoint {
    double load;
    Eigen::VectorXd q;
    Eigen::VectorXd rate;       // dq/dλ where known (begin_path, set_rate), else empty
    Eigen::VectorXd curvature;  // d²q/dλ² where known (the path's first point), else empty
  };
  /// The first guess at λ: extrapolated through the path's last converged states (the last
  /// three when `quadratic`, else the last two), or from its known initial rate.
  [[nodiscard]] Eigen::VectorXd predict(double load, bool quadratic) const;
  std::vector<PathPoint> path_;  // the last (up to three) converged states of the path, oldest first
  double shift_ratio_ = 0.0;     // last diagonal shift that made the tangent factorisable, / mean diagonal
};

}  // namespace flexgrip::fem
