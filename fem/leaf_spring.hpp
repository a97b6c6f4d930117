#pragma once
/// @file A single clamped leaf spring (cantilever) under a tip force or moment, 2-D.

#include "fem/material/material_response.hpp"
#include "fem/material/plane_law.hpp"
#include "fem/newton_solver.hpp"
#include "mesh/strip_mesher.hpp"
#include "mesh/tet_mesh.hpp"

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
  mesh::PlateMeshOptions mesh_3d{50, 2, 2, 1.0};  ///< 3-D: along, across the width, layers, grading
  PlaneMode mode = PlaneMode::plane_stress;
  RootSupport root = RootSupport::beam_like;
  NewtonOptions newton;
  LoadStepOptions steps{0.01, 0.1, 1e-5, 6};
};

struct LeafSpringResult {
  bool converged = false;
  double load_reached = 0.0;  ///< fraction of the load carried at the last converged step
  Eigen::Vector3d tip_displacement =
      Eigen::Vector3d::Zero();                           ///< of the tip section's centre, m (x along the leaf, y across the thickness)
  double tip_rotation = 0.0;                             ///< about z (the bending rotation), rad, counter-clockwise
  Eigen::Vector3d tip_angles = Eigen::Vector3d::Zero();  ///< 3-D: (a, b, c) of R = R_z(c) R_y(b) R_x(a), rad
  double max_principal_strain = 0.0;
  double max_von_mises = 0.0;  ///< Pa
  int dofs = 0;
  SolveStats stats;
  std::string message;
};

/// The leaf along +x from the origin, its thickness along y, loaded at its tip through a rigid
/// end block by a force (F_x, F_y) that keeps its direction and a moment M about z, raised in load
/// steps. Dim = 2: T6 plane model; Dim = 3: T10 plate (width along z).
/// @param tip_force   N;  @param tip_moment  N·m
template <int Dim>
[[nodiscard]] LeafSpringResult solve_leaf_spring(const LeafSpring& leaf, std::shared_ptr<const MaterialLaw> law,
                                                 const Eigen::Vector2d& tip_force, double tip_moment,
                                                 const LeafSpringOptions& options = {});

/// The 2-D model: solve_leaf_spring<2>.
[[nodiscard]] inline LeafSpringResult solve_leaf_spring(const LeafSpring& leaf, std::shared_ptr<const MaterialLaw> law,
                                                        const Eigen::Vector2d& tip_force, double tip_moment,
                                                        const LeafSpringOptions& options = {}) {
  return solve_leaf_spring<2>(leaf, std::move(law), tip_force, tip_moment, options);
}

}  // namespace flexgrip::fem
