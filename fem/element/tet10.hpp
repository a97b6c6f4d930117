#pragma once
/// @file Quadratic tetrahedron T10: shape functions and a degree-2 quadrature.
///
/// Reference tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1). Node order as VTK, Gmsh and
/// Abaqus C3D10: corners 0–3, then mid-edges 0–1, 1–2, 2–0, 0–3, 1–3, 2–3.

#include <Eigen/Core>
#include <array>

namespace flexgrip::fem::tet10 {

using Shape = Eigen::Matrix<double, 10, 1>;
using ShapeGradient = Eigen::Matrix<double, 10, 3>;  ///< row a: ∂N_a/∂(ξ, η, ζ)

[[nodiscard]] Shape shape(double xi, double eta, double zeta);
[[nodiscard]] ShapeGradient shape_gradient(double xi, double eta, double zeta);

/// Edges of the mid-edge nodes 4..9 as pairs of corners.
inline constexpr std::array<std::array<int, 2>, 6> edges{{{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}}};

struct QuadraturePoint {
  double xi, eta, zeta, weight;
};
/// Four-point rule exact for degree 2 (the rule of Abaqus C3D10); weights sum to ⅙.
[[nodiscard]] const std::array<QuadraturePoint, 4>& quadrature();

}  // namespace flexgrip::fem::tet10
