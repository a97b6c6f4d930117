#pragma once
/// @file Quadratic triangle T6: shape functions and a degree-4 quadrature.
///
/// Reference triangle (0,0), (1,0), (0,1); node order as mesh::TriMesh (corners, then mid-sides
/// 0–1, 1–2, 2–0).

#include <Eigen/Core>
#include <array>

namespace flexgrip::fem::tri6 {

using Shape = Eigen::Matrix<double, 6, 1>;
using ShapeGradient = Eigen::Matrix<double, 6, 2>;  ///< row a: ∂N_a/∂(ξ, η)

[[nodiscard]] Shape shape(double xi, double eta);
[[nodiscard]] ShapeGradient shape_gradient(double xi, double eta);

/// Six-point rule exact for degree 4 (Dunavant 1985); weights sum to the reference area ½.
struct QuadraturePoint {
  double xi, eta, weight;
};
[[nodiscard]] const std::array<QuadraturePoint, 6>& quadrature();

}  // namespace flexgrip::fem::tri6
