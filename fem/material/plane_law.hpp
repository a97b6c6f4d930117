#pragma once
/// @file 2-D reductions of a 3-D hyperelastic law: plane strain and plane stress.

#include "fem/material/material_response.hpp"

namespace flexgrip::fem {

enum class PlaneMode { plane_stress, plane_strain };

/// Plane strain: F_33 = 1. Plane stress (MaterialLaw::plane_stress): F_33 solved by Newton so
/// that P_33 = 0, the tangent condensed statically, A_2D = A_ab − A_a,33 A_33,b / A_33,33; the
/// energy is then stationary in F_33, so P_2D = ∂W/∂F_2D still holds.
[[nodiscard]] PlaneResponse evaluate_plane(const MaterialLaw& law, PlaneMode mode, const Eigen::Matrix2d& F, Order order = Order::tangent);

/// The 3×3 gradient of a plane state.
[[nodiscard]] Eigen::Matrix3d embed(const Eigen::Matrix2d& F, double stretch_33);

}  // namespace flexgrip::fem
