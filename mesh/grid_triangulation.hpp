#pragma once
/// @file CGAL constrained Delaunay triangulation of a rectangular grid of points (internal to
/// mesh/): the planform of strips and plates.

#include <Eigen/Core>
#include <array>
#include <vector>

namespace flexgrip::mesh {

struct GridTriangulation {
  std::vector<Eigen::Vector2d> points;        ///< grid points, index = j·(n_s) + i
  std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise
};

/// Triangulates the points (s_i, n_j) with the rectangle's outline as constraints.
[[nodiscard]] GridTriangulation triangulate_grid(const std::vector<double>& s, const std::vector<double>& n);

/// Local thickness factor of a leaf with root fillets of radius r at both ends: at distance d
/// from the nearer end the thickness is t + 2(r − sqrt(r² − (r − d)²)) for d < r (a quarter circle
/// tangent to the leaf face and perpendicular to the block face), t beyond. Returns
/// thickness(s)/t for s ∈ [−L/2, L/2].
[[nodiscard]] double fillet_factor(double s, double length, double thickness, double radius);

/// Grid coordinates on [lo, hi] in `divisions` intervals with radical grading β toward both ends.
[[nodiscard]] std::vector<double> graded_coordinates(double lo, double hi, int divisions, double grading);

}  // namespace flexgrip::mesh
