#include "reduction/thesis_gripper.hpp"
#include "errors/errors.hpp"

#include "mesh/hinge_geometry.hpp"
#include "reduction/table_hinge_model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace flexgrip::reduction {

namespace {
double angle_of(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }
Eigen::Vector2d mirror(const Eigen::Vector2d& p) { return {-p.x(), p.y()}; }
/// The bisector of a hinge whose y axis points along world direction v, mirrored.
double mirror_angle(double a) { return std::numbers::pi - a; }
}  // namespace

std::vector<int> thesis_joint_hinges() { return {1, 2, 3, 4, 5, 6, 7}; }

std::vector<HingeModel> thesis_table_hinge_models(double E) {
  std::vector<HingeModel> out;
  const auto table = thesis_table_vi_models();
  const auto geometry = mesh::thesis_hinges();
  for (std::size_t i = 0; i < table.size(); ++i) {
    const auto& h = geometry[i];
    const double k = E * h.height * h.thickness / (2.0 * h.leaf_length);
    out.push_back(hinge_model_from_table(table[i].id, table[i].stiffness, Eigen::Matrix2d::Identity() * k));
  }
  return out;
}

namespace {

/// The equilibrium of the mechanism `at(1)` for (x, u): from `start` when given and Newton
/// converges there; else from the reference pose; else along λ = 0 → 1 through the mechanisms
/// `at(λ)` (a homotopy from a stress-free gripper, `at(0)`, whose equilibrium the reference pose
/// is near), each step from the last. A long opening stroke prestresses the hinges so much that
/// Newton from the reference pose leaves the model's range.
template <class At>
Equilibrium solve_homotopy(const At& at, const blm::ParamVector& x, const blm::InputVector& u, const Eigen::VectorXd* start) {
  SolveOptions direct;
  direct.max_load_steps = 0;  // Newton only: a failure moves on to the next way at once
  const Mechanism target = at(1.0);
  auto from = [&](const Mechanism& m, const Eigen::VectorXd& q) {
    Equilibrium s;
    s.q = q;
    s.converged = true;
    return solve_equilibrium(m, x, u, &s, nullptr, nullptr, direct);
  };
  if (start && start->size() == target.unknowns())
    if (Equilibrium e = from(target, *start); e.converged) return e;
  Equilibrium cold = solve_equilibrium(target, x, u);
  if (cold.converged) return cold;
  Equilibrium e = solve_equilibrium(at(0.0), x, u);
  if (!e.converged) return cold;
  double lambda = 0.0, step = 0.25;
  for (int steps = 0; lambda < 1.0 && steps < 200; ++steps) {
    const double next = std::min(1.0, lambda + step);
    Equilibrium trial = from(at(next), e.q);
    if (trial.converged) {
      e = std::move(trial);
      lambda = next;
      step = std::min(0.5, 1.5 * step);
    } else if ((step *= 0.5) < 1e-4) {
      break;
    }
  }
  if (lambda < 1.0) {
    cold.message += fmt::format("; a homotopy from the stress-free gripper reached λ = {:.3f}", lambda);
    return cold;
  }
  return e;
}

/// The mechanism with its hinges' prestress (neutral angles and offsets) scaled by λ.
Mechanism prestressed(const Mechanism& m, double lambda) {
  Mechanism out = m;
  for (auto& h : out.hinges) {
    h.neutral *= lambda;
    h.neutral_offset *= lambda;
  }
  out.initial_state.resize(0);
  return out;
}

}  // namespace

Mechanism thesis_gripper(const std::vector<HingeModel>& models, const GripperGeometry& g, GripperStates* states) {
  if (models.size() != 7)
    throw flexgrip::InputError("thesis gripper: expected 7 hinge models (Table VI), got " + std::to_string(models.size()));
  Mechanism m;
  m.object_support = g.object_support;
  m.object_rotation_support = g.object_rotation_support;
  // nominal object (thesis Appendix C), m
  const Eigen::Vector2d centre(0.0, -0.102);
  const Eigen::Vector2d c1 = centre + Eigen::Vector2d(-0.0048, 0.0015);
  const Eigen::Vector2d c2 = centre + Eigen::Vector2d(-0.0029, -0.0040);
  const Eigen::Vector2d c5 = centre + Eigen::Vector2d(0.0, 0.0050);
  const double r = g.contact_radius;

  // left finger in the nominal grasp (the reference pose), y up, origin at the actuation point
  const LinkageChoices& l = g.linkage;
  const double a1 = l.proximal_contact_angle, a2 = l.distal_contact_angle;
  const Eigen::Vector2d n1(std::cos(a1), -std::sin(a1));  // proximal surface normal, toward the object
  const Eigen::Vector2d t1(std::sin(a1), std::cos(a1));   // along the proximal, upward
  const Eigen::Vector2d p1 = c1 - r * n1;
  const Eigen::Vector2d O = p1 + l.pivot_above_contact * t1 - l.surface_offset * n1;  // base pivot
  const Eigen::Vector2d K = O - g.proximal_length * t1;                               // distal joint
  const Eigen::Vector2d n2(std::cos(a2), std::sin(a2));
  const Eigen::Vector2d p2 = c2 - r * n2;
  const Eigen::Vector2d C = O + Eigen::Vector2d(-g.crank_link_arm, 0.0);  // crank pin of the link
  const Eigen::Vector2d S = C + Eigen::Vector2d(0.0, g.actuation_link);   // slider pin
  const Eigen::Vector2d out(-std::cos(a1), std::sin(a1));                 // ⟂ proximal, outward
  const Eigen::Vector2d Q = O + g.crank_coupler_arm * out;                // crank pin of the coupler
  const Eigen::Vector2d T = K + l.distal_lever * out;                     // distal pin of the coupler

  m.bodies.push_back({"ground", Eigen::Vector2d::Zero()});
  m.bodies.push_back({"slider", Eigen::Vector2d::Zero()});
  m.slider = 1;
  struct Side {
    int proximal, distal, crank, link, coupler;
  };
  auto add_finger = [&](bool left) -> Side {
    auto P = [&](const Eigen::Vector2d& p) { return left ? p : mirror(p); };
    const std::string s = left ? "left " : "right ";
    Side side{};
    side.proximal = static_cast<int>(m.bodies.size());
    m.bodies.push_back({s + "proximal", P(0.5 * (O + K))});
    side.distal = static_cast<int>(m.bodies.size());
    m.bodies.push_back({s + "distal", P(K)});
    side.crank = static_cast<int>(m.bodies.size());
    m.bodies.push_back({s + "crank", P(O)});
    side.link = static_cast<int>(m.bodies.size());
    m.bodies.push_back({s + "actuation link", P(0.5 * (S + C))});
    side.coupler = static_cast<int>(m.bodies.size());
    m.bodies.push_back({s + "coupler", P(0.5 * (Q + T))});
    auto hinge = [&](const std::string& name, int a, int b, const Eigen::Vector2d& at, const Eigen::Vector2d& axis, int table_id) {
      Hinge h;
      h.name = s + name;
      h.body_a = a;
      h.body_b = b;
      h.point = P(at);
      h.bisector = left ? angle_of(axis) : mirror_angle(angle_of(axis));
      h.model = left ? models[static_cast<std::size_t>(table_id - 1)] : mirrored(models[static_cast<std::size_t>(table_id - 1)]);
      h.mirrored = !left;
      m.hinges.push_back(h);
    };
    const auto ids = thesis_joint_hinges();
    hinge("base–proximal", 0, side.proximal, O, K - O, ids[0]);
    hinge("proximal–distal", side.proximal, side.distal, K, K - O, ids[1]);
    hinge("base–crank", 0, side.crank, O, C - O, ids[2]);
    hinge("slider–link", 1, side.link, S, C - S, ids[3]);
    hinge("link–crank", side.link, side.crank, C, C - S, ids[4]);
    hinge("crank–coupler", side.crank, side.coupler, Q, T - Q, ids[5]);
    hinge("coupler–distal", side.coupler, side.distal, T, T - Q, ids[6]);
    return side;
  };
  const Side left = add_finger(true);
  const int left_hinges = 0;
  const Side right = add_finger(false);
  const int right_hinges = 7;
  m.object = static_cast<int>(m.bodies.size());
  m.bodies.push_back({"object", centre});

  Guide guide;
  guide.name = "slider guide";
  guide.body_a = 0;
  guide.body_b = 1;
  guide.direction = Eigen::Vector2d::UnitY();
  m.guides.push_back(guide);

  auto contact = [&](const std::string& name, int body, const Eigen::Vector2d& point, const Eigen::Vector2d& normal, int circle) {
    Contact c;
    c.name = name;
    c.body = body;
    c.point = point;
    c.normal = normal;
    c.circle = circle;
    c.radius = r;
    c.stiffness = g.contact_stiffness;
    m.contacts.push_back(c);
  };
  contact("left proximal", left.proximal, p1, n1, 0);
  contact("left distal", left.distal, p2, n2, 1);
  contact("right proximal", right.proximal, mirror(p1), Eigen::Vector2d(-n1.x(), n1.y()), 2);
  contact("right distal", right.distal, mirror(p2), Eigen::Vector2d(-n2.x(), n2.y()), 3);
  contact("palm", 0, c5 + Eigen::Vector2d(0.0, r - l.palm_offset), -Eigen::Vector2d::UnitY(), 4);

  // the ten sensors of thesis Fig. 2, in its order (their numbers are their rows of J_z)
  auto link_sensor = [&](const std::string& name, int hinge, int body, const Eigen::Vector2d& other) {
    Sensor s;
    s.name = name;
    s.kind = SensorKind::link_force;
    s.index = hinge;
    s.link_body = body;
    s.other_end = other;
    m.sensors.push_back(s);
  };
  auto angle_sensor = [&](const std::string& name, int hinge) {
    Sensor s;
    s.name = name;
    s.kind = SensorKind::hinge_angle;
    s.index = hinge;
    m.sensors.push_back(s);
  };
  Sensor slider;
  slider.name = "slider position";
  slider.kind = SensorKind::slider_position;
  slider.index = 1;
  slider.direction = Eigen::Vector2d::UnitY();
  m.sensors.push_back(slider);
  link_sensor("left actuation link", left_hinges + 4, left.link, S);
  link_sensor("right actuation link", right_hinges + 4, right.link, mirror(S));
  angle_sensor("left base", left_hinges + 2);
  angle_sensor("left distal joint", left_hinges + 1);
  angle_sensor("right base", right_hinges + 2);
  angle_sensor("right distal joint", right_hinges + 1);
  link_sensor("left coupler", left_hinges + 6, left.coupler, Q);
  link_sensor("right coupler", right_hinges + 6, right.coupler, mirror(Q));
  Sensor palm;
  palm.name = "palm force";
  palm.kind = SensorKind::contact_force;
  palm.index = 4;
  m.sensors.push_back(palm);
  m.validate();

  // The unloaded gripper is open: push the slider back up the stroke with no object and take
  // the hinge angles there as their neutral angles (a kinematically consistent prestress).
  Mechanism open = m;
  for (auto& c : open.contacts) c.radius = 1e-9;
  open.guides[0].stiffness_along = 1e6;
  open.guides[0].rest = l.opening_stroke;
  const blm::ParamVector x = [&] {
    blm::ParamVector v(12);
    v << centre.x(), centre.y(), -0.0048, 0.0015, -0.0029, -0.0040, 0.0048, 0.0015, 0.0029, -0.0040, 0.0, 0.0050;
    return v;
  }();
  // the stroke imposed step by step when at once is too far
  const auto opened = [&](double lambda) {
    Mechanism o = open;
    o.guides[0].rest = lambda * l.opening_stroke;
    return o;
  };
  const Equilibrium e = solve_homotopy(opened, x, blm::InputVector::Zero(3), states ? &states->open : nullptr);
  if (!e.converged) throw flexgrip::NoConvergence("thesis gripper: the unloaded pose was not found: " + e.message);
  for (std::size_t i = 0; i < m.hinges.size(); ++i) {
    const auto [d, theta] = hinge_state(open, e.q, static_cast<int>(i));
    m.hinges[i].neutral = theta;
    m.hinges[i].neutral_offset = d;
  }
  m.sensors[0].offset = -e.q(1);
  // later solves start from the nominal grasp instead of the prestressed reference pose
  const blm::InputVector u_bar = Eigen::Vector3d(0.0, 0.0, 20.0);
  const Equilibrium grasp =
      solve_homotopy([&](double lambda) { return prestressed(m, lambda); }, x, u_bar, states ? &states->grasp : nullptr);
  if (grasp.converged) m.initial_state = grasp.q;
  if (states) {
    states->open = e.q;
    if (grasp.converged) states->grasp = grasp.q;
  }
  return m;
}

}  // namespace flexgrip::reduction
