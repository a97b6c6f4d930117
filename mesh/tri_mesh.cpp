#include "mesh/tri_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace flexgrip::mesh {

void TriMesh::append(const TriMesh& other, const std::string& prefix) {
  append_mesh(*this, other, prefix);
  thickness.insert(thickness.end(), other.thickness.begin(), other.thickness.end());
}

TriMeshQuality quality(const TriMesh& mesh) {
  TriMeshQuality q;
  q.nodes = mesh.node_count();
  q.elements = mesh.element_count();
  q.min_angle_deg = 180.0;
  q.min_area = std::numeric_limits<double>::infinity();
  for (const auto& e : mesh.elements) {
    const Eigen::Vector2d p[3] = {mesh.nodes.row(e[0]).transpose(), mesh.nodes.row(e[1]).transpose(), mesh.nodes.row(e[2]).transpose()};
    const Eigen::Vector2d a = p[1] - p[0], b = p[2] - p[0];
    const double area = 0.5 * (a.x() * b.y() - a.y() * b.x());
    q.min_area = std::min(q.min_area, area);
    double longest = 0.0;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
      const double ang = std::acos(std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0)) * 180.0 / std::numbers::pi;
      q.min_angle_deg = std::min(q.min_angle_deg, ang);
      q.max_angle_deg = std::max(q.max_angle_deg, ang);
      longest = std::max(longest, u.norm());
    }
    // shortest altitude = 2·area / longest edge
    q.max_aspect_ratio = std::max(q.max_aspect_ratio, longest * longest / (2.0 * std::abs(area)));
  }
  return q;
}

}  // namespace flexgrip::mesh
