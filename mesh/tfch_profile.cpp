#include "mesh/tfch_profile.hpp"

#include <numbers>
#include <string>

namespace flexgrip::mesh {

TriMesh mesh_tfch_profile(const HingeGeometry& h, const StripMeshOptions& options) {
  h.validate();
  mesh::StripMeshOptions options_with_fillet = options;
  options_with_fillet.fillet_radius = h.fillet_radius;
  const double w = h.middle_leaf_width();  // each crossing direction carries (h − 2g)/2
  constexpr double quarter = std::numbers::pi / 4.0;
  TriMesh m;
  m.nodes.resize(0, 2);
  // leaf 1 along (sin 45°, cos 45°): 45° from x; leaf 2 along (−sin 45°, cos 45°): 135° from x,
  // meshed as leaf 1's mirror image in x = 0 so that the profile is mirror-symmetric element by
  // element (fem uses that to take the −θ half of a stroke from the +θ half)
  const TriMesh leaf1 = mesh_strip(h.leaf_length, h.thickness, Eigen::Vector2d::Zero(), quarter, w, 1, options_with_fillet);
  TriMesh leaf2 = leaf1;
  leaf2.nodes.col(0) = -leaf2.nodes.col(0);
  for (auto& e : leaf2.elements) e = {e[0], e[2], e[1], e[5], e[4], e[3]};  // counter-clockwise again
  for (int& r : leaf2.region) r = 2;
  m.append(leaf1, "leaf1/");
  m.append(leaf2, "leaf2/");
  for (const char* leaf : {"leaf1/", "leaf2/"}) {
    for (int n : m.node_sets[std::string(leaf) + "root"]) m.node_sets["fixed"].push_back(n);
    for (int n : m.node_sets[std::string(leaf) + "tip"]) m.node_sets["moving"].push_back(n);
  }
  return m;
}

}  // namespace flexgrip::mesh
