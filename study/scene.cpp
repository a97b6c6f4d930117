#include "study/scene.hpp"

#include "errors/errors.hpp"
#include "fem/element/tet10.hpp"
#include "fem/hinge_analysis.hpp"
#include "mesh/mirror_symmetry.hpp"
#include "mesh/tfch_profile.hpp"
#include "mesh/tfch_solid.hpp"
#include "study/models.hpp"
#include "study/solves.hpp"

#include <fmt/format.h>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

namespace flexgrip::study {

namespace {

constexpr double deg = std::numbers::pi / 180.0;

}  // namespace

/// The boundary of a T10 mesh as linear triangles (each quadratic face split in four), with
/// per-node values averaged from the elements, positions displaced by u and shown in mm.
viz::SurfaceMesh boundary_surface(const mesh::TetMesh& m, const Eigen::VectorXd& u, const std::vector<double>& nodal, bool edges) {
  static const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  auto edge_node = [](const std::array<int, 10>& e, int a, int b) {
    for (int k = 0; k < 6; ++k) {
      const auto& ed = fem::tet10::edges[static_cast<std::size_t>(k)];
      if ((ed[0] == a && ed[1] == b) || (ed[0] == b && ed[1] == a)) return e[static_cast<std::size_t>(4 + k)];
    }
    return -1;
  };
  std::map<std::array<int, 3>, std::pair<int, int>> count;  // sorted corners → (element, face)
  for (int el = 0; el < m.element_count(); ++el)
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> key{};
      for (int k = 0; k < 3; ++k)
        key[static_cast<std::size_t>(k)] = m.elements[static_cast<std::size_t>(el)][static_cast<std::size_t>(faces[f][k])];
      std::sort(key.begin(), key.end());
      const auto it = count.find(key);
      if (it == count.end())
        count.emplace(key, std::make_pair(el, f));
      else
        count.erase(it);
    }
  viz::SurfaceMesh s;
  s.positions.resize(static_cast<std::size_t>(m.node_count()));
  for (int n = 0; n < m.node_count(); ++n)
    for (int c = 0; c < 3; ++c)
      s.positions[static_cast<std::size_t>(n)][static_cast<std::size_t>(c)] =
          static_cast<float>(1e3 * (m.nodes(n, c) + (u.size() ? u(3 * n + c) : 0.0)));
  s.field.assign(nodal.begin(), nodal.end());
  for (const auto& [key, where] : count) {
    const auto& e = m.elements[static_cast<std::size_t>(where.first)];
    const int a = e[static_cast<std::size_t>(faces[where.second][0])], b = e[static_cast<std::size_t>(faces[where.second][1])],
              c = e[static_cast<std::size_t>(faces[where.second][2])];
    const int lf = faces[where.second][0], mf = faces[where.second][1], nf = faces[where.second][2];
    const int ab = edge_node(e, lf, mf), bc = edge_node(e, mf, nf), ca = edge_node(e, nf, lf);
    s.triangles.push_back({a, ab, ca});
    s.triangles.push_back({ab, b, bc});
    s.triangles.push_back({ca, bc, c});
    s.triangles.push_back({ab, bc, ca});
    if (edges) {
      s.edges.push_back({a, ab});
      s.edges.push_back({ab, b});
      s.edges.push_back({b, bc});
      s.edges.push_back({bc, c});
      s.edges.push_back({c, ca});
      s.edges.push_back({ca, a});
    }
  }
  return s;
}

/// A box [lo, hi] (mm) moved by the rigid motion x ↦ R x + t, as a flat-coloured surface with
/// its twelve edges.
viz::SurfaceMesh box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                          const std::array<float, 4>& colour) {
  viz::SurfaceMesh b;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
    const Eigen::Vector3d p = R * c + t;
    b.positions.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    b.triangles.push_back({q[0], q[1], q[2]});
    b.triangles.push_back({q[0], q[2], q[3]});
  }
  for (int k = 0; k < 8; ++k)
    for (int bit : {1, 2, 4})
      if (!(k & bit)) b.edges.push_back({k, k | bit});
  b.colour = colour;
  return b;
}

/// The rigid motion (R, t) that best maps points `from` onto `to` (least squares, Kabsch).
std::pair<Eigen::Matrix3d, Eigen::Vector3d> rigid_fit(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
  Eigen::Vector3d cf = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) cf += from[i], ct += to[i];
  cf /= static_cast<double>(from.size());
  ct /= static_cast<double>(to.size());
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) H += (from[i] - cf) * (to[i] - ct).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  return {R, ct - R * cf};
}

/// Polyline through `points` (mm) as a lines-only mesh in `colour`.
viz::SurfaceMesh polyline(const std::vector<Eigen::Vector3d>& points, const std::array<float, 4>& colour, bool closed) {
  viz::SurfaceMesh l;
  for (const auto& p : points) l.positions.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  const int n = static_cast<int>(points.size());
  for (int i = 0; i + 1 < n; ++i) l.edges.push_back({i, i + 1});
  if (closed && n > 2) l.edges.push_back({n - 1, 0});
  l.colour = colour;
  return l;
}

/// The hinge's rigid blocks (mm, translucent grey boxes behind the leaf roots, the moving one carried by the
/// block's fitted rigid motion), its axis through the crossing point and the angle's arc from the
/// bisector, with the label, on the front face.
std::vector<viz::SurfaceMesh> hinge_furniture(const mesh::TetMesh& m, const Eigen::VectorXd& u, double angle,
                                              std::vector<viz::Label>& labels) {
  const auto node = [&](int n) { return Eigen::Vector3d(1e3 * m.nodes(n, 0), 1e3 * m.nodes(n, 1), 1e3 * m.nodes(n, 2)); };
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = -lo;
  for (int n = 0; n < m.node_count(); ++n) lo = lo.cwiseMin(node(n)), hi = hi.cwiseMax(node(n));
  const double depth = 0.12 * (hi.y() - lo.y());
  // translucent: the blocks span the hinge's width in front of the leaves from most views
  const std::array<float, 4> grey{0.45f, 0.46f, 0.50f, 0.45f};
  std::vector<viz::SurfaceMesh> out;
  for (const char* set : {"fixed", "moving"}) {
    Eigen::Vector3d a = Eigen::Vector3d::Constant(1e30), b = -a;
    std::vector<Eigen::Vector3d> from, to;
    for (int n : m.node_sets.at(set)) {
      a = a.cwiseMin(node(n)), b = b.cwiseMax(node(n));
      from.push_back(node(n));
      to.push_back(node(n) + 1e3 * u.segment<3>(3 * n));
    }
    const bool fixed = std::string(set) == "fixed";
    if (fixed)
      a.y() -= depth;
    else
      b.y() += depth;
    const auto [R, t] = fixed ? std::make_pair(Eigen::Matrix3d::Identity().eval(), Eigen::Vector3d::Zero().eval()) : rigid_fit(from, to);
    out.push_back(box_mesh(a, b, R, t, grey));
  }
  const double r = 0.45 * (hi.y() - lo.y()), zf = hi.z() + 0.5;
  const std::array<float, 4> red{0.80f, 0.10f, 0.10f, 1.0f};
  out.push_back(polyline({{0.0, 0.0, lo.z() - 0.15 * (hi.z() - lo.z())}, {0.0, 0.0, hi.z() + 0.15 * (hi.z() - lo.z())}}, red));
  std::vector<Eigen::Vector3d> arc{{0.0, 0.0, zf}};
  for (int k = 0; k <= 24; ++k) {
    const double phi = 0.5 * std::numbers::pi + angle * k / 24.0;
    arc.emplace_back(r * std::cos(phi), r * std::sin(phi), zf);
  }
  arc.emplace_back(0.0, 0.0, zf);
  out.push_back(polyline({{0.0, 0.0, zf}, {0.0, 1.15 * r, zf}}, {0.2f, 0.2f, 0.2f, 1.0f}));
  out.push_back(polyline(arc, red));
  const double mid = 0.5 * std::numbers::pi + 0.5 * angle;
  labels.push_back({{static_cast<float>(1.3 * r * std::cos(mid)), static_cast<float>(1.3 * r * std::sin(mid)), static_cast<float>(zf)},
                    fmt::format("θ = {:g}°", angle / deg)});
  return out;
}

/// A 2-D profile (mm, T6) extruded from z0 to z1 as a closed surface: both faces (each T6 in four
/// triangles) and the walls along the boundary edges, `nodal` the vertex field of both faces.
viz::SurfaceMesh extruded_profile(const std::vector<Eigen::Vector2d>& xy, const std::vector<std::array<int, 6>>& elements,
                                  const std::vector<float>& nodal, float z0, float z1) {
  viz::SurfaceMesh s;
  const int n = static_cast<int>(xy.size());
  for (float z : {z0, z1})
    for (int i = 0; i < n; ++i)
      s.positions.push_back(
          {static_cast<float>(xy[static_cast<std::size_t>(i)].x()), static_cast<float>(xy[static_cast<std::size_t>(i)].y()), z});
  s.field.insert(s.field.end(), nodal.begin(), nodal.end());
  s.field.insert(s.field.end(), nodal.begin(), nodal.end());
  std::map<std::pair<int, int>, int> boundary;  // corner pair → mid node; interior edges cancel
  for (const auto& e : elements) {
    const int c[3] = {e[0], e[1], e[2]}, mid[3] = {e[3], e[4], e[5]};  // T6: corners, then mid-edges 0–1, 1–2, 2–0
    for (int side = 0; side < 2; ++side) {
      const int o = side * n;
      s.triangles.push_back({c[0] + o, mid[0] + o, mid[2] + o});
      s.triangles.push_back({mid[0] + o, c[1] + o, mid[1] + o});
      s.triangles.push_back({mid[2] + o, mid[1] + o, c[2] + o});
      s.triangles.push_back({mid[0] + o, mid[1] + o, mid[2] + o});
    }
    for (int k = 0; k < 3; ++k) {
      const auto key = std::minmax(c[k], c[(k + 1) % 3]);
      if (!boundary.erase(key)) boundary.emplace(key, mid[k]);
    }
  }
  for (const auto& [ends, mid] : boundary)
    for (const auto& [a, b] : {std::pair{ends.first, mid}, std::pair{mid, ends.second}}) {
      s.triangles.push_back({a, b, b + n});
      s.triangles.push_back({a, b + n, a + n});
      s.edges.push_back({a, b});
      s.edges.push_back({a + n, b + n});
    }
  return s;
}

namespace {

/// The object's circles in mm: centres (circle_centres' rows) and radii, each circle's that of
/// the first contact touching it.
std::pair<std::vector<Eigen::Vector2d>, std::vector<double>> circles_mm(const reduction::Mechanism& m, const Eigen::MatrixX2d& centres) {
  std::pair<std::vector<Eigen::Vector2d>, std::vector<double>> out;
  out.second.assign(static_cast<std::size_t>(centres.rows()), 0.0);
  for (const auto& c : m.contacts)
    if (auto& r = out.second[static_cast<std::size_t>(c.circle)]; r == 0.0) r = 1e3 * c.radius;
  for (Eigen::Index i = 0; i < centres.rows(); ++i) out.first.emplace_back(1e3 * centres(i, 0), 1e3 * centres(i, 1));
  return out;
}

}  // namespace

namespace {

/// A profile field's mirror image x → −x on its own (mirror-symmetric) mesh: each node takes its
/// image's displacement, x negated, and its strain.
void mirror_field(const mesh::TriMesh& profile, int id, Eigen::VectorXd& disp, std::vector<float>& strain) {
  const auto map = mesh::mirror_x_map(profile, {"fixed", "moving"});
  if (!map) throw std::invalid_argument("render gripper: hinge " + std::to_string(id) + " is not mirror-symmetric");
  Eigen::VectorXd mirrored(disp.size());
  std::vector<float> ms(strain.size());
  for (int nd = 0; nd < profile.node_count(); ++nd) {
    const int img = (*map)[static_cast<std::size_t>(nd)];
    mirrored(2 * nd) = -disp(2 * img);
    mirrored(2 * nd + 1) = disp(2 * img + 1);
    ms[static_cast<std::size_t>(nd)] = strain[static_cast<std::size_t>(img)];
  }
  disp = std::move(mirrored);
  strain = std::move(ms);
}

}  // namespace

Scene gripper_scene(const Study& st, const reduction::Mechanism& m, const blm::ParamVector& x, const reduction::Equilibrium& e,
                    const std::vector<HingeProfileField>* fields) {
  const auto phi = [&](int body) { return body == 0 ? 0.0 : e.q(3 * (body - 1) + 2); };
  const auto world = [&](int body, const Eigen::Vector2d& p) -> Eigen::Vector2d { return 1e3 * reduction::body_point(m, e.q, body, p); };
  double depth = 0.0;  // bodies as deep as the tallest hinge
  for (const auto& h : st.hinges) depth = std::max(depth, 1e3 * h.height);
  if (depth == 0.0) depth = 20.0;
  const float z0 = static_cast<float>(-0.5 * depth), z1 = static_cast<float>(0.5 * depth);
  Scene out;
  std::vector<viz::SurfaceMesh>& scene = out.meshes;
  // hinges: the 2-D FEM at |θ| (θ − its neutral angle: the PRBM's deflection), mirrored for θ < 0
  auto options = fem::HingeAnalysisOptions{};
  options.angle_intervals = 1;
  options.axial_loads = {};
  options.support_angles = {};
  const auto law = study::material_law(st.material);
  std::vector<double> reach(m.hinges.size(), 2.0);  // mm each side of a hinge point that its profile takes
  double peak = 0.0;
  for (std::size_t k = 0; k < m.hinges.size(); ++k) {
    const auto& h = m.hinges[k];
    const auto geometry = std::find_if(st.hinges.begin(), st.hinges.end(), [&](const auto& g) { return g.id == h.model.id; });
    const Eigen::Vector2d at = world(h.body_a, h.point);
    if (geometry == st.hinges.end()) {  // a spring hinge: a pin
      scene.push_back(box_mesh({-1.5, -1.5, z0 - 1.0}, {1.5, 1.5, z1 + 1.0}, Eigen::Matrix3d::Identity(), {at.x(), at.y(), 0.0},
                               {0.0f, 0.45f, 0.70f, 1.0f}));
      continue;
    }
    const double theta = reduction::hinge_state(m, e.q, static_cast<int>(k)).second - h.neutral;
    const auto profile = mesh::mesh_tfch_profile(*geometry, options.mesh);
    Eigen::VectorXd disp = Eigen::VectorXd::Zero(2 * profile.node_count());
    std::vector<float> strain(static_cast<std::size_t>(profile.node_count()), 0.0f);
    const auto given = fields ? std::find_if(fields->begin(), fields->end(), [&](const auto& f) { return f.hinge == static_cast<int>(k); })
                              : std::vector<HingeProfileField>::const_iterator{};
    if (fields && given != fields->end()) {
      if (given->displacement.size() != disp.size())
        throw std::invalid_argument("render gripper: hinge " + std::to_string(geometry->id) + ": its field is not on the profile mesh");
      disp = given->displacement;
      const auto averaged =
          nodal_average(profile.elements, profile.node_count(), [&](std::size_t el) { return 100.0 * given->strain[el]; });
      strain.assign(averaged.begin(), averaged.end());
      if (h.mirrored) mirror_field(profile, geometry->id, disp, strain);  // the design frame's field in the mechanism's
    } else if (std::abs(theta) > 1e-6) {
      options.max_angle = std::min(std::abs(theta), 1.5);
      const auto r = fem::analyse_hinge_2d(*geometry, law, st.material.youngs_modulus, st.material.poisson_ratio, options);
      if (!r.converged) throw NoConvergence("render gripper: hinge " + std::to_string(geometry->id) + ": " + r.message);
      disp = r.displacement_at_max;
      const auto averaged = nodal_average(profile.elements, profile.node_count(),
                                          [&](std::size_t el) { return 100.0 * r.states_at_max[el].max_principal_strain; });
      strain.assign(averaged.begin(), averaged.end());
      if (theta < 0.0) mirror_field(profile, geometry->id, disp, strain);  // the mirror image x → −x of the +|θ| state
    }
    // the hinge frame: y along the bisector, carried by the fixed side's body (body a)
    const double turn = h.bisector - 0.5 * std::numbers::pi + phi(h.body_a);
    const Eigen::Rotation2Dd R(turn);
    std::vector<Eigen::Vector2d> xy;
    double r_max = 0.0;
    for (int nd = 0; nd < profile.node_count(); ++nd) {
      const Eigen::Vector2d local(1e3 * (profile.nodes(nd, 0) + disp(2 * nd)), 1e3 * (profile.nodes(nd, 1) + disp(2 * nd + 1)));
      xy.push_back(at + R * local);
      r_max = std::max(r_max, local.norm());
    }
    reach[k] = r_max;
    for (float v : strain) peak = std::max(peak, static_cast<double>(v));
    const float hz = static_cast<float>(0.5e3 * geometry->height);
    scene.push_back(extruded_profile(xy, profile.elements, strain, -hz, hz));
  }
  // bodies: slabs between consecutive pins, stopping short of the hinge profiles
  struct Pin {
    Eigen::Vector2d at;
    double clearance;
  };
  std::vector<std::vector<Pin>> pins(m.bodies.size());
  for (std::size_t k = 0; k < m.hinges.size(); ++k) {
    const auto& h = m.hinges[k];
    for (int b : {h.body_a, h.body_b}) pins[static_cast<std::size_t>(b)].push_back({world(h.body_a, h.point), 0.75 * reach[k]});
  }
  for (const auto& c : m.contacts) pins[static_cast<std::size_t>(c.body)].push_back({world(c.body, c.point), 0.0});
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    if (static_cast<int>(b) == m.object) continue;
    const auto& ps = pins[b];
    for (std::size_t i = 0; i + 1 < ps.size(); ++i) {
      const Eigen::Vector2d d = ps[i + 1].at - ps[i].at;
      const double len = d.norm(), s0 = ps[i].clearance, s1 = len - ps[i + 1].clearance;
      if (s1 - s0 < 0.5) continue;
      const double ang = std::atan2(d.y(), d.x());
      Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
      R.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(ang).toRotationMatrix();
      const std::array<float, 4> colour =
          b == 0 ? std::array<float, 4>{0.50f, 0.50f, 0.53f, 1.0f} : std::array<float, 4>{0.78f, 0.78f, 0.80f, 1.0f};
      scene.push_back(box_mesh({s0, -2.0, z0}, {s1, 2.0, z1}, R, {ps[i].at.x(), ps[i].at.y(), 0.0}, colour));
    }
  }
  // the object's outline and the contact forces (3 mm per N) on the front face
  const auto centres = reduction::circle_centres(m, x, e.q);
  const float zf = z1 + 1.0f;
  const auto [c2, r2] = circles_mm(m, centres);
  for (const auto& run : union_outline(c2, r2)) {
    std::vector<Eigen::Vector3d> line;
    for (const auto& p : run) line.emplace_back(p.x(), p.y(), zf);
    scene.push_back(polyline(line, {0.0f, 0.62f, 0.45f, 1.0f}));
  }
  std::vector<viz::Schematic::Arrow> arrows;
  for (std::size_t i = 0; i < m.contacts.size(); ++i) {
    const auto& c = m.contacts[i];
    const double f = e.contact_forces(static_cast<Eigen::Index>(i));
    if (f <= 0.0) continue;
    const Eigen::Vector2d centre = c2[static_cast<std::size_t>(c.circle)], p = world(c.body, c.point);
    const Eigen::Vector2d n = (centre - p).normalized(), side(-n.y(), n.x()), tail = p - 3.0 * f * n;
    const Eigen::Vector2d h1 = p - 3.0 * n + 1.5 * side, h2 = p - 3.0 * n - 1.5 * side;
    scene.push_back(polyline({{tail.x(), tail.y(), zf}, {p.x(), p.y(), zf}}, {0.84f, 0.37f, 0.0f, 1.0f}));
    scene.push_back(polyline({{h1.x(), h1.y(), zf}, {p.x(), p.y(), zf}, {h2.x(), h2.y(), zf}}, {0.84f, 0.37f, 0.0f, 1.0f}));
    arrows.push_back({{tail.x(), tail.y()}, {p.x(), p.y()}, fmt::format("{:.2f} N", f)});
  }
  // each label beyond its arrow's tail, clear of the others (the two fingers' forces are alike)
  const auto at = viz::label_positions(arrows, 9.0);
  for (std::size_t i = 0; i < arrows.size(); ++i)
    out.labels.push_back({{static_cast<float>(at[i][0]), static_cast<float>(at[i][1]), zf}, arrows[i].label});
  out.field_peak = peak;
  return out;
}

std::vector<std::vector<Eigen::Vector2d>> union_outline(const std::vector<Eigen::Vector2d>& centres, const std::vector<double>& radii,
                                                        int samples) {
  std::vector<std::vector<Eigen::Vector2d>> runs;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    auto covered = [&](const Eigen::Vector2d& p) {
      for (std::size_t j = 0; j < centres.size(); ++j)
        if (j != i && (p - centres[j]).norm() < radii[j] * (1.0 - 1e-9)) return true;
      return false;
    };
    // start where the circle is covered (if anywhere), so that each run is whole
    int start = 0;
    for (int k = 0; k < samples; ++k) {
      const double t = 2.0 * std::numbers::pi * k / samples;
      if (covered(centres[i] + radii[i] * Eigen::Vector2d(std::cos(t), std::sin(t)))) {
        start = k;
        break;
      }
    }
    auto at = [&](double t) { return Eigen::Vector2d(centres[i] + radii[i] * Eigen::Vector2d(std::cos(t), std::sin(t))); };
    // where the boundary between two samples enters or leaves another circle, to 1e-6 of a step
    auto crossing = [&](double t0, double t1) {
      const bool c0 = covered(at(t0));
      for (int b = 0; b < 20; ++b) {
        const double tm = 0.5 * (t0 + t1);
        (covered(at(tm)) == c0 ? t0 : t1) = tm;
      }
      return at(0.5 * (t0 + t1));
    };
    std::vector<Eigen::Vector2d> run;
    const double step = 2.0 * std::numbers::pi / samples;
    for (int k = 0; k <= samples; ++k) {
      const double t = step * (start + k);
      if (covered(at(t))) {
        if (!run.empty()) run.push_back(crossing(t - step, t));  // the run ends on the other circle
        if (run.size() > 1) runs.push_back(run);
        run.clear();
      } else {
        if (run.empty() && k > 0) run.push_back(crossing(t - step, t));  // and starts there
        run.push_back(at(t));
      }
    }
    if (run.size() > 1) runs.push_back(run);  // (a circle no other covers: one closed run)
  }
  return runs;
}

viz::Schematic gripper_schematic(const reduction::Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u,
                                 const reduction::Equilibrium& e, const reduction::Equilibrium* unloaded) {
  viz::Schematic s;
  s.title = fmt::format("Gripper at f_a = {:g} N, f_e,y = {:g} N{}", u(2), u(1), unloaded ? " (grey: unloaded pose)" : "");
  s.window_min = {0.0, -150.0};  // the thesis gripper's frame, grown to hold a larger one
  s.window_max = {0.0, 10.0};
  auto mm = [](const Eigen::Vector2d& p) { return viz::Point2{1e3 * p.x(), 1e3 * p.y()}; };
  // pins of each body: its hinges' points and its contacts
  std::vector<std::vector<Eigen::Vector2d>> pins(m.bodies.size());
  for (const auto& h : m.hinges) {
    pins[static_cast<std::size_t>(h.body_a)].push_back(h.point);
    pins[static_cast<std::size_t>(h.body_b)].push_back(h.point);
  }
  for (const auto& c : m.contacts) pins[static_cast<std::size_t>(c.body)].push_back(c.point);
  auto pose = [&](const Eigen::VectorXd& q, viz::Schematic::Ink ink, bool dashed) {
    for (std::size_t b = 1; b < m.bodies.size(); ++b) {
      if (static_cast<int>(b) == m.object || pins[b].size() < 2) continue;
      viz::Schematic::Line line{{}, ink, dashed, dashed ? 1.0 : 1.5};
      for (const auto& p : pins[b]) line.points.push_back(mm(reduction::body_point(m, q, static_cast<int>(b), p)));
      s.lines.push_back(line);
    }
  };
  if (unloaded && unloaded->converged) pose(unloaded->q, viz::Schematic::Ink::grey, true);
  pose(e.q, viz::Schematic::Ink::blue, false);
  // the ground's surfaces (the palm, a thumb), 60 mm of each, hatched on their solid side
  for (const auto& c : m.contacts) {
    if (c.body != 0) continue;
    const Eigen::Vector2d p = 1e3 * c.point, t(-c.normal.y(), c.normal.x()), back = -c.normal.normalized();
    s.lines.push_back({{mm(c.point - 0.03 * t), mm(c.point + 0.03 * t)}, viz::Schematic::Ink::black, false, 2.0});
    for (double k = -27.0; k <= 27.0; k += 6.0) {
      const Eigen::Vector2d a = p + k * t, b = a + 4.0 * back - 3.0 * t;
      s.lines.push_back({{{a.x(), a.y()}, {b.x(), b.y()}}, viz::Schematic::Ink::black, false, 1.0});
    }
  }
  for (const auto& h : m.hinges) s.pins.push_back(mm(reduction::body_point(m, e.q, h.body_b, h.point)));
  const auto centres = reduction::circle_centres(m, x, e.q);
  const auto [c2, r2] = circles_mm(m, centres);
  for (const auto& run : union_outline(c2, r2)) {
    viz::Schematic::Line line{{}, viz::Schematic::Ink::green, false, 1.5};
    for (const auto& p : run) line.points.push_back({p.x(), p.y()});
    s.lines.push_back(line);
  }
  // contact forces: arrows ending at the contact point along the normal, 3 mm per N
  for (std::size_t i = 0; i < m.contacts.size(); ++i) {
    const auto& c = m.contacts[i];
    const double f = e.contact_forces(static_cast<Eigen::Index>(i));
    if (f <= 0.0) continue;
    const double phi = c.body == 0 ? 0.0 : e.q(3 * (c.body - 1) + 2);
    const Eigen::Vector2d n(std::cos(phi) * c.normal.x() - std::sin(phi) * c.normal.y(),
                            std::sin(phi) * c.normal.x() + std::cos(phi) * c.normal.y());
    const Eigen::Vector2d head = c2[static_cast<std::size_t>(c.circle)] - 1e3 * c.radius * n, tail = head - 3.0 * f * n;
    s.arrows.push_back({{tail.x(), tail.y()}, {head.x(), head.y()}, fmt::format("{:.2f} N", f)});
  }
  return s;
}

HingeScene hinge_scene(const Study& study, const mesh::HingeGeometry& hinge, double angle, HingeField field, bool edges, bool ghost) {
  const auto r = deformed_hinge(study, hinge, angle);
  if (!r.converged) throw NoConvergence(r.message);
  const auto m = mesh::mesh_tfch_solid(hinge, deformed_hinge_options(angle).mesh_3d);
  std::vector<double> nodal(static_cast<std::size_t>(m.node_count()), 0.0);
  if (field == HingeField::displacement) {
    for (int n = 0; n < m.node_count(); ++n) nodal[static_cast<std::size_t>(n)] = 1e3 * r.displacement_at_max.segment<3>(3 * n).norm();
  } else {
    nodal = nodal_average(m.elements, m.node_count(), [&](std::size_t e) {
      const auto& st = r.states_at_max[e];
      return field == HingeField::von_mises ? st.von_mises / 1e6 : 100.0 * st.max_principal_strain;
    });
  }
  Eigen::VectorXd u = r.displacement_at_max;
  if (angle < 0) u = -u;  // display only: the response is odd in the angle
  HingeScene out;
  out.elements = m.element_count();
  out.field_min = *std::min_element(nodal.begin(), nodal.end());
  out.scene.field_peak = *std::max_element(nodal.begin(), nodal.end());
  out.scene.meshes.push_back(boundary_surface(m, u, nodal, edges));
  for (auto& f : hinge_furniture(m, u, angle, out.scene.labels)) out.scene.meshes.push_back(std::move(f));
  if (ghost) {
    out.scene.meshes.push_back(boundary_surface(m, Eigen::VectorXd(), std::vector<double>(nodal.size(), 0.0), false));
    out.scene.meshes.back().field.clear();
    out.scene.meshes.back().colour = {0.55f, 0.55f, 0.58f, 0.28f};
  }
  return out;
}

}  // namespace flexgrip::study
