#pragma once
/// @file A plane hyperelastic body with clamped DOFs, nodal loads and rigid end blocks.
///
/// A rigid block is a master (reference point X_m, DOFs u_x, u_y, θ) that carries its slave
/// nodes rigidly: u_s = u_m + (R(θ) − I)(X_s − X_m). Each master DOF is either prescribed
/// (value · λ) or free with an applied generalised load (force x, force y, moment about the
/// master; load · λ). Slave DOFs are eliminated, so the unknowns q are the free node DOFs
/// followed by the free master DOFs.

#include "fem/nonlinear_problem.hpp"
#include "fem/hyperelastic_body.hpp"

#include <array>
#include <optional>
#include <vector>

namespace flexgrip::fem {

struct RigidBlock2D {
  Eigen::Vector2d reference = Eigen::Vector2d::Zero();  ///< X_m, m
  std::vector<int> nodes;                               ///< slaves
  std::array<std::optional<double>, 3> prescribed{};    ///< u_x [m], u_y [m], θ [rad] at λ = 1
  std::array<double, 3> load{0.0, 0.0, 0.0};            ///< F_x [N], F_y [N], M [N·m] at λ = 1 (free DOFs)
};

struct PlaneBoundary {
  std::vector<std::pair<int, int>> clamped;  ///< (node, component 0|1) held at zero
  std::vector<RigidBlock2D> blocks;
};

/// Generalised forces on a block, conjugate to (u_x, u_y, θ): reactions on prescribed DOFs.
struct BlockReaction {
  Eigen::Vector3d force;         ///< (F_x [N], F_y [N], M [N·m] about the displaced master)
  Eigen::Vector3d displacement;  ///< (u_x [m], u_y [m], θ [rad])
};

class PlaneProblem final : public NonlinearProblem {
public:
  /// Throws std::invalid_argument when a node is slave of two blocks or a clamped slave.
  PlaneProblem(const PlaneHyperelastic& body, const mesh::TriMesh& mesh, PlaneBoundary boundary);

  [[nodiscard]] int size() const override { return unknowns_; }
  [[nodiscard]] double energy(const Eigen::VectorXd& q, double load) const override;
  void gradient(const Eigen::VectorXd& q, double load, Eigen::VectorXd& g, double& force_scale) const override;
  void hessian(const Eigen::VectorXd& q, double load, SparseMatrix& H) const override;

  /// Full nodal displacements at (q, λ).
  [[nodiscard]] Eigen::VectorXd displacements(const Eigen::VectorXd& q, double load) const;
  /// State and generalised internal force of block b at (q, λ).
  [[nodiscard]] BlockReaction block(int b, const Eigen::VectorXd& q, double load) const;
  /// Changes what block b prescribes or carries (for a continuation in another parameter).
  void set_block(int b, const RigidBlock2D& block);
  [[nodiscard]] const RigidBlock2D& block_spec(int b) const { return boundary_.blocks[static_cast<std::size_t>(b)]; }

  /// The same body with every DOF of block b free (and unloaded), and the state q at λ mapped
  /// into its unknowns (`q_out`). With `dofs` the indices of the block's (u_x, u_y, θ) in q_out,
  /// condensed_stiffness() then gives the block's 3×3 stiffness.
  [[nodiscard]] PlaneProblem with_free_block(int b, const Eigen::VectorXd& q, double load, Eigen::VectorXd& q_out,
                                             std::vector<int>& dofs) const;

private:
  [[nodiscard]] Eigen::Vector3d block_dofs(int b, const Eigen::VectorXd& q, double load) const;
  void build_map();

  const PlaneHyperelastic& body_;
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> X_;
  PlaneBoundary boundary_;
  // per node DOF: index in q (≥ 0), −1 clamped, −2 slave
  std::vector<int> node_dof_;
  std::vector<int> slave_block_;  // block of each node, −1 if none
  std::vector<std::array<int, 3>> block_dof_;  // q index of block DOFs, −1 prescribed
  int unknowns_ = 0;
  // Hessian assembly reuses the pattern of its first call: slot_[k] is where the k-th
  // contribution lands in the value array (contributions come in a fixed order).
  mutable std::vector<int> slot_;
  mutable SparseMatrix pattern_;
};

}  // namespace flexgrip::fem
