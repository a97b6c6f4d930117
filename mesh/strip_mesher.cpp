#include "mesh/strip_mesher.hpp"

#include "mesh/grid_triangulation.hpp"
#include "mesh/input_error.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <map>

namespace flexgrip::mesh {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using Fb = CGAL::Constrained_triangulation_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Point = Kernel::Point_2;
}  // namespace

GridTriangulation triangulate_grid(const std::vector<double>& s, const std::vector<double>& n) {
  Cdt cdt;
  GridTriangulation g;
  for (std::size_t j = 0; j < n.size(); ++j)
    for (std::size_t i = 0; i < s.size(); ++i) {
      auto v = cdt.insert(Point(s[i], n[j]));
      v->info() = static_cast<int>(g.points.size());
      g.points.emplace_back(s[i], n[j]);
    }
  const Point corner[4] = {Point(s.front(), n.front()), Point(s.back(), n.front()), Point(s.back(), n.back()), Point(s.front(), n.back())};
  for (int k = 0; k < 4; ++k) cdt.insert_constraint(corner[k], corner[(k + 1) % 4]);
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const int a = f->vertex(0)->info(), b = f->vertex(1)->info(), c = f->vertex(2)->info();
    if (a < 0 || b < 0 || c < 0) continue;  // a vertex CGAL added (none for a convex outline)
    g.triangles.push_back({a, b, c});
  }
  return g;
}

double fillet_factor(double s, double length, double thickness, double r) {
  if (r <= 0.0) return 1.0;
  const double d = 0.5 * length - std::abs(s);
  if (d >= r) return 1.0;
  return 1.0 + 2.0 * (r - std::sqrt(std::max(0.0, r * r - (r - d) * (r - d)))) / thickness;
}

std::vector<double> graded_coordinates(double lo, double hi, int divisions, double beta) {
  if (!(beta >= 1.0) || beta > 10.0) throw InputError("mesh.grading", std::to_string(beta), "expected 1 <= grading <= 10");
  std::vector<double> x;
  for (int i = 0; i <= divisions; ++i) {
    const double xi = static_cast<double>(i) / divisions;
    const double g = xi <= 0.5 ? 0.5 * std::pow(2.0 * xi, beta) : 1.0 - 0.5 * std::pow(2.0 * (1.0 - xi), beta);
    x.push_back(lo + (hi - lo) * g);
  }
  return x;
}

TriMesh mesh_strip(double length, double width, const Eigen::Vector2d& centre, double angle, double out_of_plane, int region,
                   const StripMeshOptions& o) {
  if (o.divisions_along < 1 || o.divisions_across < 1)
    throw InputError("mesh.divisions", std::to_string(o.divisions_along) + "x" + std::to_string(o.divisions_across),
                     "need at least one element along and across");
  if (!(length > 0.0) || !(width > 0.0)) throw InputError("strip size", millimetres(length), "must be > 0 mm");
  const GridTriangulation g = triangulate_grid(graded_coordinates(-0.5 * length, 0.5 * length, o.divisions_along, o.grading),
                                               graded_coordinates(-0.5 * width, 0.5 * width, o.divisions_across, o.grading));
  TriMesh m;
  std::vector<Eigen::Vector2d> pts = g.points;
  std::map<std::pair<int, int>, int> midside;
  auto mid = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto it = midside.find(key);
    if (it != midside.end()) return it->second;
    const int id = static_cast<int>(pts.size());
    pts.push_back(0.5 * (pts[static_cast<std::size_t>(a)] + pts[static_cast<std::size_t>(b)]));
    midside[key] = id;
    return id;
  };
  for (const auto& t : g.triangles) m.elements.push_back({t[0], t[1], t[2], mid(t[0], t[1]), mid(t[1], t[2]), mid(t[2], t[0])});
  // root fillets: stretch the cross coordinate with the local thickness (mid-side nodes included,
  // so boundary edges follow the arcs)
  if (o.fillet_radius > 0.0)
    for (auto& p : pts) p.y() *= fillet_factor(p.x(), length, width, o.fillet_radius);
  const double ca = std::cos(angle), sa = std::sin(angle);
  m.nodes.resize(static_cast<Eigen::Index>(pts.size()), 2);
  const double tol = 1e-9 * length;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Eigen::Vector2d p = pts[k];
    m.nodes(static_cast<Eigen::Index>(k), 0) = centre.x() + ca * p.x() - sa * p.y();
    m.nodes(static_cast<Eigen::Index>(k), 1) = centre.y() + sa * p.x() + ca * p.y();
    if (std::abs(p.x() + 0.5 * length) < tol) m.node_sets["root"].push_back(static_cast<int>(k));
    if (std::abs(p.x() - 0.5 * length) < tol) m.node_sets["tip"].push_back(static_cast<int>(k));
    if (std::abs(p.x() + 0.5 * length) < tol && std::abs(p.y()) < tol) m.node_sets["root_mid"].push_back(static_cast<int>(k));
    if (std::abs(p.x() - 0.5 * length) < tol && std::abs(p.y()) < tol) m.node_sets["tip_mid"].push_back(static_cast<int>(k));
  }
  m.thickness.assign(m.elements.size(), out_of_plane);
  m.region.assign(m.elements.size(), region);
  return m;
}

}  // namespace flexgrip::mesh
