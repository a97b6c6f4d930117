#include "mesh/tfch_solid.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace flexgrip::mesh {

TetMesh mesh_tfch_solid(const HingeGeometry& h, const PlateMeshOptions& options) {
  h.validate();
  PlateMeshOptions o = options;
  o.fillet_radius = h.fillet_radius;
  const double c = std::cos(std::numbers::pi / 4.0);
  PlateFrame a;  // middle leaf, along (cos 45°, sin 45°)
  a.along = Eigen::Vector3d(c, c, 0.0);
  a.normal = Eigen::Vector3d(-c, c, 0.0);
  a.across = Eigen::Vector3d::UnitZ();
  PlateFrame b;  // outer leaves, along (cos 135°, sin 135°)
  b.along = Eigen::Vector3d(-c, c, 0.0);
  b.normal = Eigen::Vector3d(-c, -c, 0.0);
  b.across = Eigen::Vector3d::UnitZ();
  const double wm = h.middle_leaf_width(), wo = h.outer_leaf_width(), g = h.leaf_gap;
  TetMesh m;
  m.nodes.resize(0, 3);
  m.append(mesh_plate(h.leaf_length, -0.5 * wm, 0.5 * wm, h.leaf_thickness(1), a, 1, o), "leaf1/");
  m.append(mesh_plate(h.leaf_length, 0.5 * wm + g, 0.5 * wm + g + wo, h.leaf_thickness(2), b, 2, o), "leaf2/");
  m.append(mesh_plate(h.leaf_length, -0.5 * wm - g - wo, -0.5 * wm - g, h.leaf_thickness(3), b, 3, o), "leaf3/");
  for (const char* leaf : {"leaf1/", "leaf2/", "leaf3/"}) {
    for (int n : m.node_sets[std::string(leaf) + "root"]) m.node_sets["fixed"].push_back(n);
    for (int n : m.node_sets[std::string(leaf) + "tip"]) m.node_sets["moving"].push_back(n);
  }
  return m;
}

}  // namespace flexgrip::mesh
