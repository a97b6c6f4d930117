#include "mesh/tfch_profile.hpp"

#include <numbers>
#include <string>
#include <vector>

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
  const TriMesh leaf1 = mesh_strip(h.leaf_length, h.leaf_thickness(1), Eigen::Vector2d::Zero(), quarter, w, 1, options_with_fillet);
  const auto mirror_image = [](TriMesh strip, int region) {
    strip.nodes.col(0) = -strip.nodes.col(0);
    for (auto& e : strip.elements) e = {e[0], e[2], e[1], e[5], e[4], e[3]};  // counter-clockwise again
    for (int& r : strip.region) r = region;
    return strip;
  };
  m.append(leaf1, "leaf1/");
  std::vector<std::string> leaves{"leaf1/", "leaf2/"};
  if (h.leaf_offsets[1] == h.leaf_offsets[2]) {
    // the outer leaves bend as one: a strip of their joint width
    m.append(mirror_image(h.leaf_offsets[1] == h.leaf_offsets[0]
                              ? leaf1
                              : mesh_strip(h.leaf_length, h.leaf_thickness(2), Eigen::Vector2d::Zero(), quarter, w, 1, options_with_fillet),
                          2),
             "leaf2/");
  } else {
    // a print's outer leaves of different thickness: both, overlapping in the plane, each of half the width
    for (int leaf : {2, 3}) {
      const std::string name = "leaf" + std::to_string(leaf) + "/";
      m.append(
          mirror_image(mesh_strip(h.leaf_length, h.leaf_thickness(leaf), Eigen::Vector2d::Zero(), quarter, 0.5 * w, 1, options_with_fillet),
                       leaf),
          name);
      if (leaf == 3) leaves.push_back(name);
    }
  }
  for (const std::string& leaf : leaves) {
    for (int n : m.node_sets[leaf + "root"]) m.node_sets["fixed"].push_back(n);
    for (int n : m.node_sets[leaf + "tip"]) m.node_sets["moving"].push_back(n);
  }
  return m;
}

}  // namespace flexgrip::mesh
