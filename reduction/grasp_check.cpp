#include "reduction/grasp_check.hpp"

#include <fmt/format.h>

#include <cmath>

#include <Eigen/Cholesky>

#include <algorithm>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>

namespace flexgrip::reduction {

namespace {

/// A first-order start for the grasp check's solves, q(x, u) ≈ q̄ + Q_x (x − x̄) + Q_u (u − ū), from
/// the implicit derivatives at the nominal grasp: Newton from there needs about half the
/// iterations it needs from q̄. Without friction only (a frictional solve follows its path).
struct Predictor {
  Eigen::VectorXd q;
  Eigen::MatrixXd Qx, Qu;
  blm::ParamVector x;
  blm::InputVector u;
};

std::optional<Predictor> make_predictor(const Mechanism& m, const blm::BlmModel& model, const Equilibrium& nominal) {
  if (m.friction > 0.0 || !nominal.converged || nominal.q.size() != m.unknowns()) return std::nullopt;
  const auto nx = model.x_bar.size(), nu = model.u_bar.size();
  Eigen::MatrixXd rates(m.unknowns(), nx + nu);
  Eigen::VectorXd lo, hi;
  for (Eigen::Index i = 0; i < nx + nu; ++i) {
    // the residual is linear in u and smooth in x: central differences at the fixed state
    blm::ParamVector xl = model.x_bar, xh = model.x_bar;
    blm::InputVector ul = model.u_bar, uh = model.u_bar;
    const double h = i < nx ? 1e-7 : 1e-3;  // m, N
    if (i < nx) {
      xl(i) -= h;
      xh(i) += h;
    } else {
      ul(i - nx) -= h;
      uh(i - nx) += h;
    }
    equilibrium_residual(m, nominal.q, xl, ul, lo, nullptr);
    equilibrium_residual(m, nominal.q, xh, uh, hi, nullptr);
    rates.col(i) = (hi - lo) / (2.0 * h);
  }
  try {
    const Eigen::MatrixXd t = equilibrium_tangent(m, nominal.q, model.x_bar, model.u_bar, rates);
    return Predictor{nominal.q, t.leftCols(nx), t.rightCols(nu), model.x_bar, model.u_bar};
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

/// The equilibrium at (x, u): Newton from `predicted` when it converges there, else as before
/// from `start` along the path from (start_x, start_u).
Equilibrium solve_from(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u, const Eigen::VectorXd* predicted,
                       const Equilibrium& start, const blm::ParamVector& start_x, const blm::InputVector& start_u) {
  if (predicted) {
    Equilibrium guess;
    guess.q = *predicted;
    guess.converged = true;
    SolveOptions direct;
    direct.max_load_steps = 0;
    Equilibrium e = solve_equilibrium(m, x, u, &guess, nullptr, nullptr, direct);
    if (e.converged) return e;
  }
  return solve_equilibrium(m, x, u, &start, &start_x, &start_u);
}

ControlledGrasp controlled_grasp(const Mechanism& m, const blm::BlmModel& model, const Equilibrium& nominal, const blm::Gaussian& prior,
                                 const blm::SensorModel& sm, const std::vector<int>& ids, const blm::ParamVector& x,
                                 const std::function<double(int)>& noise, blm::Direction direction, const blm::ControlOptions& control,
                                 const Predictor* p) {
  ControlledGrasp g;
  Eigen::VectorXd guess;
  if (p) guess = p->q + p->Qx * (x - p->x);
  g.nominal = solve_from(m, x, model.u_bar, p ? &guess : nullptr, nominal, model.x_bar, model.u_bar);
  if (!g.nominal.converged) return g;
  Eigen::VectorXd z(static_cast<Eigen::Index>(ids.size()));
  for (std::size_t s = 0; s < ids.size(); ++s)
    z(static_cast<Eigen::Index>(s)) = g.nominal.sensor_readings(ids[s] - 1) + noise(static_cast<int>(s));
  const blm::Posterior post = blm::estimate_parameters(prior, sm, z);
  g.control = blm::solve_control(model, post.mean, post.cov, direction, control);
  if (g.control.status != blm::ControlStatus::feasible) {
    g.status = ControlledGrasp::Status::infeasible;
    return g;
  }
  g.u = model.u_bar;
  g.u(model.actuator) = g.control.actuator_force;
  const Eigen::Vector2d pull = blm::pull_out_direction(g.control.angle);
  g.u(0) = g.control.external_force * pull.x();
  g.u(1) = g.control.external_force * pull.y();
  if (p) guess = g.nominal.q + p->Qu * (g.u - p->u);
  g.applied = solve_from(m, x, g.u, p ? &guess : nullptr, g.nominal, x, model.u_bar);
  g.status = g.applied.converged ? ControlledGrasp::Status::applied : ControlledGrasp::Status::applied_failed;
  return g;
}

}  // namespace

ControlledGrasp grasp_under_control(const Mechanism& m, const blm::BlmModel& model, const Equilibrium& nominal, const blm::Gaussian& prior,
                                    const blm::SensorModel& sm, const std::vector<int>& ids, const blm::ParamVector& x,
                                    const std::function<double(int)>& noise, blm::Direction direction, const blm::ControlOptions& control) {
  return controlled_grasp(m, model, nominal, prior, sm, ids, x, noise, direction, control, nullptr);
}

namespace {

/// A sample's margin (GraspCheck::margins) and whether it was crushed or dropped.
double sample_margin(const ControlledGrasp& g, const blm::ControlOptions& control, bool* crushed = nullptr, bool* dropped = nullptr) {
  if (g.status == ControlledGrasp::Status::held_nominal_failed || g.status == ControlledGrasp::Status::applied_failed)
    return -control.force_bound;
  if (g.status == ControlledGrasp::Status::infeasible) return -g.control.min_violation;
  const Equilibrium& e = g.applied;
  double margin = std::numeric_limits<double>::infinity();
  bool crush = false;
  for (Eigen::Index i = 0; i < e.contact_forces.size(); ++i) {
    crush = crush || e.contact_forces(i) > control.upper_bound(static_cast<int>(i));
    margin = std::min({margin, e.signed_contact_forces(i), control.upper_bound(static_cast<int>(i)) - e.contact_forces(i)});
  }
  if (crushed) *crushed = crush;
  if (dropped) *dropped = !std::all_of(e.in_contact.begin(), e.in_contact.end(), [](bool b) { return b; });
  return margin;
}

}  // namespace

std::vector<double> grasp_margins(const Mechanism& m, const blm::BlmModel& model, const Equilibrium& nominal, const blm::Gaussian& prior,
                                  const std::vector<blm::SensorCandidate>& candidates, const GraspCheckOptions& o, const GraspCheck& drawn,
                                  const std::vector<int>& samples) {
  const blm::SensorModel sm = blm::make_sensor_model(model, candidates, o.sensors);
  const auto predictor = make_predictor(m, model, nominal);
  std::vector<double> out;
  for (const int k : samples) {
    const auto& noise = drawn.noises.at(static_cast<std::size_t>(k));
    const auto read = [&](int s) { return s < static_cast<int>(noise.size()) ? noise[static_cast<std::size_t>(s)] : 0.0; };
    const ControlledGrasp g = grasp_under_control(m, model, nominal, prior, sm, o.sensors, drawn.objects.at(static_cast<std::size_t>(k)),
                                                  read, o.direction, o.control);
    out.push_back(sample_margin(g, o.control));
  }
  return out;
}

GraspCheck check_grasps(const Mechanism& m, const blm::BlmModel& model, const Equilibrium& nominal, const blm::Gaussian& prior,
                        const std::vector<blm::SensorCandidate>& candidates, const GraspCheckOptions& o) {
  const blm::SensorModel sm = blm::make_sensor_model(model, candidates, o.sensors);
  const auto predictor = make_predictor(m, model, nominal);
  GraspCheck out;
  out.min_force = 1e300;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::LLT<blm::ParamMatrix> prior_factor(prior.cov);
  const blm::ParamMatrix L = prior_factor.matrixL();
  double fe_sum = 0.0;
  int fe_count = 0;
  for (int k = 0; k < o.samples; ++k) {
    ++out.samples;
    blm::ParamVector w(model.param_count());
    for (int i = 0; i < model.param_count(); ++i) w(i) = normal(rng);
    const blm::ParamVector x = prior.mean + L * w;
    std::vector<double> drawn;
    const auto noise = [&](int s) {
      drawn.push_back(std::sqrt(sm.noise_variance(s)) * normal(rng));
      return drawn.back();
    };
    const ControlledGrasp g =
        controlled_grasp(m, model, nominal, prior, sm, o.sensors, x, noise, o.direction, o.control, predictor ? &*predictor : nullptr);
    out.objects.push_back(x);
    out.noises.push_back(std::move(drawn));
    bool crushed = false, dropped = false;
    out.margins.push_back(sample_margin(g, o.control, &crushed, &dropped));
    if (g.status == ControlledGrasp::Status::held_nominal_failed || g.status == ControlledGrasp::Status::applied_failed) {
      ++out.failed;
      if (g.status == ControlledGrasp::Status::applied_failed) fe_sum += g.control.external_force, ++fe_count;
      continue;
    }
    if (g.status == ControlledGrasp::Status::infeasible) {
      ++out.infeasible;
      continue;
    }
    fe_sum += g.control.external_force;
    ++fe_count;
    const Equilibrium& e = g.applied;
    for (std::size_t i = 0; i < m.hinges.size(); ++i) {
      const double deflection = hinge_state(m, e.q, static_cast<int>(i)).second - m.hinges[i].neutral;
      if (std::abs(deflection) > std::abs(out.most_deflected.deflection))
        out.most_deflected = {m.hinges[i].name, deflection, m.hinges[i].model.fitted_range};
    }
    if (const SupportLoad s = support_load(m, e, g.u); s.share > out.support_share) {
      out.support_share = s.share;
      out.support = s;
    }
    const auto beyond = hinges_beyond_fit(m, e.q);
    if (!beyond.empty()) ++out.beyond_fit_samples;
    for (const auto& b : beyond) {
      const auto it = std::find_if(out.beyond_fit.begin(), out.beyond_fit.end(), [&](const auto& seen) { return seen.name == b.name; });
      if (it == out.beyond_fit.end())
        out.beyond_fit.push_back(b);
      else if (std::abs(b.deflection) > std::abs(it->deflection))
        *it = b;
    }
    out.max_force = std::max(out.max_force, e.contact_forces.maxCoeff());
    out.min_force = std::min(out.min_force, e.contact_forces.minCoeff());
    if (crushed) ++out.crushed;
    if (dropped) ++out.dropped;
    if (!crushed && !dropped) ++out.held;
  }
  if (out.min_force == 1e300) out.min_force = 0.0;
  out.mean_external_force = fe_count ? fe_sum / fe_count : 0.0;
  return out;
}

double palm_release_force(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u, const Equilibrium& start, double limit,
                          double tolerance) {
  constexpr int palm = 4;
  // follow the pull-out force up in steps (each solve warm-started from the last), then bisect
  Equilibrium last = start;
  double at = 0.0;
  auto solve_at = [&](double fy, const Equilibrium& from, double from_fy) {
    blm::InputVector v = u, w = u;
    v(1) = fy;
    w(1) = from_fy;
    return solve_equilibrium(m, x, v, &from, &x, &w);
  };
  {
    const Equilibrium e = solve_at(0.0, start, u(1));
    if (!e.converged) return -1.0;
    if (!e.in_contact[palm]) return 0.0;
    last = e;
  }
  const double step = 0.25;
  while (at < limit) {
    const double next = std::min(limit, at + step);
    const Equilibrium e = solve_at(next, last, at);
    if (!e.converged) return -1.0;
    if (!e.in_contact[palm]) {
      double lo = at, hi = next;
      while (hi - lo > tolerance) {
        const double mid = 0.5 * (lo + hi);
        const Equilibrium b = solve_at(mid, last, at);
        if (!b.converged) return -1.0;
        (b.in_contact[palm] ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    }
    last = e;
    at = next;
  }
  return limit;
}

PathPullOut palm_release_along_path(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u, const std::vector<double>& mu,
                                    const Equilibrium& start, const blm::InputVector& start_u, const PathPullOutOptions& o) {
  PathPullOut out;
  FrictionHistory history = stick_where_closed(m, x, start_u, start);
  Equilibrium last = start;
  blm::InputVector at = start_u;
  // one increment to `to`, halved (up to 6 times) when Newton fails across a stick–slip change
  auto advance = [&](const blm::InputVector& to) {
    blm::InputVector from = at;
    for (int halvings = 0;;) {
      const blm::InputVector target = halvings == 0 ? to : from + (to - from) * std::ldexp(1.0, -halvings);
      FrictionHistory trial = history;
      Equilibrium e = solve_increment(m, x, target, last, mu, trial);
      if (e.converged) {
        ++out.increments;
        history = std::move(trial);
        last = std::move(e);
        from = target;
        at = target;
        if (halvings == 0) return true;
        halvings = 0;  // go on to `to` from here
        continue;
      }
      if (++halvings > 6) {
        out.message = fmt::format("no equilibrium at f_a = {:.3f} N, f_e,y = {:.3f} N: {}", target(actuator_input), target(1), e.message);
        return false;
      }
    }
  };
  // close to f_a (at the start's pull-out force), then pull
  blm::InputVector u_close = start_u;
  const double fa = u(actuator_input);
  const int close_steps = std::max(1, static_cast<int>(std::ceil(std::abs(fa - start_u(actuator_input)) / o.actuator_step)));
  for (int k = 1; k <= close_steps; ++k) {
    u_close(actuator_input) = start_u(actuator_input) + (fa - start_u(actuator_input)) * k / close_steps;
    if (!advance(u_close)) return out;
  }
  blm::InputVector pull = u;
  pull(1) = at(1);
  if (!advance(pull)) return out;
  if (!last.in_contact[static_cast<std::size_t>(o.palm)]) {
    out.release = pull(1);
    out.converged = true;
    return out;
  }
  while (at(1) < o.limit) {
    blm::InputVector next = at;
    next(1) = std::min(o.limit, at(1) + o.pull_step);
    const FrictionHistory before = history;
    const Equilibrium held = last;
    const blm::InputVector held_u = at;
    if (!advance(next)) return out;
    if (!last.in_contact[static_cast<std::size_t>(o.palm)]) {
      double lo = held_u(1), hi = next(1);
      while (hi - lo > o.tolerance) {
        const double mid = 0.5 * (lo + hi);
        FrictionHistory trial = before;
        blm::InputVector v = held_u;
        v(1) = mid;
        const Equilibrium e = solve_increment(m, x, v, held, mu, trial);
        if (!e.converged) break;
        (e.in_contact[static_cast<std::size_t>(o.palm)] ? lo : hi) = mid;
      }
      out.release = 0.5 * (lo + hi);
      out.converged = true;
      return out;
    }
  }
  out.release = o.limit;
  out.converged = true;
  return out;
}

}  // namespace flexgrip::reduction
