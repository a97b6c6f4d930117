#include "mesh/mirror_symmetry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace flexgrip::mesh {

namespace {

double thickness_of(const TriMesh& m, std::size_t e) { return e < m.thickness.size() ? m.thickness[e] : 0.0; }
double thickness_of(const TetMesh&, std::size_t) { return 0.0; }

}  // namespace

template <class Mesh>
std::optional<std::vector<int>> mirror_x_map(const Mesh& mesh, const std::vector<std::string>& node_sets) {
  constexpr int dim = static_cast<int>(decltype(mesh.nodes)::ColsAtCompileTime);
  using Point = Eigen::Matrix<double, 1, dim>;
  const int n = mesh.node_count();
  if (n == 0) return std::nullopt;
  const double size = (mesh.nodes.colwise().maxCoeff() - mesh.nodes.colwise().minCoeff()).maxCoeff();
  const double tol = 1e-9 * size;
  // elements keyed by their centroid on a grid of 1e-7 of the size: the mirror negates x, and
  // rounding half away from zero is odd, so an image's key is its original's with x negated
  const double cell = 1e-7 * size;
  using Key = std::array<long long, dim>;
  const auto key = [&](const Point& c) {
    Key k{};
    for (int d = 0; d < dim; ++d) k[static_cast<std::size_t>(d)] = std::llround(c(d) / cell);
    return k;
  };
  const auto centroid = [&](const auto& e) {
    Point c = Point::Zero();
    for (int v : e) c += mesh.nodes.row(v);
    return Point(c / static_cast<double>(e.size()));
  };
  std::multimap<Key, std::size_t> by_centroid;
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) by_centroid.emplace(key(centroid(mesh.elements[e])), e);

  std::vector<int> map(static_cast<std::size_t>(n), -1);
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    const auto& nodes = mesh.elements[e];
    Point c = centroid(nodes);
    c(0) = -c(0);
    const auto [lo, hi] = by_centroid.equal_range(key(c));
    int matches = 0;
    std::array<int, std::tuple_size_v<std::decay_t<decltype(nodes)>>> image{};
    for (auto it = lo; it != hi; ++it) {
      const auto& other = mesh.elements[it->second];
      if (std::abs(thickness_of(mesh, e) - thickness_of(mesh, it->second)) > 1e-12 * std::abs(thickness_of(mesh, e))) continue;
      bool all = true;
      for (std::size_t a = 0; a < nodes.size() && all; ++a) {
        Point p = mesh.nodes.row(nodes[a]);
        p(0) = -p(0);
        int found = -1;
        for (int v : other)
          if ((mesh.nodes.row(v) - p).norm() <= tol) found = found < 0 ? v : -2;
        all = found >= 0;
        image[a] = found;
      }
      if (all && ++matches == 1)
        for (std::size_t a = 0; a < nodes.size(); ++a) {
          int& m = map[static_cast<std::size_t>(nodes[a])];
          if (m >= 0 && m != image[a]) return std::nullopt;  // one node, two images
          m = image[a];
        }
    }
    if (matches != 1) return std::nullopt;
  }
  for (int v = 0; v < n; ++v) {
    const int m = map[static_cast<std::size_t>(v)];
    if (m < 0 || map[static_cast<std::size_t>(m)] != v) return std::nullopt;  // a node in no element, or not an involution
  }
  for (const auto& name : node_sets) {
    const auto it = mesh.node_sets.find(name);
    if (it == mesh.node_sets.end()) return std::nullopt;
    std::vector<int> set = it->second, image;
    for (int v : set) image.push_back(map[static_cast<std::size_t>(v)]);
    std::sort(set.begin(), set.end());
    std::sort(image.begin(), image.end());
    if (set != image) return std::nullopt;
  }
  return map;
}

template std::optional<std::vector<int>> mirror_x_map<TriMesh>(const TriMesh&, const std::vector<std::string>&);
template std::optional<std::vector<int>> mirror_x_map<TetMesh>(const TetMesh&, const std::vector<std::string>&);

}  // namespace flexgrip::mesh
