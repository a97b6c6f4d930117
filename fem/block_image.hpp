#pragma once
/// @file The moving block's pose, force and stiffness at the image of a hinge state under the point
/// reflection that swaps the hinge's blocks (mesh::inversion_map): the −θ half of a stroke from its
/// +θ half without solving it.
///
/// With the fixed block at the identity and the moving block at the rigid motion g (x ↦ R x + t,
/// the master at the origin), the reflection P = −I maps the state onto one with the blocks
/// swapped; moving the whole body rigidly back puts the fixed block at the identity again and the
/// moving block at σ(g) = P g⁻¹ P⁻¹: rotation Rᵀ, translation Rᵀ t. An isotropic material's energy
/// is the same there, so the block's condensed energy satisfies w(p) = w(σ(p)) in the block's
/// coordinates p, which gives the image's force and stiffness from the state's:
///   f' = J⁻ᵀ f,   K' = J⁻ᵀ (K − Σ_i f'_i ∇²σ_i) J⁻¹,   J = ∂σ/∂p at p.

#include "fem/rigid_block_problem.hpp"

#include <Eigen/Core>

namespace flexgrip::fem {

template <int Dim>
struct BlockImage {
  using Vector = Eigen::Matrix<double, block_dofs<Dim>, 1>;
  Vector pose;   ///< σ(p): 2-D (u_x, u_y, θ), 3-D (u_x, u_y, u_z, a, b, c) with R = R_z(c) R_y(b) R_x(a)
  Vector force;  ///< ∂w/∂p at σ(p), N, N·m
  Eigen::Matrix<double, block_dofs<Dim>, block_dofs<Dim>> stiffness;  ///< ∂²w/∂p² at σ(p)
};

/// The image of the block state (pose p, force ∂w/∂p, condensed stiffness ∂²w/∂p²).
/// Explicitly instantiated for Dim = 2 and 3.
template <int Dim>
[[nodiscard]] BlockImage<Dim> reflected_block(const typename BlockImage<Dim>::Vector& pose, const typename BlockImage<Dim>::Vector& force,
                                              const Eigen::Matrix<double, block_dofs<Dim>, block_dofs<Dim>>& stiffness);

/// The image moved onto the constraints of the problem it stands for: the DOFs `block` prescribes
/// at their values, the others in equilibrium with its loads (at λ = 1). The block's Euler angles
/// do not map onto themselves (Rᵀ of R_z(c) R_y(b) R_x(a) is R_x(−a) R_y(−b) R_z(−c)), so where the
/// block tilts out of its plane the image prescribes c' = −c + O(ab) and leaves the tilts' forces
/// O(M·tilt). One Newton step on the condensed stiffness removes that (the rest is second order
/// in it); the stiffness is kept. The element fields the image stands for move by the same step.
template <int Dim>
[[nodiscard]] BlockImage<Dim> onto_constraints(const BlockImage<Dim>& image, const RigidBlock<Dim>& block);

}  // namespace flexgrip::fem
