#pragma once
/// @file A single clamped leaf spring (cantilever) under a tip force or moment, 2-D.

#include "fem/material/material_response.hpp"
#include "fem/material/plane_law.hpp"
#include "fem/newton_solver.hpp"
#include "mesh/strip_mesher.hpp"

#include <memory>

namespace flexgrip::fem {

/// Geometry of a leaf, m. In the 2-D model `thickness` lies in the plane, `width` out of it.
struct LeafSpring {
  double length = 0.0;
  double width = 0.0;
  double thickness = 0.0;
};

/// Root support of the leaf.
enum class RootSupport {
  beam_like,  ///< axial displacement held on the root face, transverse only at its centre:
              ///< plane sections, free lateral contraction (compares with beam theory)
  clamped     ///< every root node held (a rigid block)
};

struct LeafSpringOptions {
  mesh::StripMeshOptions mesh{100, 4};
  PlaneMode mode = PlaneMode::plane_stress;
  RootSupport root = RootSupport::beam_like;
  NewtonOptions newton;
  LoadStepOptions steps{0.01, 0.1, 1e-5, 6};
};

struct LeafSpringResult {
  SolveStatus status = SolveStatus::failed;
  double load_reached = 0.0;          ///< fraction of the load carried at the last converged step
  Eigen::Vector2d tip_displacement;   ///< of the tip section's centre, m (x along the leaf)
  double tip_rotation = 0.0;          ///< rad, counter-clockwise
  double max_principal_strain = 0.0;
  double max_von_mises = 0.0;         ///< Pa
  int dofs = 0;
  SolveStats stats;
  std::string message;
};

/// The leaf along +x from the origin, loaded at its tip through a rigid end block by a force
/// (F_x, F_y) that keeps its direction and a moment M, raised in load steps.
/// @param tip_force   N;  @param tip_moment  N·m
[[nodiscard]] LeafSpringResult solve_leaf_spring(const LeafSpring& leaf, std::shared_ptr<const MaterialLaw> law,
                                                 const Eigen::Vector2d& tip_force, double tip_moment,
                                                 const LeafSpringOptions& options = {});

}  // namespace flexgrip::fem
