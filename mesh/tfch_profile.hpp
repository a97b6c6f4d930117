#pragma once
/// @file The 2-D profile of a TFCH seen along its axis: two leaf strips crossing at ±45°.

#include "mesh/hinge_geometry.hpp"
#include "mesh/strip_mesher.hpp"

namespace flexgrip::mesh {

/// The two crossing directions of a TFCH as two strips of length L and in-plane width t that
/// cross at their midpoints at the origin, at ±45° to the bisector (the y axis). They overlap in
/// the plane but are not joined (they lie at different heights along the axis). Each carries the
/// out-of-plane width of its direction, (h − 2g)/2. Leaf 1 leans right (+45° from y), leaf 2
/// left. Node sets: "fixed" (both roots, y < 0, to the fixed block), "moving" (both tips), and
/// "leaf1/root", "leaf1/tip", "leaf2/root", "leaf2/tip". Each strip has its leaf's thickness
/// (HingeGeometry::leaf_offsets); when the two outer leaves differ, each is a strip of its own,
/// half the width (regions 2 and 3, sets "leaf2/…" and "leaf3/…"), and the profile is no longer
/// mirror-symmetric.
[[nodiscard]] TriMesh mesh_tfch_profile(const HingeGeometry& hinge, const StripMeshOptions& options);

}  // namespace flexgrip::mesh
