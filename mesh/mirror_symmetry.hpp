#pragma once
/// @file Symmetries of a hinge's mesh: the mirror in the plane x = 0 (a hinge's bisector and axis lie
/// in it) and the point reflection through the origin that swaps its two blocks.

#include "mesh/tet_mesh.hpp"
#include "mesh/tri_mesh.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace flexgrip::mesh {

/// The node map of the mirror x → −x when it maps the mesh onto itself: every element onto an
/// element of the same node positions (within 1e-9 of the mesh's size) and, in 2-D, the same
/// thickness; each of the named node sets onto itself. map[n] is the mirror image of node n (an
/// involution). Empty when the mesh is not mirror-symmetric, or the map is ambiguous.
/// For TriMesh and TetMesh.
template <class Mesh>
[[nodiscard]] std::optional<std::vector<int>> mirror_x_map(const Mesh& mesh, const std::vector<std::string>& node_sets);

/// The node map of the point reflection through the origin, x → −x (in 2-D the half turn about the
/// hinge axis), when it maps the mesh onto itself (as mirror_x_map) and the node set `set_a` onto
/// `set_b` and back: a hinge whose image is itself with its blocks swapped. map[n] is the image of
/// node n (an involution). An isotropic material's energy does not change under the reflection.
template <class Mesh>
[[nodiscard]] std::optional<std::vector<int>> inversion_map(const Mesh& mesh, const std::string& set_a, const std::string& set_b);

}  // namespace flexgrip::mesh
