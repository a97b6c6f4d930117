#pragma once
/// @file The 3-D TFCH: three leaf plates crossing at ±45°, meshed with T10.

#include "mesh/hinge_geometry.hpp"
#include "mesh/tet_mesh.hpp"

namespace flexgrip::mesh {

/// The middle leaf (region 1, width (h − 2g)/2, centred on z = 0) leans one way (+45° from x
/// in the profile plane), the two outer leaves (regions 2 and 3, width (h − 2g)/4 each, a gap g
/// from the middle leaf along the axis z) lean the other way. All three cross at the origin
/// (the hinge axis is z). Node sets: "fixed" (every leaf root, y < 0), "moving" (every tip),
/// and "leafN/..." of each plate.
[[nodiscard]] TetMesh mesh_tfch_solid(const HingeGeometry& hinge, const PlateMeshOptions& options);

}  // namespace flexgrip::mesh
