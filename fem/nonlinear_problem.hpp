#pragma once
/// @file The abstract problem the nonlinear solver sees: an energy in reduced unknowns q that
/// depends on a load factor λ ∈ [0, 1]. The solver never sees a mesh.

#include <Eigen/Core>
#include <Eigen/Sparse>

namespace flexgrip::fem {

using SparseMatrix = Eigen::SparseMatrix<double>;

class NonlinearProblem {
 public:
  virtual ~NonlinearProblem() = default;
  /// Number of unknowns.
  [[nodiscard]] virtual int size() const = 0;
  /// Total potential Π(q, λ); +∞ where the state is inadmissible (an inverted element).
  [[nodiscard]] virtual double energy(const Eigen::VectorXd& q, double load) const = 0;
  /// ∂Π/∂q, and a force scale against which its norm is judged (e.g. ‖internal forces‖).
  virtual void gradient(const Eigen::VectorXd& q, double load, Eigen::VectorXd& g, double& force_scale) const = 0;
  /// Π(q, λ) and ∂Π/∂q at once (what a line search needs at a trial state it may accept): the
  /// same numbers as energy() and gradient(); a problem whose element loop yields both overrides it.
  virtual double energy_and_gradient(const Eigen::VectorXd& q, double load, Eigen::VectorXd& g, double& force_scale) const {
    gradient(q, load, g, force_scale);
    return energy(q, load);
  }
  /// ∂²Π/∂q² (symmetric), both triangles. Its sparsity pattern must not change between calls.
  virtual void hessian(const Eigen::VectorXd& q, double load, SparseMatrix& H) const = 0;
  /// The lower triangle (row ≥ column) of ∂²Π/∂q², all a Cholesky factorisation reads: half the
  /// storage and, for a problem that assembles it directly, half the scatter. The same pattern
  /// rule as hessian().
  virtual void hessian_lower(const Eigen::VectorXd& q, double load, SparseMatrix& H) const {
    hessian(q, load, H);
    H = H.triangularView<Eigen::Lower>();
  }
};

}  // namespace flexgrip::fem
