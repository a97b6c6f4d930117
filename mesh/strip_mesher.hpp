#pragma once
/// @file T6 meshes of straight leaf strips, by CGAL constrained Delaunay triangulation.

#include "mesh/tri_mesh.hpp"

namespace flexgrip::mesh {

/// Element size control of a strip.
struct StripMeshOptions {
  int divisions_along = 40;  ///< element columns along the leaf (≥ 1)
  int divisions_across = 4;  ///< element rows through the thickness (≥ 1)
  /// Radical grading β ≥ 1 toward both ends and both faces: a grid coordinate ξ ∈ [0, 1] is
  /// placed at ½(2ξ)^β (mirrored for ξ > ½). β = 1 is uniform; β > 1 refines the corners where a
  /// rigid block meets a free face, whose stress singularity otherwise caps the convergence rate.
  double grading = 1.0;
  /// Root fillets of this radius at both ends (quarter circles from the leaf faces to the block
  /// faces; the strip's end faces widen to width + 2r), m. 0 = sharp.
  double fillet_radius = 0.0;
};

/// A straight strip of length `length` and width `width` (in the plane), its axis through
/// `centre` at `angle` to the x axis, meshed by a constrained Delaunay triangulation (CGAL) of a
/// grid of points with the requested spacing along and across (graded, see StripMeshOptions),
/// then made quadratic (mid-side nodes at edge midpoints: straight-sided elements).
/// Node sets: "root" (s = −L/2 end), "tip" (s = +L/2 end), "root_mid" (the root node on the axis,
/// when divisions_across is even), "tip_mid".
/// @param out_of_plane  thickness stored on every element, m
[[nodiscard]] TriMesh mesh_strip(double length, double width, const Eigen::Vector2d& centre, double angle, double out_of_plane, int region,
                                 const StripMeshOptions& options);

}  // namespace flexgrip::mesh
