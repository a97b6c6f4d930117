#include "fem/newton_solver.hpp"
#include "errors/errors.hpp"

#include "fem/kinsol_corrector.hpp"
#include "fem/threads.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/LU>

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <chrono>
#include <cmath>

namespace flexgrip::fem {

namespace {
/// LLᵀ (an indefinite matrix fails instead of giving LDLᵀ) and silent: library code never prints,
/// a failed factorisation is reported through info().
void configure(Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower>& llt) {
  llt.cholmod().final_ll = 1;
  llt.cholmod().print = 0;
  llt.cholmod().error_handler = nullptr;
}

/// The symbolic analysis again when the tangent's pattern is not the analysed one (another size
/// or number of nonzeros: a problem with other unknowns), else kept.
void analyse_if_new(Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower>& llt, int& size, Eigen::Index& nonzeros,
                    const SparseMatrix& H) {
  if (size == H.rows() && nonzeros == H.nonZeros()) return;
  llt.analyzePattern(H);
  size = static_cast<int>(H.rows());
  nonzeros = H.nonZeros();
}
}  // namespace

struct NewtonSolver::Factor {
  // CHOLMOD chooses supernodal or simplicial from the flop count of the analysis (supernodal
  // for 3-D meshes; simplicial for thin 2-D strips, 5x faster there: docs/solver.md). final_ll
  // makes an indefinite tangent fail the factorisation instead of giving an LDLᵀ.
  Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower> llt;
  Factor() { configure(llt); }
  int size = -1;  // of the analysed pattern; −1 before the first analysis
  Eigen::Index nonzeros = -1;
};

NewtonSolver::NewtonSolver(NewtonOptions newton, LoadStepOptions steps)
    : newton_(newton), steps_(steps), factor_(std::make_unique<Factor>()) {}

NewtonSolver::~NewtonSolver() = default;

void NewtonSolver::reset_pattern() {
  factor_ = std::make_unique<Factor>();
  H_ = SparseMatrix();
  path_.clear();  // the shift ratio is kept: the next problem is usually the same body
}

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

bool NewtonSolver::newton(const NonlinearProblem& problem, Eigen::VectorXd& q, double load, int& iterations) {
  if (newton_.backend == NonlinearBackend::kinsol) {
    const auto t0 = std::chrono::steady_clock::now();
    const KinsolResult k = kinsol_correct(problem, q, load, newton_.relative_tolerance, newton_.max_iterations);
    iterations = static_cast<int>(k.iterations);
    stats_.newton_iterations += iterations;
    stats_.factorisation_seconds += seconds_since(t0);  // KINSOL's time, assembly included
    return k.converged;
  }
  const SerialOpenMp serial;  // CHOLMOD's OpenMP team costs more than it gains (fem/threads.hpp)
  Eigen::VectorXd g, dq, g_trial;
  SparseMatrix& H = H_;
  double scale = 0.0, scale_trial = 0.0;
  // the energy and the gradient in one pass, at the start and at each trial of the line search:
  // an accepted trial's gradient is the next iteration's
  auto t_start = std::chrono::steady_clock::now();
  double energy = problem.energy_and_gradient(q, load, g, scale);
  stats_.assembly_seconds += seconds_since(t_start);
  if (!std::isfinite(energy)) return false;
  // Modified Newton near the solution: after a full iteration whose step was small (its Newton
  // decrement below reuse_decrement of the energy scale) the next one keeps that factor while
  // it still cuts the residual at least tenfold; the tangent barely changed over such a step.
  bool reuse = false;
  bool kept_step = false;  // the state comes from a kept-factor step: it converges only at kept_tolerance
  double last_residual = 0.0;
  for (iterations = 0; iterations < newton_.max_iterations; ++iterations) {
    auto t0 = std::chrono::steady_clock::now();
    const double residual = g.norm();
    const double strict = kept_step ? newton_.kept_tolerance : 1.0;
    if (residual <= strict * (newton_.relative_tolerance * scale + newton_.absolute_tolerance)) return true;
    if (reuse && !(residual <= 0.1 * last_residual)) reuse = false;  // the kept factor no longer contracts fast enough
    last_residual = residual;
    if (reuse) {
      stats_.assembly_seconds += seconds_since(t0);
      t0 = std::chrono::steady_clock::now();
      dq = factor_->llt.solve(-g);
      stats_.factorisation_seconds += seconds_since(t0);
      ++stats_.newton_iterations;
      ++stats_.kept_factorisations;
    } else {
      problem.hessian_lower(q, load, H);
      stats_.assembly_seconds += seconds_since(t0);

      t0 = std::chrono::steady_clock::now();
      analyse_if_new(factor_->llt, factor_->size, factor_->nonzeros, H);
      factor_->llt.factorize(H);
      double shift = 0.0;
      const double mean_diag = H.diagonal().cwiseAbs().mean();
      while (factor_->llt.info() != Eigen::Success) {
        // the first retry uses the shift that last worked on this path: each failed attempt costs
        // nearly a whole factorisation, and off-equilibrium states of one path need similar shifts
        shift = shift == 0.0 ? std::max(1e-8, shift_ratio_) * mean_diag : 10.0 * shift;
        if (shift > 1e3 * mean_diag) return false;
        SparseMatrix Hs = H;
        for (int i = 0; i < Hs.rows(); ++i) Hs.coeffRef(i, i) += shift;
        factor_->llt.factorize(Hs);
        ++stats_.shifted_factorisations;
        if (factor_->llt.info() == Eigen::Success) shift_ratio_ = shift / mean_diag;
      }
      dq = factor_->llt.solve(-g);
      stats_.factorisation_seconds += seconds_since(t0);
      ++stats_.newton_iterations;
    }

    // backtracking on the energy (Armijo); accept a full step that makes no measurable change
    const double slope = g.dot(dq);
    if (!(slope < 0.0)) return false;
    // Newton decrement: the energy the step can still gain. Once it is at round-off level of
    // the energy the residual cannot shrink further (slender leaves: axial stiffness ~ (L/t)²
    // times bending stiffness puts the residual's floor well above machine precision).
    const double work = std::abs(energy) + std::abs(g.dot(q));
    const double kept = reuse ? newton_.kept_tolerance : 1.0;  // this step's factor is a kept one
    if (-slope <= kept * kept * newton_.decrement_tolerance * work) {
      q += dq;
      return true;
    }
    kept_step = reuse;
    if (!reuse) reuse = -slope <= newton_.reuse_decrement * work;
    double alpha = 1.0;
    bool accepted = false;
    for (int k = 0; k < newton_.max_line_search; ++k, alpha *= 0.5) {
      const Eigen::VectorXd trial = q + alpha * dq;
      const auto t1 = std::chrono::steady_clock::now();
      const double e = problem.energy_and_gradient(trial, load, g_trial, scale_trial);
      stats_.assembly_seconds += seconds_since(t1);
      if (std::isfinite(e) && (e <= energy + 1e-4 * alpha * slope || std::abs(e - energy) <= 1e-14 * std::abs(energy))) {
        q = trial;
        energy = e;
        g.swap(g_trial);
        scale = scale_trial;
        accepted = true;
        break;
      }
    }
    if (!accepted) return false;
  }
  return g.norm() <= newton_.relative_tolerance * scale + newton_.absolute_tolerance;
}

struct Condenser::Factor {
  Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower> llt;
  int size = -1;
  Eigen::Index nonzeros = -1;
  Factor() { configure(llt); }
};

Condenser::Condenser() : factor_(std::make_unique<Factor>()) {}
Condenser::~Condenser() = default;

Eigen::MatrixXd Condenser::stiffness(const NonlinearProblem& problem, const Eigen::VectorXd& q, double load, const std::vector<int>& dofs) {
  return condense(problem, q, load, dofs).stiffness;
}

Condenser::Condensed Condenser::condense(const NonlinearProblem& problem, const Eigen::VectorXd& q, double load,
                                         const std::vector<int>& dofs) {
  const SerialOpenMp serial;
  problem.hessian_lower(q, load, H_);
  analyse_if_new(factor_->llt, factor_->size, factor_->nonzeros, H_);
  factor_->llt.factorize(H_);
  if (factor_->llt.info() != Eigen::Success)
    throw flexgrip::NoConvergence("condensed stiffness: the tangent is not positive definite at this state");
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(H_.rows(), static_cast<Eigen::Index>(dofs.size()));
  for (std::size_t k = 0; k < dofs.size(); ++k) E(dofs[k], static_cast<Eigen::Index>(k)) = 1.0;
  Condensed c;
  c.response = factor_->llt.solve(E);
  c.stiffness = Eigen::MatrixXd(E.transpose() * c.response).inverse();
  return c;
}

Eigen::MatrixXd Condenser::solve(const Eigen::MatrixXd& rhs) const { return factor_->llt.solve(rhs); }

Eigen::VectorXd NewtonSolver::predict(double load, bool quadratic) const {
  if (path_.size() >= 2) {
    const PathPoint& a = path_[path_.size() - 2];
    const PathPoint& b = path_.back();
    if (a.rate.size() == a.q.size() && b.rate.size() == b.q.size()) return hermite_point(a.load, a.q, a.rate, b.load, b.q, b.rate, load);
  }
  const PathPoint& first = path_.front();
  if (first.rate.size() == first.q.size() && path_.size() <= 2) {
    // from a known rate: along it, then the quadratic through it and the next state
    const double s = load - first.load;
    if (path_.size() == 1)
      return first.curvature.size() == first.q.size() ? Eigen::VectorXd(first.q + s * first.rate + (0.5 * s * s) * first.curvature)
                                                      : Eigen::VectorXd(first.q + s * first.rate);
    const double s1 = path_[1].load - first.load;
    if (first.curvature.size() == first.q.size()) {
      // the cubic through the Taylor quadratic and the next state
      const Eigen::VectorXd taylor1 = first.q + s1 * first.rate + (0.5 * s1 * s1) * first.curvature;
      return first.q + s * first.rate + (0.5 * s * s) * first.curvature + (s * s * s / (s1 * s1 * s1)) * (path_[1].q - taylor1);
    }
    return first.q + s * first.rate + (s * s / (s1 * s1)) * (path_[1].q - first.q - s1 * first.rate);
  }
  // Lagrange extrapolation through the path's last two or three converged states
  std::vector<double> loads;
  std::vector<const Eigen::VectorXd*> states;
  for (std::size_t i = path_.size() == 3 && !quadratic ? 1 : 0; i < path_.size(); ++i) {
    loads.push_back(path_[i].load);
    states.push_back(&path_[i].q);
  }
  return lagrange_point(loads, states, load);
}

Eigen::VectorXd hermite_point(double load0, const Eigen::VectorXd& q0, const Eigen::VectorXd& rate0, double load1,
                              const Eigen::VectorXd& q1, const Eigen::VectorXd& rate1, double load) {
  const double h = load1 - load0, t = (load - load0) / h, t2 = t * t, t3 = t2 * t;
  return (2.0 * t3 - 3.0 * t2 + 1.0) * q0 + ((t3 - 2.0 * t2 + t) * h) * rate0 + (3.0 * t2 - 2.0 * t3) * q1 + ((t3 - t2) * h) * rate1;
}

Eigen::VectorXd lagrange_point(const std::vector<double>& loads, const std::vector<const Eigen::VectorXd*>& states, double load) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(states.front()->size());
  for (std::size_t i = 0; i < loads.size(); ++i) {
    double w = 1.0;
    for (std::size_t j = 0; j < loads.size(); ++j)
      if (j != i) w *= (load - loads[j]) / (loads[i] - loads[j]);
    q += w * *states[i];
  }
  return q;
}

SolveResult NewtonSolver::solve(const NonlinearProblem& problem, Eigen::VectorXd& q, double from, double to) {
  return solve(problem, q, from, to, steps_.initial_step);
}

SolveResult NewtonSolver::solve(const NonlinearProblem& problem, Eigen::VectorXd& q, double from, double to, double first_step) {
  SolveResult r;
  r.load_reached = from;
  double step = std::min(first_step, to - from);
  double at = from;
  if (to <= from) {  // a solve at one load
    int it = 0;
    Eigen::VectorXd trial = q;
    if (newton(problem, trial, to, it)) {
      q = trial;
      r.converged = true;
      r.load_reached = to;
    } else {
      r.message = "Newton did not converge at the given load";
    }
    return r;
  }
  // the path so far: continued when q is its last state, else begun at (from, q)
  if (path_.empty() || path_.back().load != at || path_.back().q.size() != q.size() || path_.back().q != q) path_ = {{at, q, {}, {}}};
  while (at < to) {
    const double next = std::min(to, at + step);
    Eigen::VectorXd trial = predict(next, steps_.predictor == Predictor::quadratic);
    int it = 0;
    if (newton(problem, trial, next, it)) {
      path_.push_back({next, trial, {}, {}});
      if (path_.size() > 3) path_.erase(path_.begin());
      q = trial;
      at = next;
      r.load_reached = at;
      ++stats_.load_steps;
      if (it < steps_.easy_iterations) step = std::min(steps_.max_step, 1.5 * step);
    } else {
      step *= 0.5;
      ++stats_.cut_backs;
      if (step < steps_.min_step) {
        r.message =
            fmt::format("no convergence: load increments cut back below {:g}; last converged load factor {:.4g}", steps_.min_step, at);
        return r;
      }
    }
  }
  r.converged = true;
  return r;
}

}  // namespace flexgrip::fem
