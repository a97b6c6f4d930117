#include "study/solves.hpp"

#include "errors/errors.hpp"
#include "fem/threads.hpp"
#include "mesh/hinge_geometry.hpp"
#include "reduction/pull_out.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace flexgrip::study {

namespace {
constexpr double deg = std::numbers::pi / 180.0;
}

LeafSolve solve_leaf(const Material& material, LawKind law, const fem::LeafSpring& leaf, const LeafLoad& load,
                     const fem::LeafSpringOptions& options, bool solid) {
  for (const auto& [name, v] : {std::pair{"length", leaf.length}, {"width", leaf.width}, {"thickness", leaf.thickness}})
    if (!(v > 0.0)) throw InputError(name, fmt::format("{:g} mm", v * 1e3), "must be > 0 mm");
  if (leaf.thickness >= 0.25 * leaf.length)
    throw InputError("thickness", fmt::format("{:g} mm", leaf.thickness * 1e3),
                     fmt::format("a leaf must be thinner than a quarter of its length ({:g} mm)", 0.25 * leaf.length * 1e3));
  LeafSolve s;
  const auto m = material_law(material, law);
  s.result = solid ? fem::solve_leaf_spring<3>(leaf, m, load.force, load.moment, options)
                   : fem::solve_leaf_spring<2>(leaf, m, load.force, load.moment, options);
  s.bending_stiffness = material.youngs_modulus * leaf.width * std::pow(leaf.thickness, 3) / 12.0;
  s.alpha = load.force.norm() * leaf.length * leaf.length / s.bending_stiffness;
  return s;
}

fem::HingeAnalysisOptions deformed_hinge_options(double angle) {
  fem::HingeAnalysisOptions o;
  o.max_angle = std::abs(angle);
  o.angle_intervals = std::max(1, static_cast<int>(std::ceil(std::abs(angle) / (4 * deg))));
  o.support_angles = {};
  return o;
}

fem::HingeResponse deformed_hinge(const Study& study, const mesh::HingeGeometry& hinge, double angle) {
  if (!(std::abs(angle) > 0.0 && std::abs(angle) < 80 * deg))
    throw InputError("angle", fmt::format("{:g} deg", angle / deg), "expected 0 < |θ| < 80 deg");
  const fem::BlasThreads blas(1);
  return fem::analyse_hinge<3>(hinge, material_law(study.material), study.material.youngs_modulus, study.material.poisson_ratio,
                               deformed_hinge_options(angle));
}

reduction::Equilibrium grasp_at(const Study& study, const reduction::Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u) {
  reduction::check_object(m, x);
  const auto nominal = reduction::solve_equilibrium(m, study.x_bar, study.u_nominal);
  return nominal.converged ? reduction::solve_equilibrium(m, x, u, &nominal, &study.x_bar, &study.u_nominal)
                           : reduction::solve_equilibrium(m, x, u);
}

reduction::Equilibrium closing_from_open(const Study& s, const reduction::Mechanism& m, const blm::ParamVector& x,
                                         const blm::InputVector& u) {
  reduction::Equilibrium open = unloaded_pose(s, m);
  if (!open.converged) return open;
  open.q.tail(3).setZero();  // the object where it was placed
  blm::InputVector u0 = u;
  u0(reduction::actuator_input) = 0.0;
  return reduction::solve_equilibrium(m, x, u, &open, &x, &u0);
}

reduction::Equilibrium unloaded_pose(const Study& study, const reduction::Mechanism& m) {
  reduction::Mechanism open = m;
  for (auto& c : open.contacts) c.radius = 1e-9;
  open.initial_state.resize(0);
  return reduction::solve_equilibrium(open, study.x_bar, blm::InputVector::Zero(study.u_nominal.size()));
}

double VerificationCase::error() const {
  if (bracket) {
    const auto [lo, hi] = *bracket;
    return value < lo ? lo / value - 1.0 : value > hi ? value / hi - 1.0 : 0.0;
  }
  return reference == 0.0 ? std::abs(value) : std::abs(value / reference - 1.0);
}

Verification verify_closed_forms() {
  Verification v;
  auto add = [&](std::string name, double value, double reference, double tolerance) {
    v.cases.push_back({std::move(name), value, reference, tolerance, std::nullopt});
  };
  auto solved = [&](const auto& r) {
    v.converged = v.converged && r.converged;
    return r;
  };
  const double E = 1.0e9;
  const Material unit{"E = 1 GPa, ν = 0.3", E, 0.3};
  const auto law = material_law(unit);
  const fem::LeafSpring leaf{0.1, 0.01, 0.001};
  const double EI = E * leaf.width * std::pow(leaf.thickness, 3) / 12.0;
  // Mattiasson (1981): α = PL²/EI, v/L, u/L (shortening), θ tip [rad]
  const double table[4][4] = {{1, 0.301721, 0.056433, 0.461352},
                              {2, 0.493457, 0.160642, 0.781750},
                              {5, 0.713792, 0.387628, 1.215368},
                              {10, 0.810609, 0.554996, 1.430286}};
  for (const auto& row : table) {
    const auto r = solved(fem::solve_leaf_spring(leaf, law, Eigen::Vector2d(0.0, row[0] * EI / (leaf.length * leaf.length)), 0.0));
    add(fmt::format("elastica α = {:g}: v/L", row[0]), r.tip_displacement.y() / leaf.length, row[1], 0.005);
    add(fmt::format("elastica α = {:g}: u/L", row[0]), -r.tip_displacement.x() / leaf.length, row[2], 0.005);
    add(fmt::format("elastica α = {:g}: θ [rad]", row[0]), r.tip_rotation, row[3], 0.005);
    fem::LeafSpringOptions o3;
    o3.mesh_3d = {25, 2, 2, 1.0};
    const fem::LeafSpring strip{0.1, 0.002, 0.001};
    const double EI3 = E * strip.width * std::pow(strip.thickness, 3) / 12.0;
    const auto s3 =
        solved(fem::solve_leaf_spring<3>(strip, law, Eigen::Vector2d(0.0, row[0] * EI3 / (strip.length * strip.length)), 0.0, o3));
    add(fmt::format("3-D strip α = {:g}: v/L", row[0]), s3.tip_displacement.y() / strip.length, row[1], 0.005);
    add(fmt::format("3-D strip α = {:g}: u/L", row[0]), -s3.tip_displacement.x() / strip.length, row[2], 0.005);
  }
  {
    fem::LeafSpringOptions o;
    o.mesh = {200, 2};
    const auto r = solved(fem::solve_leaf_spring(leaf, law, Eigen::Vector2d::Zero(), 2 * std::numbers::pi * EI / leaf.length, o));
    add("roll-up M = 2πEI/L: |tip − root|/L (absolute)", (Eigen::Vector3d(leaf.length, 0, 0) + r.tip_displacement).norm() / leaf.length,
        0.0, 0.01);
    add("roll-up M = 2πEI/L: θ/2π", r.tip_rotation / (2 * std::numbers::pi), 1.0, 0.01);
  }
  {
    const auto h = mesh::thesis_hinges()[0];
    fem::HingeAnalysisOptions o;
    o.max_angle = 1 * deg;
    o.angle_intervals = 1;
    o.axial_loads = {-0.5, 0.5};
    const Material pa{"PA2200", 1.42e9, 0.4};
    const auto pa_law = material_law(pa);
    const auto r = solved(fem::analyse_hinge_2d(h, pa_law, pa.youngs_modulus, pa.poisson_ratio, o));
    add("cross hinge 1, 2-D: K0 / ΣEI/L", r.small_angle_stiffness / r.formula_stiffness, 1.0, 0.01);
    const double slope = (r.axial[1].stiffness - r.axial[0].stiffness) / (r.axial[1].load - r.axial[0].load);
    add("cross hinge 1, 2-D: dK/dN_leaf / (−L/6)", slope * std::cos(std::numbers::pi / 4) / (-h.leaf_length / 6), 1.0, 0.05);
    o.angle_intervals = 0;
    o.axial_loads.clear();
    const auto r3 = solved(fem::analyse_hinge<3>(h, pa_law, pa.youngs_modulus, pa.poisson_ratio, o));
    // thesis-notes §4: between the plane-stress E h t³/(12L) and the plane-strain value over (1 − ν²)
    const double nu2 = pa.poisson_ratio * pa.poisson_ratio;
    v.cases.push_back({"cross hinge 1, 3-D: K0 / (E h t³/12L) within [1, 1/(1−ν²)]", r3.small_angle_stiffness / r3.formula_stiffness, 0.0,
                       0.0, std::pair{1.0, 1.0 / (1.0 - nu2)}});
  }
  return v;
}

int palm_contact(const reduction::Mechanism& m) {
  for (std::size_t i = 0; i < m.contacts.size(); ++i)
    if (m.contacts[i].name == "palm") return static_cast<int>(i);
  throw InputError("pullout: the gripper has no contact named \"palm\"; the pull-out is the force at which the palm lets go");
}

reduction::Equilibrium path_start(const Study& s, const reduction::Mechanism& m, double start, blm::InputVector& u0) {
  u0 = s.u_nominal;
  u0(reduction::actuator_input) = start;
  const reduction::Equilibrium e = grasp_at(s, frictionless(m), s.x_bar, u0);
  if (!e.converged)
    throw NoConvergence(fmt::format("pullout: no frictionless equilibrium at f_a = {:g} N to start from: {}", start, e.message));
  return e;
}

namespace {

double path_release(const Study& s, const reduction::Mechanism& m, double fa, double mu, const reduction::Equilibrium& start,
                    const blm::InputVector& u0, int palm, std::string* message) {
  blm::InputVector u = s.u_nominal;
  u(reduction::actuator_input) = fa;
  reduction::PathPullOutOptions o;
  o.palm = palm;
  const auto r = reduction::palm_release_along_path(frictionless(m), s.x_bar, u, std::vector<double>(m.contacts.size(), mu), start, u0, o);
  if (!r.converged && message) *message = r.message;
  return r.converged ? r.release : -1.0;
}

}  // namespace

PullOutCurve pull_out_curve(const Study& s, const reduction::Mechanism& m, const std::vector<double>& fas, double mu, double start) {
  PullOutCurve c;
  c.friction = mu;
  c.palm = palm_contact(m);
  for (const double fa : fas)
    if (!(fa >= s.actuator_min && fa <= s.actuator_max && fa > start))
      throw InputError("pullout: f_a", fmt::format("{:g} N", fa),
                       fmt::format("expected actuator forces above the path's start ({:g} N) within the study's range {:g}–{:g} N", start,
                                   s.actuator_min, s.actuator_max));
  blm::InputVector u0;
  const reduction::Equilibrium e0 = path_start(s, m, start, u0);
  for (const double fa : fas) {
    PullOutPoint p;
    p.actuator = fa;
    p.frictionless = path_release(s, m, fa, 0.0, e0, u0, c.palm, &p.message);
    if (mu > 0.0) {
      p.path = path_release(s, m, fa, mu, e0, u0, c.palm, &p.message);
      reduction::Mechanism sticky = m;
      sticky.friction = mu;
      blm::InputVector u = s.u_nominal;
      u(reduction::actuator_input) = fa;
      const reduction::Equilibrium es = reduction::solve_equilibrium(sticky, s.x_bar, u);
      p.spring = es.converged ? reduction::palm_release_force(sticky, s.x_bar, u, es) : -1.0;
    }
    c.points.push_back(p);
  }
  return c;
}

std::vector<double> path_pull_outs(const Study& s, const reduction::Mechanism& m, const std::vector<double>& fas, double mu, double start) {
  const int palm = palm_contact(m);
  blm::InputVector u0;
  const reduction::Equilibrium e0 = path_start(s, m, start, u0);
  std::vector<double> out;
  for (const double fa : fas) out.push_back(path_release(s, m, fa, mu, e0, u0, palm, nullptr));
  return out;
}

double fit_path_friction(const Study& s, const reduction::Mechanism& m, double fa, double gap, double start) {
  const int palm = palm_contact(m);
  blm::InputVector u0;
  const reduction::Equilibrium e0 = path_start(s, m, start, u0);
  const double base = path_release(s, m, fa, 0.0, e0, u0, palm, nullptr);
  if (base < 0.0) throw NoConvergence(fmt::format("pullout: no frictionless pull-out at f_a = {:g} N", fa));
  // the gap need not grow with μ all the way (a high μ can hold the object off the palm while the
  // gripper closes): the first μ of a rising scan that reaches it brackets it from above
  double lo = 0.0, hi = -1.0, best = 0.0, best_mu = 0.0;
  for (const double mu : {0.02, 0.05, 0.1, 0.2, 0.4, 0.8, 1.6}) {
    const double r = path_release(s, m, fa, mu, e0, u0, palm, nullptr);
    if (r >= 0.0 && r - base > best) best = r - base, best_mu = mu;
    if (r >= 0.0 && r - base >= gap) {
      hi = mu;
      break;
    }
    lo = mu;
  }
  if (hi < 0.0)
    throw InputError(
        "gap", fmt::format("{:g} N at {:g} N", gap, fa),
        fmt::format("no μ up to 1.6 adds it to the frictionless {:.2f} N (the most: {:+.2f} N at μ = {:g})", base, best, best_mu));
  for (int k = 0; k < 40 && hi - lo > 1e-4; ++k) {
    const double mid = 0.5 * (lo + hi);
    const double r = path_release(s, m, fa, mid, e0, u0, palm, nullptr);
    (r >= 0.0 && r - base < gap ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace flexgrip::study
