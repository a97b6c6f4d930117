#include "blm/control_law.hpp"

#include "blm/input_error.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace flexgrip::blm {

std::string to_string(Direction d) { return d == Direction::x ? "x" : "y"; }

double angle_of(Direction d) { return d == Direction::x ? 0.0 : 1.5707963267948966; }

double ControlOptions::upper_bound(int i) const { return upper_bounds.empty() ? force_bound : upper_bounds[static_cast<std::size_t>(i)]; }

double ControlOptions::lower_bound(int i) const { return lower_bounds.empty() ? 0.0 : lower_bounds[static_cast<std::size_t>(i)]; }

std::string to_string(const Constraint& c) {
  return "f" + std::to_string(c.contact) + (c.side == ConstraintSide::lower ? " lower" : " upper");
}

std::string to_string(ControlStatus s) {
  switch (s) {
    case ControlStatus::feasible:
      return "feasible";
    case ControlStatus::infeasible:
      return "infeasible";
    case ControlStatus::unbounded:
      return "unbounded";
  }
  return "?";
}

namespace {

constexpr int max_bisection = 200;

struct ValueSlope {
  double value;
  double slope;
};

/// Maximises a concave function on [lo, hi] by bisection on the sign of the slope of its
/// active piece. Converges to a stationary point or a kink; returns the argument.
template <class F>
double maximize_concave(double lo, double hi, const F& f, int& iterations) {
  for (int k = 0; k < max_bisection; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    ++iterations;
    if (f(mid).slope > 0.0)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

/// Root of a function with f(inside) ≥ 0 > f(outside), by bisection; returns the last point
/// with f ≥ 0.
template <class F>
double boundary(double inside, double outside, const F& f, int& iterations) {
  for (int k = 0; k < max_bisection; ++k) {
    const double mid = 0.5 * (inside + outside);
    if (mid == inside || mid == outside) break;
    ++iterations;
    if (f(mid).value >= 0.0)
      inside = mid;
    else
      outside = mid;
  }
  return inside;
}

}  // namespace

Eigen::Vector2d pull_out_direction(double angle) {
  constexpr double quarter = 1.5707963267948966;
  const double turns = angle / quarter;
  if (std::abs(turns) < 1e6 && turns == std::round(turns)) {
    const long q = ((static_cast<long>(std::round(turns)) % 4) + 4) % 4;
    const double c[4] = {1.0, 0.0, -1.0, 0.0};
    return {c[q], c[(q + 3) % 4]};
  }
  return {std::cos(angle), std::sin(angle)};
}

void check_estimate(const ParamVector& x_hat, const ParamMatrix& P) {
  for (Eigen::Index i = 0; i < x_hat.size(); ++i)
    if (!std::isfinite(x_hat(i))) throw InputError("estimate[" + std::to_string(i) + "]", number(x_hat(i)) + " m", "must be finite");
  if (!P.allFinite()) throw InputError("covariance", "a matrix with NaN or infinite entries", "expected finite variances, m^2");
  const double scale = P.cwiseAbs().maxCoeff();
  if (!((P - P.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale))
    throw InputError("covariance", "a matrix that is not symmetric", "a covariance is symmetric");
  // positive semi-definite to round-off: a negative variance is no uncertainty at all
  const double least = P.rows() > 0 ? Eigen::SelfAdjointEigenSolver<ParamMatrix>(P, Eigen::EigenvaluesOnly).eigenvalues()(0) : 0.0;
  if (!(least >= -1e-9 * scale))
    throw InputError("covariance", "a matrix with the eigenvalue " + number(least) + " m^2",
                     "a covariance is positive semi-definite (no negative variance)");
}

ControlProblem::ControlProblem(const BlmModel& model, const ParamVector& x_hat, const ParamMatrix& P, Direction direction,
                               const ControlOptions& options)
    : ControlProblem(model, x_hat, P, angle_of(direction), options) {}

ControlProblem::ControlProblem(const BlmModel& model, const ParamVector& x_hat, const ParamMatrix& P, double angle,
                               const ControlOptions& options)
    : direction_(angle == 0.0 ? Direction::x : Direction::y), angle_(angle), options_(options), fa_bar_(model.actuator_bar()) {
  if (!(options.z_score >= 0.0) || !std::isfinite(options.z_score))
    throw InputError("confidence.z_score", number(options.z_score), "must be finite and >= 0");
  if (!(options.force_bound > 0.0) || !std::isfinite(options.force_bound))
    throw InputError("object.force_bound", number(options.force_bound) + " N", "must be finite and > 0 N");
  if (!(options.actuator_min >= 0.0) || !(options.actuator_max > options.actuator_min) || !std::isfinite(options.actuator_max))
    throw InputError("inputs.actuator_range", "[" + number(options.actuator_min) + ", " + number(options.actuator_max) + "] N",
                     "expected 0 <= min < max, finite");
  if (!std::isfinite(angle)) throw InputError("pull_out angle", number(angle), "must be finite");
  const int nc = model.contact_count();
  const auto count_ok = [nc](const std::vector<double>& b) { return b.empty() || static_cast<int>(b.size()) == nc; };
  if (!count_ok(options.upper_bounds))
    throw InputError("upper_bounds", std::to_string(options.upper_bounds.size()) + " values",
                     "expected one per contact (" + std::to_string(nc) + ") or none");
  if (!count_ok(options.lower_bounds))
    throw InputError("lower_bounds", std::to_string(options.lower_bounds.size()) + " values",
                     "expected one per contact (" + std::to_string(nc) + ") or none");
  if (x_hat.size() != model.param_count() || P.rows() != model.param_count() || P.cols() != model.param_count())
    throw InputError("estimate", std::to_string(x_hat.size()) + " parameters",
                     "expected " + std::to_string(model.param_count()) + " with a square covariance of that size");
  check_estimate(x_hat, P);
  const ParamVector dx = x_hat - model.x_bar;
  const Eigen::Vector2d e = pull_out_direction(angle);
  const int act = model.actuator;
  piece_.resize(static_cast<std::size_t>(nc));
  for (int i = 0; i < nc; ++i) {
    Piece& p = piece_[static_cast<std::size_t>(i)];
    const auto J = model.J_f.row(i);
    const auto H = model.H_f.row(i);
    p.alpha = model.f_bar(i) + J.dot(dx);
    p.beta = H.dot(dx) + model.L_f(i, act);
    p.A = J * P * J.transpose();
    p.B = J * P * H.transpose();
    p.C = H * P * H.transpose();
    // exact for the named axes: 0·L_f(i, other) would still add a signed zero only
    p.load = e.x() == 0.0   ? e.y() * model.L_f(i, 1)
             : e.y() == 0.0 ? e.x() * model.L_f(i, 0)
                            : e.x() * model.L_f(i, 0) + e.y() * model.L_f(i, 1);
    p.lower = options.lower_bound(i);
    p.upper = options.upper_bound(i);
    const std::string which = "contact " + model.contact_name(i);
    if (!std::isfinite(p.lower) || !std::isfinite(p.upper) || !(p.upper > 0.0) || !(p.lower >= 0.0) || !(p.lower < p.upper))
      throw InputError(which + " bounds", "[" + number(p.lower) + ", " + number(p.upper) + "] N",
                       "expected finite 0 <= minimum force < crush force");
  }
}

double ControlProblem::sigma(int i, double fa) const {
  const Piece& p = piece_[static_cast<std::size_t>(i)];
  const double d = fa - fa_bar_;
  return std::sqrt(std::max(0.0, p.A + 2.0 * p.B * d + p.C * d * d));
}

void ControlProblem::constraint(int j, double fa, double& c, double& dc, double& b) const {
  const int i = j / 2;
  const bool lower = (j % 2) == 0;
  const Piece& p = piece_[static_cast<std::size_t>(i)];
  const double d = fa - fa_bar_;
  const double s = sigma(i, fa);
  const double ds = s > 0.0 ? (p.B + p.C * d) / s : 0.0;
  const double f = p.alpha + p.beta * d;
  const double z = options_.z_score;
  if (lower) {
    c = f - z * s - p.lower;
    dc = p.beta - z * ds;
    b = p.load;
  } else {
    c = p.upper - f - z * s;
    dc = -p.beta - z * ds;
    b = -p.load;
  }
}

double ControlProblem::margin(int j, double fa, double fe) const {
  double c, dc, b;
  constraint(j, fa, c, dc, b);
  return c + b * fe;
}

double ControlProblem::worst_margin(double fa, double fe) const {
  double w = std::numeric_limits<double>::infinity();
  for (int j = 0; j < constraint_count(); ++j) w = std::min(w, margin(j, fa, fe));
  return w;
}

namespace {
constexpr double load_tolerance = 1e-12;  // |b| below this: the constraint ignores f_e
}

double ControlProblem::max_external_force(double fa) const {
  double rest = std::numeric_limits<double>::infinity();
  double fe = std::numeric_limits<double>::infinity();
  for (int j = 0; j < constraint_count(); ++j) {
    double c, dc, b;
    constraint(j, fa, c, dc, b);
    rest = std::min(rest, c);
    if (b < -load_tolerance) fe = std::min(fe, c / -b);
  }
  return rest < 0.0 ? rest : fe;
}

ControlResult ControlProblem::solve() const {
  ControlResult r;
  r.direction = direction_;
  r.angle = angle_;
  const double lo = options_.actuator_min;
  const double hi = options_.actuator_max;

  // g(f_a) = min_j c_j(f_a): f_e = 0 is admissible where g ≥ 0.
  auto rest_margin = [this](double fa) {
    ValueSlope best{std::numeric_limits<double>::infinity(), 0.0};
    for (int j = 0; j < constraint_count(); ++j) {
      double c, dc, b;
      constraint(j, fa, c, dc, b);
      if (c < best.value) best = {c, dc};
    }
    return best;
  };
  const double fa_rest = maximize_concave(lo, hi, rest_margin, r.iterations);
  const double g_best = rest_margin(fa_rest).value;

  auto fill_state = [this, &r](double fa, double fe) {
    r.actuator_force = fa;
    r.external_force = fe;
    const double d = fa - fa_bar_;
    const auto nc = static_cast<Eigen::Index>(piece_.size());
    r.forces.resize(nc);
    r.sigma.resize(nc);
    for (Eigen::Index i = 0; i < nc; ++i) {
      const Piece& p = piece_[static_cast<std::size_t>(i)];
      r.forces(i) = p.alpha + p.beta * d + p.load * fe;
      r.sigma(i) = sigma(static_cast<int>(i), fa);
    }
  };

  if (g_best < 0.0) {
    r.status = ControlStatus::infeasible;
    r.min_violation = -g_best;
    fill_state(fa_rest, 0.0);
    double largest = options_.force_bound;
    for (const Piece& p : piece_) largest = std::max(largest, p.upper);
    const double tol = 1e-9 * (1.0 + largest);
    for (int j = 0; j < constraint_count(); ++j)
      if (margin(j, fa_rest, 0.0) <= g_best + tol)
        r.active.push_back({j / 2 + 1, j % 2 == 0 ? ConstraintSide::lower : ConstraintSide::upper});
    return r;
  }

  const double left = rest_margin(lo).value >= 0.0 ? lo : boundary(fa_rest, lo, rest_margin, r.iterations);
  const double right = rest_margin(hi).value >= 0.0 ? hi : boundary(fa_rest, hi, rest_margin, r.iterations);

  // h(f_a) = min over constraints that f_e loads of c_j/|b_j|.
  bool limited = false;
  auto fe_limit = [this, &limited](double fa) {
    ValueSlope best{std::numeric_limits<double>::infinity(), 0.0};
    for (int j = 0; j < constraint_count(); ++j) {
      double c, dc, b;
      constraint(j, fa, c, dc, b);
      if (b < -load_tolerance) {
        limited = true;
        const double v = c / -b;
        if (v < best.value) best = {v, dc / -b};
      }
    }
    return best;
  };
  (void)fe_limit(left);
  if (!limited) {
    r.status = ControlStatus::unbounded;
    fill_state(fa_rest, std::numeric_limits<double>::infinity());
    r.external_force = 0.0;
    return r;
  }
  const double fa_opt = maximize_concave(left, right, fe_limit, r.iterations);
  const double fe_opt = std::max(0.0, fe_limit(fa_opt).value);
  r.status = ControlStatus::feasible;
  fill_state(fa_opt, fe_opt);
  const double tol = 1e-7;
  for (int j = 0; j < constraint_count(); ++j)
    if (margin(j, fa_opt, fe_opt) <= tol) r.active.push_back({j / 2 + 1, j % 2 == 0 ? ConstraintSide::lower : ConstraintSide::upper});
  const double span = hi - lo;
  r.at_actuator_limit = (fa_opt - lo) <= 1e-9 * span || (hi - fa_opt) <= 1e-9 * span;
  return r;
}

std::pair<double, double> ControlProblem::optimum_rate(const ControlResult& optimum, const ControlProblem& minus,
                                                       const ControlProblem& plus, double delta) const {
  if (optimum.status != ControlStatus::feasible)
    throw std::invalid_argument("control law: the optimum's rate needs a feasible optimum, not " + to_string(optimum.status));
  if (minus.constraint_count() != constraint_count() || plus.constraint_count() != constraint_count())
    throw std::invalid_argument("control law: the optimum's rate needs the same constraints on both sides");
  const double fa = optimum.actuator_force, fe = optimum.external_force;
  const double tol = 1e-6 * (1.0 + std::abs(fe));
  // the constraints f_e loads, active at the optimum: φ_j(f_a) = c_j/(−b_j), slope dc_j/(−b_j)
  struct Active {
    int j;
    double slope;
  };
  std::vector<Active> active;
  double rest = std::numeric_limits<double>::infinity();
  int rest_j = -1;
  for (int j = 0; j < constraint_count(); ++j) {
    double c, dc, b;
    constraint(j, fa, c, dc, b);
    if (c < rest) {
      rest = c;
      rest_j = j;
    }
    if (b < -load_tolerance && std::abs(c / -b - fe) <= tol) active.push_back({j, dc / -b});
  }
  if (active.empty()) throw std::invalid_argument("control law: no constraint is active at the optimum");
  const auto phi = [](const ControlProblem& p, int j, double at) {
    double c, dc, b;
    p.constraint(j, at, c, dc, b);
    return c / -b;
  };
  const auto rate = [&](int j, double at_minus, double at_plus) {
    return (phi(plus, j, at_plus) - phi(minus, j, at_minus)) / (2.0 * delta);
  };
  // f_e after f_a moved by dfa: the least of the active constraints' first-order values
  const auto moved = [&](double dfa) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& a : active) best = std::min(best, rate(a.j, fa, fa) + a.slope * dfa);
    return best;
  };
  const double span = options_.actuator_max - options_.actuator_min;
  if (optimum.at_actuator_limit) {
    // f_a stays on its limit, which may itself move
    const bool low = std::abs(fa - options_.actuator_min) <= std::abs(fa - options_.actuator_max);
    const double fm = low ? minus.options_.actuator_min : minus.options_.actuator_max;
    const double fp = low ? plus.options_.actuator_min : plus.options_.actuator_max;
    double best_m = std::numeric_limits<double>::infinity(), best_p = best_m;
    for (const auto& a : active) {
      best_m = std::min(best_m, phi(minus, a.j, fm));
      best_p = std::min(best_p, phi(plus, a.j, fp));
    }
    return {(best_p - best_m) / (2.0 * delta), (fp - fm) / (2.0 * delta)};
  }
  double largest = options_.force_bound;
  for (const Piece& p : piece_) largest = std::max(largest, std::abs(p.upper));
  if (rest <= 1e-9 * (1.0 + largest) && rest_j >= 0) {
    // the end of the admissible range: f_a moves so that the constraint that ends it stays at zero
    double c, dc, b;
    constraint(rest_j, fa, c, dc, b);
    double cm, cp, d_, b_;
    minus.constraint(rest_j, fa, cm, d_, b_);
    plus.constraint(rest_j, fa, cp, d_, b_);
    if (std::abs(dc) > 1e-14 * (1.0 + largest) / std::max(span, 1e-300)) {
      const double dfa = -(cp - cm) / (2.0 * delta) / dc;
      return {moved(dfa), dfa};
    }
  }
  if (active.size() == 1) {
    // an interior maximum of one constraint: the envelope theorem (its slope is zero there)
    const int j = active.front().j;
    const double h = 1e-6 * std::max(span, 1.0);
    const auto slope = [&](const ControlProblem& p, double at) {
      double c, dc, b;
      p.constraint(j, at, c, dc, b);
      return dc / -b;
    };
    const double curvature = (slope(*this, fa + h) - slope(*this, fa - h)) / (2.0 * h);
    const double slope_rate = (slope(plus, fa) - slope(minus, fa)) / (2.0 * delta);
    return {rate(j, fa, fa), curvature != 0.0 ? -slope_rate / curvature : 0.0};
  }
  // two constraints cross at the optimum: f_a follows their crossing
  const auto up = std::max_element(active.begin(), active.end(), [](const Active& a, const Active& b) { return a.slope < b.slope; });
  const auto down = std::min_element(active.begin(), active.end(), [](const Active& a, const Active& b) { return a.slope < b.slope; });
  if (!(up->slope > down->slope)) return {moved(0.0), 0.0};
  const double dfa = (rate(down->j, fa, fa) - rate(up->j, fa, fa)) / (up->slope - down->slope);
  return {rate(up->j, fa, fa) + up->slope * dfa, dfa};
}

ControlResult solve_control(const BlmModel& model, const ParamVector& x_hat, const ParamMatrix& P, Direction direction,
                            const ControlOptions& options) {
  return ControlProblem(model, x_hat, P, direction, options).solve();
}

ControlResult solve_control(const BlmModel& model, const ParamVector& x_hat, const ParamMatrix& P, double angle,
                            const ControlOptions& options) {
  return ControlProblem(model, x_hat, P, angle, options).solve();
}

double acceleration(double external_force, double mass, double safety_factor) {
  if (!(mass > 0.0)) throw InputError("object.mass", number(mass) + " kg", "must be > 0 kg");
  if (!(safety_factor >= 1.0)) throw InputError("object.safety_factor", number(safety_factor), "must be >= 1");
  return external_force / (mass * safety_factor);
}

double thesis_acceleration_g(double external_force, double mass, double safety_factor) {
  return acceleration(external_force, mass, safety_factor) / safety_factor / standard_gravity;
}

}  // namespace flexgrip::blm
