#pragma once
/// @file Quadratic triangle meshes (T6) of planar profiles, plain data.
///
/// Node order of a T6 element: corners 0, 1, 2 counter-clockwise, then mid-side nodes
/// 3 (edge 0–1), 4 (edge 1–2), 5 (edge 2–0).

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <vector>

namespace flexgrip::mesh {

struct TriMesh {
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> nodes;  ///< reference positions, m
  std::vector<std::array<int, 6>> elements;                         ///< T6 connectivity
  std::vector<double> thickness;                                    ///< out-of-plane thickness per element, m
  std::vector<int> region;                                          ///< region (e.g. leaf number) per element
  std::map<std::string, std::vector<int>> node_sets;                ///< named node lists, e.g. "leaf1/root"

  [[nodiscard]] int node_count() const { return static_cast<int>(nodes.rows()); }
  [[nodiscard]] int element_count() const { return static_cast<int>(elements.size()); }

  /// Appends another mesh (no nodes are merged); its node sets are renamed prefix + name.
  void append(const TriMesh& other, const std::string& prefix);
};

/// Shape measures of a triangle mesh (corner nodes).
struct TriMeshQuality {
  int nodes = 0;
  int elements = 0;
  double min_angle_deg = 0.0;     ///< smallest corner angle, degrees
  double max_angle_deg = 0.0;     ///< largest corner angle, degrees
  double max_aspect_ratio = 0.0;  ///< longest edge / shortest altitude
  double min_area = 0.0;          ///< m²; > 0 for a valid, counter-clockwise mesh
};

[[nodiscard]] TriMeshQuality quality(const TriMesh& mesh);

/// Appends the nodes, elements, regions and node sets of `src` to `dst` (no nodes merged; src's
/// node sets are renamed prefix + name). For TriMesh and TetMesh.
template <class Mesh>
void append_mesh(Mesh& dst, const Mesh& src, const std::string& prefix) {
  const int offset = dst.node_count();
  decltype(dst.nodes) all(offset + src.node_count(), dst.nodes.cols());
  all.topRows(offset) = dst.nodes;
  all.bottomRows(src.node_count()) = src.nodes;
  dst.nodes = std::move(all);
  for (auto e : src.elements) {
    for (int& n : e) n += offset;
    dst.elements.push_back(e);
  }
  dst.region.insert(dst.region.end(), src.region.begin(), src.region.end());
  for (const auto& [name, set] : src.node_sets) {
    auto& out = dst.node_sets[prefix + name];
    for (int n : set) out.push_back(n + offset);
  }
}

}  // namespace flexgrip::mesh
