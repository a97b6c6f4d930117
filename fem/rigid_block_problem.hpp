#pragma once
/// @file A hyperelastic body with clamped DOFs and rigid end blocks, in 2-D or 3-D.
///
/// A rigid block is a master (reference point X_m) whose DOFs are its translation u_m and its
/// rotation: the angle θ in 2-D; in 3-D the angles (a, b, c) of R = R_z(c) R_y(b) R_x(a), so c
/// is the rotation about the z axis (a hinge's axis). Its slave nodes move rigidly,
/// u_s = u_m + (R − I)(X_s − X_m). Block DOFs: 2-D (u_x, u_y, θ); 3-D (u_x, u_y, u_z, a, b, c).
/// Each block DOF is prescribed (value · λ) or free with an applied generalised load (force,
/// or moment conjugate to the angle; load · λ). Slave DOFs are eliminated: the unknowns q are
/// the free node DOFs followed by the free block DOFs.

#include "fem/hyperelastic_body.hpp"
#include "fem/nonlinear_problem.hpp"

#include <array>
#include <optional>
#include <vector>

namespace flexgrip::fem {

template <int Dim>
inline constexpr int block_dofs = Dim == 2 ? 3 : 6;

template <int Dim>
struct RigidBlock {
  using Point = Eigen::Matrix<double, Dim, 1>;
  Point reference = Point::Zero();                                  ///< X_m, m
  std::vector<int> nodes;                                           ///< slaves
  std::array<std::optional<double>, block_dofs<Dim>> prescribed{};  ///< m or rad at λ = 1
  std::array<double, block_dofs<Dim>> load{};                       ///< N or N·m at λ = 1 (free DOFs)
};

template <int Dim>
struct Boundary {
  std::vector<std::pair<int, int>> clamped;  ///< (node, component) held at zero
  std::vector<RigidBlock<Dim>> blocks;
};

/// Generalised forces on a block, conjugate to its DOFs (reactions on prescribed DOFs), and
/// the block's DOF values.
template <int Dim>
struct BlockReaction {
  Eigen::Matrix<double, block_dofs<Dim>, 1> force;
  Eigen::Matrix<double, block_dofs<Dim>, 1> displacement;
};

template <int Dim>
class RigidBlockProblem final : public NonlinearProblem {
 public:
  using Body = HyperelasticBody<Dim>;
  using Mesh = typename Body::Mesh;
  static constexpr int nb = block_dofs<Dim>;
  using BlockVector = Eigen::Matrix<double, nb, 1>;

  /// Throws std::invalid_argument when a node is slave of two blocks or a clamped slave.
  RigidBlockProblem(const Body& body, const Mesh& mesh, Boundary<Dim> boundary);

  [[nodiscard]] int size() const override { return unknowns_; }
  [[nodiscard]] double energy(const Eigen::VectorXd& q, double load) const override;
  void gradient(const Eigen::VectorXd& q, double load, Eigen::VectorXd& g, double& force_scale) const override;
  double energy_and_gradient(const Eigen::VectorXd& q, double load, Eigen::VectorXd& g, double& force_scale) const override;
  /// Both triangles, from hessian_lower() (for solvers that want the whole matrix: KLU).
  void hessian(const Eigen::VectorXd& q, double load, SparseMatrix& H) const override;
  void hessian_lower(const Eigen::VectorXd& q, double load, SparseMatrix& H) const override;

  /// Full nodal displacements at (q, λ).
  [[nodiscard]] Eigen::VectorXd displacements(const Eigen::VectorXd& q, double load) const;
  /// State and generalised internal force of block b at (q, λ).
  [[nodiscard]] BlockReaction<Dim> block(int b, const Eigen::VectorXd& q, double load) const;
  /// Changes what block b prescribes or carries. When only the values change (the same slaves,
  /// the same DOFs prescribed) the unknowns and the tangent's pattern are kept.
  void set_block(int b, const RigidBlock<Dim>& block);
  [[nodiscard]] const RigidBlock<Dim>& block_spec(int b) const { return boundary_.blocks[static_cast<std::size_t>(b)]; }
  /// The same body with every DOF of block b free and unloaded. With unknowns_from() and
  /// block_unknowns() it gives the block's stiffness matrix through a Condenser.
  [[nodiscard]] RigidBlockProblem with_free_block(int b) const;
  /// This problem's unknowns for the state (q, λ) of `other`, a problem on the same body.
  [[nodiscard]] Eigen::VectorXd unknowns_from(const RigidBlockProblem& other, const Eigen::VectorXd& q, double load) const;
  /// Indices in q of block b's DOFs (−1 where prescribed).
  [[nodiscard]] std::vector<int> block_unknowns(int b) const;

 private:
  using Vec = Eigen::Matrix<double, Dim, 1>;
  [[nodiscard]] BlockVector block_values(int b, const Eigen::VectorXd& q, double load) const;
  /// w less the work of the blocks' applied loads at q, J (each term subtracted in turn).
  [[nodiscard]] double minus_load_work(double w, const Eigen::VectorXd& q, double load) const;
  /// ∂Π/∂q from the body's nodal forces f, and the force scale.
  void gather_gradient(const Eigen::VectorXd& q, double load, const Eigen::VectorXd& f, Eigen::VectorXd& g, double& force_scale) const;
  void build_map();

  const Body& body_;
  Eigen::Matrix<double, Eigen::Dynamic, Dim, Eigen::RowMajor> X_;
  Boundary<Dim> boundary_;
  std::vector<int> node_dof_;                   // per node DOF: q index, −1 clamped, −2 slave
  std::vector<int> slave_block_;                // per node: block, −1 none
  std::vector<std::array<int, nb>> block_dof_;  // q index of block DOFs, −1 prescribed
  int unknowns_ = 0;
  // The lower triangle's assembly reuses the pattern of its first call: slot_[k] is where the
  // k-th contribution lands in the value array (contributions come in a fixed order).
  mutable std::vector<int> slot_;
  mutable SparseMatrix pattern_;
};

using PlaneProblem = RigidBlockProblem<2>;
using SolidProblem = RigidBlockProblem<3>;
using RigidBlock2D = RigidBlock<2>;
using RigidBlock3D = RigidBlock<3>;
using PlaneBoundary = Boundary<2>;
using SolidBoundary = Boundary<3>;

extern template class RigidBlockProblem<2>;
extern template class RigidBlockProblem<3>;

}  // namespace flexgrip::fem
