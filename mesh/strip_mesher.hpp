#pragma once
/// @file T6 meshes of straight leaf strips, by CGAL constrained Delaunay triangulation.

#include "mesh/tri_mesh.hpp"

namespace flexgrip::mesh {

/// Element size control of a strip.
struct StripMeshOptions {
  int divisions_along = 40;   ///< element columns along the leaf (≥ 1)
  int divisions_across = 4;   ///< element rows through the thickness (≥ 1)
};

/// A straight strip of length `length` and width `width` (in the plane), its axis through
/// `centre` at `angle` to the x axis, meshed by a constrained Delaunay triangulation (CGAL) of a
/// grid of points with the requested spacing along and across, then made quadratic.
/// Node sets: "root" (s = −L/2 end), "tip" (s = +L/2 end), "root_mid" (the root node on the axis,
/// when divisions_across is even), "tip_mid".
/// @param out_of_plane  thickness stored on every element, m
[[nodiscard]] TriMesh mesh_strip(double length, double width, const Eigen::Vector2d& centre,
                                 double angle, double out_of_plane, int region,
                                 const StripMeshOptions& options);

}  // namespace flexgrip::mesh
