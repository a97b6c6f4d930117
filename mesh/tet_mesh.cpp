#include "mesh/tet_mesh.hpp"

#include "mesh/tri_mesh.hpp"

#include "mesh/grid_triangulation.hpp"
#include "mesh/input_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace flexgrip::mesh {

void TetMesh::append(const TetMesh& other, const std::string& prefix) { append_mesh(*this, other, prefix); }

TetMeshQuality quality(const TetMesh& mesh) {
  TetMeshQuality q;
  q.nodes = mesh.node_count();
  q.elements = mesh.element_count();
  q.min_dihedral_deg = 180.0;
  q.min_volume = std::numeric_limits<double>::infinity();
  const int faces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};  // face opposite corner k
  for (const auto& e : mesh.elements) {
    Eigen::Vector3d p[4];
    for (int k = 0; k < 4; ++k) p[k] = mesh.nodes.row(e[static_cast<std::size_t>(k)]).transpose();
    const double vol = (p[1] - p[0]).cross(p[2] - p[0]).dot(p[3] - p[0]) / 6.0;
    q.min_volume = std::min(q.min_volume, vol);
    Eigen::Vector3d normal[4];
    double area_max = 0.0, longest = 0.0;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d a = p[faces[k][0]], b = p[faces[k][1]], c = p[faces[k][2]];
      normal[k] = (b - a).cross(c - a);
      area_max = std::max(area_max, 0.5 * normal[k].norm());
      normal[k].normalize();
    }
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        longest = std::max(longest, (p[i] - p[j]).norm());
        const double ang = 180.0 - std::acos(std::clamp(normal[i].dot(normal[j]), -1.0, 1.0)) * 180.0 / std::numbers::pi;
        q.min_dihedral_deg = std::min(q.min_dihedral_deg, ang);
        q.max_dihedral_deg = std::max(q.max_dihedral_deg, ang);
      }
    const double min_height = 3.0 * std::abs(vol) / area_max;
    q.max_aspect_ratio = std::max(q.max_aspect_ratio, longest / min_height);
  }
  return q;
}

TetMesh mesh_plate(double length, double width_from, double width_to, double thickness, const PlateFrame& f, int region,
                   const PlateMeshOptions& o) {
  if (o.divisions_along < 1 || o.divisions_across < 1 || o.layers < 1)
    throw InputError("mesh.divisions",
                     std::to_string(o.divisions_along) + "x" + std::to_string(o.divisions_across) + "x" + std::to_string(o.layers),
                     "need at least one element along, across and through the thickness");
  if (!(length > 0.0) || !(thickness > 0.0) || !(width_to > width_from))
    throw InputError("plate size", millimetres(length), "must be > 0 mm");
  const GridTriangulation g = triangulate_grid(graded_coordinates(-0.5 * length, 0.5 * length, o.divisions_along, o.grading),
                                               graded_coordinates(width_from, width_to, o.divisions_across, o.grading));
  const int np = static_cast<int>(g.points.size());
  const int nl = o.layers;
  // corner nodes: planform point p at layer k has index k·np + p
  std::vector<Eigen::Vector3d> local;  // (s, w, n)
  for (int k = 0; k <= nl; ++k)
    for (const auto& p : g.points) local.emplace_back(p.x(), p.y(), thickness * (static_cast<double>(k) / nl - 0.5));
  auto position = [&](const Eigen::Vector3d& l) {
    return Eigen::Vector3d(f.centre + l.x() * f.along + l.y() * f.across + l.z() * f.normal);
  };
  std::vector<std::array<int, 4>> tets;
  for (int k = 0; k < nl; ++k)
    for (const auto& t : g.triangles) {
      std::array<int, 3> v = t;
      std::sort(v.begin(), v.end());  // planform indices order the diagonals (consistent splitting)
      auto bot = [&](int i) { return k * np + v[static_cast<std::size_t>(i)]; };
      auto top = [&](int i) { return (k + 1) * np + v[static_cast<std::size_t>(i)]; };
      tets.push_back({bot(0), bot(1), bot(2), top(2)});
      tets.push_back({bot(0), bot(1), top(1), top(2)});
      tets.push_back({bot(0), top(0), top(1), top(2)});
    }
  TetMesh m;
  std::vector<Eigen::Vector3d> pts;
  for (const auto& l : local) pts.push_back(l);
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    if (const auto it = mid.find(key); it != mid.end()) return it->second;
    const int id = static_cast<int>(pts.size());
    pts.push_back(0.5 * (pts[static_cast<std::size_t>(a)] + pts[static_cast<std::size_t>(b)]));
    mid[key] = id;
    return id;
  };
  for (auto t : tets) {
    auto vol = [&](const std::array<int, 4>& c) {
      const Eigen::Vector3d p0 = position(local[static_cast<std::size_t>(c[0])]);
      return (position(local[static_cast<std::size_t>(c[1])]) - p0)
          .cross(position(local[static_cast<std::size_t>(c[2])]) - p0)
          .dot(position(local[static_cast<std::size_t>(c[3])]) - p0);
    };
    if (vol(t) < 0.0) std::swap(t[1], t[2]);
    std::array<int, 10> e{};
    for (int c = 0; c < 4; ++c) e[static_cast<std::size_t>(c)] = t[static_cast<std::size_t>(c)];
    const int edges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
    for (int k = 0; k < 6; ++k)
      e[static_cast<std::size_t>(4 + k)] = midpoint(t[static_cast<std::size_t>(edges[k][0])], t[static_cast<std::size_t>(edges[k][1])]);
    m.elements.push_back(e);
  }
  if (o.fillet_radius > 0.0)
    for (auto& p : pts) p.z() *= fillet_factor(p.x(), length, thickness, o.fillet_radius);
  m.nodes.resize(static_cast<Eigen::Index>(pts.size()), 3);
  const double tol = 1e-9 * length;
  const double wmid = 0.5 * (width_from + width_to);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d& l = pts[i];
    m.nodes.row(static_cast<Eigen::Index>(i)) = position(l).transpose();
    const int id = static_cast<int>(i);
    const bool root = std::abs(l.x() + 0.5 * length) < tol, tip = std::abs(l.x() - 0.5 * length) < tol;
    const bool mid_surface = std::abs(l.z()) < tol;
    if (root) m.node_sets["root"].push_back(id);
    if (tip) m.node_sets["tip"].push_back(id);
    if (root && mid_surface) m.node_sets["root_mid"].push_back(id);
    if (tip && mid_surface) m.node_sets["tip_mid"].push_back(id);
    if (root && mid_surface && std::abs(l.y() - wmid) < tol) m.node_sets["root_centre"].push_back(id);
  }
  m.region.assign(m.elements.size(), region);
  return m;
}

}  // namespace flexgrip::mesh
