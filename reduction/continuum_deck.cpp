#include "reduction/continuum_deck.hpp"

#include "errors/errors.hpp"
#include "mesh/mesh_io.hpp"
#include "reduction/mechanism_elements.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace flexgrip::reduction {

namespace {

std::string num(double v) { return fmt::format("{:.15g}", v); }
/// ccx reads a bare integer in a *SPRING data line as a DOF number: reals carry an exponent
std::string real(double v) { return fmt::format("{:.12e}", v); }

Eigen::Vector2d rotate(double phi, const Eigen::Vector2d& v) { return Eigen::Rotation2Dd(phi) * v; }

/// A body's pose in q (zero for the ground).
struct Pose {
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  double phi = 0.0;
};
Pose pose_in(const Eigen::VectorXd& q, int body) {
  if (body == 0) return {};
  const int d = 3 * (body - 1);
  return {q.segment<2>(d), q(d + 2)};
}
/// The world position of a body's point whose reference position is p.
Eigen::Vector2d place(const Pose& b, const Eigen::Vector2d& origin, const Eigen::Vector2d& p) {
  return origin + b.u + rotate(b.phi, p - origin);
}
/// The reference position of the body point at world position w in pose b.
Eigen::Vector2d unplace(const Pose& b, const Eigen::Vector2d& origin, const Eigen::Vector2d& w) {
  return origin + rotate(-b.phi, w - b.u - origin);
}

/// Lines of at most 16 ids (ccx reads up to 16 entries a line).
std::string id_lines(const std::vector<int>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size(); ++i) s += std::to_string(ids[i]) + (i + 1 == ids.size() ? "\n" : i % 16 == 15 ? ",\n" : ", ");
  return s;
}

std::string set_name(const std::string& prefix, std::size_t i) { return prefix + std::to_string(i); }

}  // namespace

std::string to_ccx_deck(const ContinuumGripper<3>& g, const blm::ParamVector& x, const blm::InputVector& u,
                        const Eigen::VectorXd& anchor_state, const GripperDeckOptions& d) {
  const Mechanism& m = g.mechanism();
  const int nb = static_cast<int>(m.bodies.size());
  if (x.size() != m.param_count())
    throw InputError("x", std::to_string(x.size()) + " parameters", fmt::format("expected {}", m.param_count()));
  if (u.size() != m.input_count()) throw InputError("u", std::to_string(u.size()) + " inputs", fmt::format("expected {}", m.input_count()));
  if (anchor_state.size() != m.unknowns())
    throw InputError("anchor_state", std::to_string(anchor_state.size()) + " values", fmt::format("expected {}", m.unknowns()));
  if (!(d.youngs_modulus > 0.0) || !(d.poisson_ratio > -1.0 && d.poisson_ratio < 0.5))
    throw InputError("material", fmt::format("E = {:g} Pa, ν = {:g}", d.youngs_modulus, d.poisson_ratio),
                     "expected E > 0 and −1 < ν < 0.5");
  if (!(d.anchor_distance >= 0.1 && d.anchor_distance <= 1e4))
    throw InputError("anchor_distance", fmt::format("{:g} m", d.anchor_distance), "expected 0.1 … 10⁴ m");
  if (d.increments < 1 || d.increments > 1000) throw InputError("increments", std::to_string(d.increments), "expected 1..1000");
  if (m.friction != 0.0)
    throw InputError("gripper.friction", fmt::format("{:g}", m.friction), "expected 0: the CalculiX deck's contacts are frictionless");
  if (g.fem_hinges().size() != m.hinges.size())
    for (std::size_t i = 0; i < m.hinges.size(); ++i)
      if (std::find(g.fem_hinges().begin(), g.fem_hinges().end(), static_cast<int>(i)) == g.fem_hinges().end())
        throw InputError("mechanism.hinges[" + m.hinges[i].name + "]", "a spring model",
                         "expected a TFCH hinge: the CalculiX deck meshes every hinge");
  for (const Guide& gd : m.guides) {
    if (gd.body_a != 0 || gd.body_b == 0)
      throw InputError("mechanism.guides[" + gd.name + "]", "between two moving bodies", "expected a guide on the ground (body_a)");
    if (std::abs(gd.direction.x()) > 1e-12 && std::abs(gd.direction.y()) > 1e-12)
      throw InputError("mechanism.guides[" + gd.name + "].direction", fmt::format("({:g}, {:g})", gd.direction.x(), gd.direction.y()),
                       "expected x or y: the deck's guide springs act along the global axes");
  }

  if (!(m.object_support > 0.0) || !(m.object_rotation_support > 0.0))
    throw InputError("mechanism.object_support", fmt::format("{:g} N/m, {:g} N·m/rad", m.object_support, m.object_rotation_support),
                     "expected both > 0 in a CalculiX deck");
  for (const Guide& gd : m.guides)
    if (gd.stiffness_rotation > 0.0 && !(gd.stiffness_across > 0.0))
      throw InputError("mechanism.guides[" + gd.name + "].stiffness_across", "0",
                       "expected > 0 with a rotation stiffness: the deck's guide turns through a couple of its across springs");

  const Eigen::VectorXd qu = g.unloaded_state(Eigen::VectorXd::Zero(m.unknowns()));
  const auto origin = [&](int b) -> const Eigen::Vector2d& { return m.bodies[static_cast<std::size_t>(b)].origin; };
  // the object's reference point: the centre its circles turn about
  const Eigen::Vector2d pivot = m.reference_point ? Eigen::Vector2d(x(0), x(1)) : origin(m.object);
  const auto body_origin = [&](int b) { return b == m.object ? pivot : origin(b); };

  std::ostringstream o, nodes, elements, springs, loads;
  int next = 0, element = 0;
  const auto node = [&](const Eigen::Vector2d& p, double z) {
    nodes << ++next << ", " << num(p.x()) << ", " << num(p.y()) << ", " << num(z) << "\n";
    return next;
  };

  // the hinges: every node at the unloaded gripper, world coordinates
  struct Attached {
    int node, body;
  };
  std::vector<Attached> attached;  // nodes that move with a body
  int total_elements = 0;
  std::vector<std::string> hinge_sets;
  std::map<std::string, double> moduli;  // set → E
  for (std::size_t k = 0; k < g.fem_hinges().size(); ++k) {
    const Hinge& h = m.hinges[static_cast<std::size_t>(g.fem_hinges()[k])];
    const auto& fh = g.hinge(static_cast<int>(k));
    const mesh::TetMesh& mesh = fh.mesh();
    const Pose a = pose_in(qu, h.body_a);
    const Eigen::Vector2d pa = place(a, origin(h.body_a), h.point);
    const double beta = h.bisector + a.phi, sx = h.mirrored ? -1.0 : 1.0;
    const Eigen::Vector2d ex(std::sin(beta), -std::cos(beta)), ey(std::cos(beta), std::sin(beta));
    const int first = next + 1;
    for (int n = 0; n < mesh.node_count(); ++n) node(pa + ex * (sx * mesh.nodes(n, 0)) + ey * mesh.nodes(n, 1), mesh.nodes(n, 2));
    for (int n : mesh.node_sets.at("fixed")) attached.push_back({first + n, h.body_a});
    for (int n : mesh.node_sets.at("moving")) attached.push_back({first + n, h.body_b});
    const std::string set = set_name("HINGE", k + 1);
    hinge_sets.push_back(set);
    moduli[set] = d.youngs_modulus * fh.modulus_scale();
    elements << "** hinge " << k + 1 << ": \"" << h.name << "\", " << mesh.node_count() << " nodes from " << first << "\n";
    elements << "*ELEMENT, TYPE=C3D10, ELSET=" << set << "\n";
    // a mirror image turns a tetrahedron inside out: corners 1 and 2 (and their edges) swapped
    const std::array<int, 10> order =
        h.mirrored ? std::array<int, 10>{1, 0, 2, 3, 4, 6, 5, 8, 7, 9} : std::array<int, 10>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
    for (const auto& e : mesh.elements) {
      elements << ++element;
      for (int i : order) elements << ", " << first + e[static_cast<std::size_t>(i)];
      elements << "\n";
    }
    total_elements += mesh.element_count();
  }
  const int hinge_nodes = next;

  // every moving body a stiff truss tetrahedron A B C D (A at the body's origin, the plane ABC
  // `frame` below the hinges' mid-plane, held in it); a node on the body is tied to all four
  std::vector<std::array<int, 4>> frame(static_cast<std::size_t>(nb), {0, 0, 0, 0});
  const double f = d.frame_size;
  for (int b = 1; b < nb; ++b) {
    const Eigen::Vector2d at = place(pose_in(qu, b), body_origin(b), body_origin(b));
    frame[static_cast<std::size_t>(b)] = {node(at, -f), node(at + Eigen::Vector2d(f, 0.0), -f), node(at + Eigen::Vector2d(0.0, f), -f),
                                          node(at, f)};
  }
  const auto on_body = [&](const Eigen::Vector2d& p, double z, int body) {
    const int n = node(p, z);
    attached.push_back({n, body});
    return n;
  };

  // the contacts: a circle centre on the object, an anchor behind the surface on the body
  const Pose object = pose_in(qu, m.object), object_a = pose_in(anchor_state, m.object);
  const auto centre = [&](int circle, const Pose& p) {
    const Eigen::Vector2d xi = x.segment<2>((m.reference_point ? 2 : 0) + 2 * circle);
    return Eigen::Vector2d(pivot + p.u + rotate(p.phi, m.reference_point ? xi : Eigen::Vector2d(xi - pivot)));
  };
  std::map<int, int> circle_node;
  std::vector<int> contact_nodes;
  std::ostringstream contact_notes;
  for (std::size_t k = 0; k < m.contacts.size(); ++k) {
    const Contact& c = m.contacts[k];
    const Eigen::Vector2d c0 = centre(c.circle, object);
    if (!circle_node.count(c.circle)) circle_node[c.circle] = on_body(c0, 0.0, m.object);
    // the anchor: on the normal through the contact point of the anchor state, L behind the surface
    const Pose b = pose_in(anchor_state, c.body), bu = pose_in(qu, c.body);
    const Eigen::Vector2d ps = place(b, origin(c.body), c.point), n = rotate(b.phi, c.normal);
    const Eigen::Vector2d cen = centre(c.circle, object_a);
    const Eigen::Vector2d foot = cen - n.dot(cen - ps) * n;
    const Eigen::Vector2d anchor = place(bu, origin(c.body), unplace(b, origin(c.body), foot - d.anchor_distance * n));
    const int an = on_body(anchor, 0.0, c.body), cn = circle_node[c.circle];
    contact_nodes.push_back(cn);
    contact_nodes.push_back(an);
    // the spring's force (tension > 0) over its elongation e = l − l0: −k (L + r − l0 − e) while
    // the circle penetrates (e < e*), 0 once it is clear
    const double l0 = (c0 - anchor).norm(), e_star = d.anchor_distance + c.radius - l0, span = 1.0;
    const Eigen::Vector2d nu = rotate(bu.phi, c.normal);
    const auto& fr = frame[static_cast<std::size_t>(c.body)];
    contact_notes << "** contact " << k + 1 << ": \"" << c.name << "\" circle node " << cn << ", anchor node " << an << ", frame nodes "
                  << fr[0] << " " << fr[1] << ", normal " << num(nu.x()) << " " << num(nu.y()) << ", radius " << num(c.radius)
                  << ", stiffness " << num(c.stiffness) << ", distance " << num(d.anchor_distance) << "\n";
    const std::string set = set_name("CONTACT", k + 1);
    springs << "*ELEMENT, TYPE=SPRINGA, ELSET=" << set << "\n" << ++element << ", " << cn << ", " << an << "\n";
    springs << "*SPRING, ELSET=" << set << ", NONLINEAR\n\n"
            << real(-c.stiffness * span) << ", " << real(e_star - span) << "\n"
            << real(0.0) << ", " << real(e_star) << "\n"
            << real(0.0) << ", " << real(e_star + 100.0 * span) << "\n";
  }

  // grounded springs: guides and the object's supports; dead loads
  int spring_sets = 0;
  const auto grounded = [&](int at_node, int dof, double k) {
    if (k == 0.0) return;
    const std::string set = set_name("SPRING", static_cast<std::size_t>(++spring_sets));
    springs << "*ELEMENT, TYPE=SPRING1, ELSET=" << set << "\n" << ++element << ", " << at_node << "\n";
    springs << "*SPRING, ELSET=" << set << "\n" << dof << "\n" << real(k) << "\n";
  };
  const auto load = [&](int at_node, const Eigen::Vector2d& force) {
    for (int i = 0; i < 2; ++i)
      if (force(i) != 0.0) loads << at_node << ", " << i + 1 << ", " << real(force(i)) << "\n";
  };
  for (const Guide& gd : m.guides) {
    // along: a spring at the guide's point; across and in rotation: two springs at ± a = √(k_rot / k_across)
    // along the guide, each half the across stiffness (the couple's stiffness k_across a² = k_rot)
    const Pose b = pose_in(qu, gd.body_b);
    const Eigen::Vector2d along = gd.direction.normalized(), across(-along.y(), along.x());
    const bool vertical = std::abs(along.x()) <= 1e-12;
    const int dof_along = vertical ? 2 : 1, dof_across = vertical ? 1 : 2;
    springs << "** guide \"" << gd.name << "\"\n";
    if (gd.stiffness_along > 0.0) {
      const Eigen::Vector2d gp = place(b, origin(gd.body_b), gd.point);
      const int gn = on_body(gp, 0.0, gd.body_b);
      grounded(gn, dof_along, gd.stiffness_along);
      load(gn, -gd.stiffness_along * (along.dot(gp - gd.point) - gd.rest) * along);  // its stress at the unloaded pose
    }
    const double arm = gd.stiffness_rotation > 0.0 ? std::sqrt(gd.stiffness_rotation / gd.stiffness_across) : 0.0;
    for (const double side : arm > 0.0 ? std::vector<double>{1.0, -1.0} : std::vector<double>{0.0}) {
      const Eigen::Vector2d point = gd.point + side * arm * along, gp = place(b, origin(gd.body_b), point);
      const double k = arm > 0.0 ? 0.5 * gd.stiffness_across : gd.stiffness_across;
      const int gn = on_body(gp, 0.0, gd.body_b);
      grounded(gn, dof_across, k);
      load(gn, -k * across.dot(gp - point) * across);
    }
  }
  {
    // the object's supports at its reference point: x there; y half there and half as a couple
    // of springs at ± a along x, a = √(k_rot / (k/2)) (its rotation stiffness)
    const auto& fr = frame[static_cast<std::size_t>(m.object)];
    springs << "** the object's supports\n";
    grounded(fr[0], 1, m.object_support);
    grounded(fr[0], 2, 0.5 * m.object_support);
    const double arm = std::sqrt(m.object_rotation_support / (0.5 * m.object_support));
    for (const double side : {1.0, -1.0})
      grounded(on_body(pivot + Eigen::Vector2d(side * arm, 0.0), 0.0, m.object), 2, 0.25 * m.object_support);
  }
  // the inputs at the bodies' origins (frame node A): f_e on the object (its potential +f_e·w),
  // f_a on the slider, further actuators
  load(frame[static_cast<std::size_t>(m.object)][0], -u.head<2>());
  if (m.slider != 0) load(frame[static_cast<std::size_t>(m.slider)][0], u(actuator_input) * m.actuation);
  for (std::size_t k = 0; k < m.more_actuators.size(); ++k)
    if (m.more_actuators[k].body != 0)
      load(frame[static_cast<std::size_t>(m.more_actuators[k].body)][0],
           u(3 + static_cast<Eigen::Index>(k)) * m.more_actuators[k].direction);

  // the frames' edges and every attached node's ties
  std::vector<int> ground, frame_nodes, plane_nodes;
  std::ostringstream ties;
  for (int b = 1; b < nb; ++b) {
    const auto& fr = frame[static_cast<std::size_t>(b)];
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        ties << ++element << ", " << fr[static_cast<std::size_t>(i)] << ", " << fr[static_cast<std::size_t>(j)] << "\n";
    frame_nodes.insert(frame_nodes.end(), {fr[0], fr[1]});
    plane_nodes.insert(plane_nodes.end(), {fr[0], fr[1], fr[2]});
  }
  std::ostringstream links;
  for (const Attached& a : attached) {
    if (a.body == 0) {
      ground.push_back(a.node);
      continue;
    }
    for (int i = 0; i < 4; ++i)
      links << ++element << ", " << a.node << ", " << frame[static_cast<std::size_t>(a.body)][static_cast<std::size_t>(i)] << "\n";
  }
  for (int b = 1; b < nb; ++b)
    if (std::none_of(attached.begin(), attached.end(), [&](const Attached& a) { return a.body == b; }))
      throw InputError("mechanism.bodies[" + m.bodies[static_cast<std::size_t>(b)].name + "]", "no nodes",
                       "expected a body that a hinge, contact or guide holds");

  o << "*HEADING\n"
    << (d.title.empty() ? "flexgrip gripper" : d.title) << ": " << g.fem_hinges().size() << " hinges, " << hinge_nodes << " nodes, "
    << total_elements << " C3D10 elements, SI units (m, N, Pa)\n";
  o << "** the whole gripper as a continuum (flexgrip reduction::to_ccx_deck): each hinge's T10 mesh at the unloaded\n"
       "** gripper, each body a stiff truss frame, each contact a unilateral spring along the surface's normal\n";
  for (const auto& line : d.notes) o << "** " << line << "\n";
  o << contact_notes.str();
  o << "*NODE\n" << nodes.str() << elements.str();
  o << "*ELSET, ELSET=HINGES\n";
  for (std::size_t i = 0; i < hinge_sets.size(); ++i) o << hinge_sets[i] << (i + 1 == hinge_sets.size() ? "\n" : ", ");
  o << springs.str();
  o << "** the bodies: truss frames of stiffness " << real(d.frame_stiffness) << " N/m, each node on a body tied to its frame by four\n";
  o << "*ELEMENT, TYPE=SPRINGA, ELSET=FRAMES\n" << ties.str() << "*SPRING, ELSET=FRAMES\n\n" << real(d.frame_stiffness) << "\n";
  o << "*ELEMENT, TYPE=SPRINGA, ELSET=TIES\n" << links.str() << "*SPRING, ELSET=TIES\n\n" << real(d.frame_stiffness) << "\n";
  o << "*NSET, NSET=CONTACTNODES\n" << id_lines(contact_nodes);
  o << "*NSET, NSET=FRAMENODES\n" << id_lines(frame_nodes) << "*NSET, NSET=PLANENODES\n" << id_lines(plane_nodes);
  for (const auto& [set, e] : moduli) {
    o << "*MATERIAL, NAME=M" << set << "\n*ELASTIC\n" << num(e) << ", " << num(d.poisson_ratio) << "\n";
    o << "*SOLID SECTION, ELSET=" << set << ", MATERIAL=M" << set << "\n";
  }
  if (!ground.empty()) {
    std::sort(ground.begin(), ground.end());
    ground.erase(std::unique(ground.begin(), ground.end()), ground.end());
    o << "*NSET, NSET=GROUND\n" << id_lines(ground) << "*BOUNDARY\nGROUND, 1, 3\n";
  }
  o << "** the bodies stay in their plane\n*BOUNDARY\nPLANENODES, 3, 3\n";
  o << "** the actuator forces from the unloaded gripper, large rotations (St Venant–Kirchhoff)\n";
  o << "*STEP, NLGEOM, INC=10000\n*STATIC\n"
    << real(1.0 / d.increments) << ", 1.0, 1e-9, " << real(std::max(0.1, 1.0 / d.increments)) << "\n";
  o << "*CLOAD\n" << loads.str();
  o << "*NODE PRINT, NSET=CONTACTNODES\nU\n*NODE PRINT, NSET=FRAMENODES\nU\n*END STEP\n";
  return o.str();
}

DeckContacts read_ccx_contacts(const std::string& deck, const std::string& dat) {
  struct Note {
    int circle = 0, anchor = 0, frame_a = 0, frame_b = 0;
    Eigen::Vector2d normal;
    double radius = 0.0, stiffness = 0.0, distance = 0.0;
  };
  std::vector<Note> notes;
  for (std::size_t at = deck.find("** contact "); at != std::string::npos; at = deck.find("** contact ", at + 1)) {
    const std::string line = deck.substr(at, deck.find('\n', at) - at);
    Note n;
    const auto after = [&](const std::string& key) {
      const std::size_t p = line.find(key);
      if (p == std::string::npos) throw std::invalid_argument("read_ccx_contacts: a contact line without \"" + key + "\"");
      return std::istringstream(line.substr(p + key.size()));
    };
    after("circle node ") >> n.circle;
    after("anchor node ") >> n.anchor;
    after("frame nodes ") >> n.frame_a >> n.frame_b;
    after("normal ") >> n.normal.x() >> n.normal.y();
    after("radius ") >> n.radius;
    after("stiffness ") >> n.stiffness;
    after("distance ") >> n.distance;
    notes.push_back(n);
  }
  if (notes.empty()) throw std::invalid_argument("read_ccx_contacts: the deck has no contacts (not a gripper deck)");
  const auto nodes = mesh::deck_node_positions(deck);
  const auto position_of = [&](int id) {
    const auto& p = nodes.at(id);
    return Eigen::Vector2d(p[0], p[1]);
  };
  // the last block of each node set, at the step's end (time 1)
  const auto last_block = [&](const std::string& set) {
    const std::string head = "displacements (vx,vy,vz) for set " + set + " and time  ";
    const std::size_t at = dat.rfind(head);
    if (at == std::string::npos) throw std::invalid_argument("read_ccx_contacts: the .dat has no displacements of " + set);
    const double time = std::stod(dat.substr(at + head.size(), 14));
    if (std::abs(time - 1.0) > 1e-9)
      throw std::invalid_argument(fmt::format("read_ccx_contacts: ccx stopped at {:.4g} of the load (the .dat ends there)", time));
    std::map<int, Eigen::Vector3d> u;
    std::istringstream in(dat.substr(dat.find('\n', at) + 1));
    for (std::string line; std::getline(in, line);) {
      int id = 0;
      double a = 0.0, b = 0.0, c = 0.0;
      if (!(std::istringstream(line) >> id >> a >> b >> c)) {
        if (!u.empty()) break;
        continue;
      }
      u[id] = {a, b, c};
    }
    return u;
  };
  const auto moved = last_block("CONTACTNODES");
  const auto frames = last_block("FRAMENODES");
  // a body's rotation: of its frame's edge A→B (0: the ground)
  const auto turned = [&](const Note& n) {
    if (n.frame_a == 0) return 0.0;
    const Eigen::Vector2d r0 = position_of(n.frame_b) - position_of(n.frame_a);
    const Eigen::Vector2d r = r0 + frames.at(n.frame_b).head<2>() - frames.at(n.frame_a).head<2>();
    return std::atan2(r0.x() * r.y() - r0.y() * r.x(), r0.dot(r));
  };
  DeckContacts out;
  for (const Note& n : notes) {
    const Eigen::Vector2d c = position_of(n.circle) + moved.at(n.circle).head<2>();
    const Eigen::Vector2d p = position_of(n.anchor) + moved.at(n.anchor).head<2>();
    out.penetrations.push_back(n.distance + n.radius - (c - p).norm());
    out.forces.push_back(n.stiffness * std::max(0.0, out.penetrations.back()));
    const Eigen::Vector2d normal = rotate(turned(n), n.normal);
    const Eigen::Vector2d r = c - p;
    out.slides.push_back(std::abs(r.x() * normal.y() - r.y() * normal.x()));
  }
  return out;
}

}  // namespace flexgrip::reduction
