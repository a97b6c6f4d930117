#pragma once
/// @file A flexure hinge as a continuum element of a planar mechanism.
///
/// The hinge's FEM (the mesh and hyperelastic law of its hinge table) with the fixed block
/// clamped and the moving block a rigid master at `reference` whose planar pose
/// p = (u_x, u_y, θ) (hinge frame: x across, y along the bisector; m, m, rad) the mechanism sets.
/// In 3-D the block's out-of-plane DOFs (u_z and the tilts) are free and unloaded: they belong to
/// the hinge's interior. A whole-mechanism Newton iteration sees the hinge through its static
/// condensation onto p: at the hinge's state u (every unknown of the FEM with the block free),
///   K_c = (Eᵀ H⁻¹ E)⁻¹,  r_c = K_c Eᵀ H⁻¹ g,
/// the Schur complement of the tangent H and the residual g with the interior relaxed to first
/// order (E selects p's three DOFs). After the mechanism's step moves p by Δp, the interior
/// follows by the same linearisation, Δu = −H⁻¹g + H⁻¹E K_c (Δp + Eᵀ H⁻¹ g), so the iteration is
/// Newton's on the mechanism and every hinge's FEM at once (docs/continuum-gripper.md).

#include "fem/hinge_analysis.hpp"
#include "fem/newton_solver.hpp"
#include "fem/rigid_block_problem.hpp"

#include <Eigen/Core>

#include <memory>

namespace flexgrip::fem {

template <int Dim>
class CondensedHinge {
 public:
  using Mesh = typename HyperelasticBody<Dim>::Mesh;
  using Pose = Eigen::Vector3d;  ///< (u_x, u_y, θ) of the moving block's master, m, m, rad

  /// @param hinge      the hinge's geometry (validated)
  /// @param law        its material law (the hinge table's)
  /// @param options    the hinge table's analysis options: its mesh settings, plane mode and Newton options
  /// @param reference  the moving block's master in the hinge frame, m (the crossing point is 0)
  /// @param modulus_scale  every modulus × this (a neo-Hookean law's energy scales with it): the
  ///                   hinge model's 3-D width correction; 1 for the FEM as meshed
  CondensedHinge(const mesh::HingeGeometry& hinge, std::shared_ptr<const MaterialLaw> law, const HingeAnalysisOptions& options,
                 const Eigen::Vector2d& reference = Eigen::Vector2d::Zero(), double modulus_scale = 1.0);
  CondensedHinge(CondensedHinge&&) noexcept;
  CondensedHinge& operator=(CondensedHinge&&) noexcept;
  ~CondensedHinge();

  /// Solves the hinge with its moving block held at `pose`, along the straight path from the
  /// unloaded hinge, and makes that the state. The state is unchanged when the solve fails.
  SolveResult place(const Pose& pose);

  /// Brings the interior to equilibrium at the state's pose (Newton from the state, its tangent
  /// shifted where it is not positive definite). The state is unchanged when that fails.
  SolveResult relax();

  /// The hinge at its state as the mechanism's Newton iteration needs it (modulus_scale applied).
  struct Linearisation {
    double energy = 0.0;                                  ///< W, J
    Pose force = Pose::Zero();                            ///< ∂W/∂p, the block's generalised reaction, N, N, N·m
    Pose residual = Pose::Zero();                         ///< r_c, N, N, N·m (= force when the interior is in equilibrium)
    Eigen::Matrix3d stiffness = Eigen::Matrix3d::Zero();  ///< K_c, N/m, N/rad, N·m/rad
    double interior_residual = 0.0;                       ///< ‖∂W/∂u‖ over the interior / the force scale
    Eigen::VectorXd relaxation;                           ///< H⁻¹ g (the state's units)
    Eigen::MatrixXd response;                             ///< H⁻¹ E (unknowns × 3)
  };
  /// Throws std::runtime_error when the tangent is not positive definite at the state.
  [[nodiscard]] Linearisation linearise();

  /// The state after a mechanism step: the interior moved by α·Δu (Δu for the pose step `step`),
  /// the pose set to `pose` exactly.
  [[nodiscard]] Eigen::VectorXd trial(const Linearisation& l, const Pose& step, double alpha, const Pose& pose) const;
  /// W at `state`, J (modulus_scale applied).
  [[nodiscard]] double energy(const Eigen::VectorXd& state) const;
  void accept(Eigen::VectorXd state);

  [[nodiscard]] const Eigen::VectorXd& state() const { return state_; }
  [[nodiscard]] Pose pose() const;
  /// Nodal displacements at the state (or at `state`), m (mesh DOF order).
  [[nodiscard]] Eigen::VectorXd displacements() const { return displacements(state_); }
  [[nodiscard]] Eigen::VectorXd displacements(const Eigen::VectorXd& state) const;
  /// The state moved by the interior's linearised response to a pose step Δp (the
  /// linearisation at the state, its interior in equilibrium): u + H⁻¹E K_c Δp.
  [[nodiscard]] Eigen::VectorXd response_to(const Linearisation& l, const Pose& step) const;
  /// Per element at the state: strains and stresses (its field for a figure).
  [[nodiscard]] std::vector<ElementState> element_states() const;
  [[nodiscard]] const Mesh& mesh() const { return *mesh_; }
  [[nodiscard]] const mesh::HingeGeometry& geometry() const { return hinge_; }
  /// Unknowns of the hinge's FEM (the block free).
  [[nodiscard]] int dofs() const { return free_->size(); }
  [[nodiscard]] double modulus_scale() const { return scale_; }
  /// The small-angle rotational stiffness of the unloaded hinge with its translations free,
  /// N·m/rad (modulus_scale applied): the hinge table's K0 on the same mesh.
  [[nodiscard]] double small_angle_stiffness();

 private:
  mesh::HingeGeometry hinge_;
  HingeAnalysisOptions options_;
  std::unique_ptr<Mesh> mesh_;
  std::unique_ptr<HyperelasticBody<Dim>> body_;
  std::unique_ptr<RigidBlockProblem<Dim>> free_;
  std::array<int, 3> pose_dofs_{};  // indices of p in the free problem's unknowns
  Eigen::Vector2d reference_;
  double scale_ = 1.0;
  Eigen::VectorXd state_;
  std::unique_ptr<Condenser> condenser_;
};

extern template class CondensedHinge<2>;
extern template class CondensedHinge<3>;

}  // namespace flexgrip::fem
