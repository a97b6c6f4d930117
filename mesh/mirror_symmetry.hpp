#pragma once
/// @file Mirror symmetry of a mesh in the plane x = 0 (a hinge's bisector and axis lie in it).

#include "mesh/tet_mesh.hpp"
#include "mesh/tri_mesh.hpp"

#include <optional>
#include <string>
#include <vector>

namespace flexgrip::mesh {

/// The node map of the mirror x → −x when it maps the mesh onto itself: every element onto an
/// element of the same node positions (within 1e-9 of the mesh's size) and, in 2-D, the same
/// thickness; each of the named node sets onto itself. map[n] is the mirror image of node n (an
/// involution). Empty when the mesh is not mirror-symmetric, or the map is ambiguous.
/// For TriMesh and TetMesh.
template <class Mesh>
[[nodiscard]] std::optional<std::vector<int>> mirror_x_map(const Mesh& mesh, const std::vector<std::string>& node_sets);

}  // namespace flexgrip::mesh
