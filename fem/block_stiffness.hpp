#pragma once
/// @file The moving block's condensed stiffness at states of a hinge's problems, and what the
/// unloaded tangent gives for free: the stroke's rate and curvature at θ = 0 and the linear
/// response to a block load (the starts of the hinge analysis's solves).

#include "fem/hinge_analysis.hpp"
#include "fem/newton_solver.hpp"
#include "fem/rigid_block_problem.hpp"

#include <utility>
#include <vector>

namespace flexgrip::fem {

/// Condensed stiffnesses of the moving block (block 0) at states of problems on one body: the
/// problem with the block free is built once, and so is its symbolic factorisation. Every
/// problem passed in shares the base's mesh and clamps (its node DOFs are numbered alike).
/// Explicitly instantiated for Dim = 2 and 3.
template <int Dim>
class BlockStiffness {
 public:
  explicit BlockStiffness(const RigidBlockProblem<Dim>& base);
  /// The block's stiffness (block DOFs × block DOFs, free and unloaded) at p's state (q, λ).
  Eigen::MatrixXd operator()(const RigidBlockProblem<Dim>& p, const Eigen::VectorXd& q, double load);
  /// The block's stiffness at p's state (q, λ) and, in p's unknowns, the rate dq/dθ of p's path
  /// through that state: the relaxed response to a unit rotation of the block, its translations
  /// free and unloaded, or held when pinned (the hinge's stroke).
  std::pair<Eigen::MatrixXd, Eigen::VectorXd> stiffness_and_rate(const RigidBlockProblem<Dim>& p, const Eigen::VectorXd& q, double load,
                                                                 BlockSupport support);
  /// The block stiffness of the unloaded hinge and, in p's unknowns, the relaxed response to a
  /// unit rotation of the block (its translations free and unloaded, or held when pinned): the
  /// exact rate dq/dθ at θ = 0 that starts a stroke.
  std::pair<Eigen::MatrixXd, Eigen::VectorXd> unloaded(const RigidBlockProblem<Dim>& p, BlockSupport support);
  /// d²q/dλ² at λ = 0 of p's path (p's prescribed block DOFs λ times their values; p's
  /// unknowns) from its rate dq/dλ there: A q'' = −R₂ with R₂ = d²/ds² ∂Π/∂q(s·rate, s), the
  /// second derivative of the residual along the tangent line, by central differences (step
  /// h = 0.002 in λ: truncation ~1e-5 of it for the thesis hinges, round-off ~1e-12). A⁻¹ is the
  /// unloaded free problem's factor with p's prescribed block DOFs held. Call right after
  /// unloaded().
  Eigen::VectorXd curvature(const RigidBlockProblem<Dim>& p, const Eigen::VectorXd& rate);
  /// In p's unknowns, the unloaded hinge's response to a unit force on block DOF k with p's
  /// prescribed block DOFs held: the first-order state of p under that load (an axial load).
  [[nodiscard]] Eigen::VectorXd unit_response(const RigidBlockProblem<Dim>& p, int k) const;
  /// Time spent in all of the above, s, and the condensations (factorisations) among it.
  [[nodiscard]] double seconds() const { return seconds_; }
  [[nodiscard]] int count() const { return count_; }

 private:
  /// The free problem's condensation at its state q_free, timed and counted.
  Condenser::Condensed condense_free(const Eigen::VectorXd& q_free, double load);
  /// The rate dq/dθ in the free problem's unknowns from a condensation's response.
  [[nodiscard]] Eigen::VectorXd rotation_rate(const Condenser::Condensed& c, BlockSupport support) const;
  /// y, a displacement of the free problem (H y = r), with p's prescribed block DOFs P brought
  /// back to zero by forces on them: y + X_P c with X_PP c = −y_P, X the unloaded response to
  /// unit block forces. The result solves p's tangent system for r (the held rows aside).
  [[nodiscard]] Eigen::VectorXd held(const RigidBlockProblem<Dim>& p, const Eigen::VectorXd& y) const;

  RigidBlockProblem<Dim> free_;
  std::vector<int> dofs_;
  Condenser condenser_;
  Eigen::MatrixXd unloaded_response_;  // the unloaded free problem's response to unit block forces
  double seconds_ = 0.0;
  int count_ = 0;
};

extern template class BlockStiffness<2>;
extern template class BlockStiffness<3>;

}  // namespace flexgrip::fem
