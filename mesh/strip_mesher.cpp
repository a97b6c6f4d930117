#include "mesh/strip_mesher.hpp"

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

TriMesh mesh_strip(double length, double width, const Eigen::Vector2d& centre, double angle,
                   double out_of_plane, int region, const StripMeshOptions& o) {
  if (o.divisions_along < 1 || o.divisions_across < 1)
    throw InputError("mesh.divisions", std::to_string(o.divisions_along) + "x" + std::to_string(o.divisions_across),
                     "need at least one element along and across");
  if (!(length > 0.0) || !(width > 0.0)) throw InputError("strip size", millimetres(length), "must be > 0 mm");
  const int nx = o.divisions_along, ny = o.divisions_across;
  if (!(o.grading >= 1.0) || o.grading > 10.0)
    throw InputError("mesh.grading", std::to_string(o.grading), "expected 1 <= grading <= 10");
  const double beta = o.grading;
  auto graded = [beta](double xi) {
    return xi <= 0.5 ? 0.5 * std::pow(2.0 * xi, beta) : 1.0 - 0.5 * std::pow(2.0 * (1.0 - xi), beta);
  };
  // corner grid in the strip's own coordinates (s along, n across), triangulated by CGAL with the
  // outline as constraints
  Cdt cdt;
  std::vector<Eigen::Vector2d> local;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double s = length * (graded(static_cast<double>(i) / nx) - 0.5);
      const double n = width * (graded(static_cast<double>(j) / ny) - 0.5);
      auto v = cdt.insert(Point(s, n));
      v->info() = static_cast<int>(local.size());
      local.emplace_back(s, n);
    }
  const Point corner[4] = {Point(-0.5 * length, -0.5 * width), Point(0.5 * length, -0.5 * width),
                           Point(0.5 * length, 0.5 * width), Point(-0.5 * length, 0.5 * width)};
  for (int k = 0; k < 4; ++k) cdt.insert_constraint(corner[k], corner[(k + 1) % 4]);

  TriMesh m;
  std::vector<Eigen::Vector2d> pts = local;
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
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const int a = f->vertex(0)->info(), b = f->vertex(1)->info(), c = f->vertex(2)->info();
    if (a < 0 || b < 0 || c < 0) continue;  // a vertex CGAL added (none for a convex outline)
    m.elements.push_back({a, b, c, mid(a, b), mid(b, c), mid(c, a)});
  }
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
