#include "study/grasp_check.hpp"

#include <fmt/format.h>

#include <cmath>

#include <Eigen/Cholesky>

#include <algorithm>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>

namespace flexgrip::study {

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

std::optional<Predictor> make_predictor(const reduction::Mechanism& m, const blm::BlmModel& model, const reduction::Equilibrium& nominal) {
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
    reduction::equilibrium_residual(m, nominal.q, xl, ul, lo, nullptr);
    reduction::equilibrium_residual(m, nominal.q, xh, uh, hi, nullptr);
    rates.col(i) = (hi - lo) / (2.0 * h);
  }
  try {
    const Eigen::MatrixXd t = reduction::equilibrium_tangent(m, nominal.q, model.x_bar, model.u_bar, rates);
    return Predictor{nominal.q, t.leftCols(nx), t.rightCols(nu), model.x_bar, model.u_bar};
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

/// The equilibrium at (x, u): Newton from `predicted` when it converges there, else as before
/// from `start` along the path from (start_x, start_u).
reduction::Equilibrium solve_from(const reduction::Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u,
                                  const Eigen::VectorXd* predicted, const reduction::Equilibrium& start, const blm::ParamVector& start_x,
                                  const blm::InputVector& start_u) {
  if (predicted) {
    reduction::Equilibrium guess;
    guess.q = *predicted;
    guess.converged = true;
    reduction::SolveOptions direct;
    direct.max_load_steps = 0;
    reduction::Equilibrium e = reduction::solve_equilibrium(m, x, u, &guess, nullptr, nullptr, direct);
    if (e.converged) return e;
  }
  return reduction::solve_equilibrium(m, x, u, &start, &start_x, &start_u);
}

ControlledGrasp controlled_grasp(const reduction::Mechanism& m, const blm::BlmModel& model, const reduction::Equilibrium& nominal,
                                 const blm::Gaussian& prior, const blm::SensorModel& sm, const std::vector<int>& ids,
                                 const blm::ParamVector& x, const std::function<double(int)>& noise, blm::Direction direction,
                                 const blm::ControlOptions& control, const Predictor* p) {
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

ControlledGrasp grasp_under_control(const reduction::Mechanism& m, const blm::BlmModel& model, const reduction::Equilibrium& nominal,
                                    const blm::Gaussian& prior, const blm::SensorModel& sm, const std::vector<int>& ids,
                                    const blm::ParamVector& x, const std::function<double(int)>& noise, blm::Direction direction,
                                    const blm::ControlOptions& control) {
  return controlled_grasp(m, model, nominal, prior, sm, ids, x, noise, direction, control, nullptr);
}

namespace {

/// A sample's margin (GraspCheck::margins) and whether it was crushed or dropped.
double sample_margin(const ControlledGrasp& g, const blm::ControlOptions& control, bool* crushed = nullptr, bool* dropped = nullptr) {
  if (g.status == ControlledGrasp::Status::held_nominal_failed || g.status == ControlledGrasp::Status::applied_failed)
    return -control.force_bound;
  if (g.status == ControlledGrasp::Status::infeasible) return -g.control.min_violation;
  const reduction::Equilibrium& e = g.applied;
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

std::vector<double> grasp_margins(const reduction::Mechanism& m, const blm::BlmModel& model, const reduction::Equilibrium& nominal,
                                  const blm::Gaussian& prior, const std::vector<blm::SensorCandidate>& candidates,
                                  const GraspCheckOptions& o, const GraspCheck& drawn, const std::vector<int>& samples) {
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

GraspCheck check_grasps(const reduction::Mechanism& m, const blm::BlmModel& model, const reduction::Equilibrium& nominal,
                        const blm::Gaussian& prior, const std::vector<blm::SensorCandidate>& candidates, const GraspCheckOptions& o) {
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
    const reduction::Equilibrium& e = g.applied;
    out.hinge_deflection.resize(m.hinges.size(), 0.0);
    for (std::size_t i = 0; i < m.hinges.size(); ++i) {
      const double deflection = hinge_state(m, e.q, static_cast<int>(i)).second - m.hinges[i].neutral;
      if (std::abs(deflection) > std::abs(out.most_deflected.deflection))
        out.most_deflected = {m.hinges[i].name, deflection, m.hinges[i].model.fitted_range};
      out.hinge_deflection[i] = std::max(out.hinge_deflection[i], std::abs(deflection));
    }
    if (const reduction::SupportLoad s = reduction::support_load(m, e, g.u); s.share > out.support_share) {
      out.support_share = s.share;
      out.support = s;
    }
    const auto beyond = reduction::hinges_beyond_fit(m, e.q);
    if (!beyond.empty()) ++out.beyond_fit_samples;
    for (const auto& b : beyond) {
      const auto it = std::find_if(out.beyond_fit.begin(), out.beyond_fit.end(), [&](const auto& seen) { return seen.name == b.name; });
      if (it == out.beyond_fit.end())
        out.beyond_fit.push_back(b);
      else if (std::abs(b.deflection) > std::abs(it->deflection))
        *it = b;
    }
    const auto limits = reduction::model_limits(m, e.q);
    if (!limits.empty()) ++out.model_limit_samples;
    for (const auto& l : limits) {
      const auto it = std::find_if(out.model_limits.begin(), out.model_limits.end(),
                                   [&](const auto& seen) { return seen.kind == l.kind && seen.where == l.where; });
      if (it == out.model_limits.end())
        out.model_limits.push_back(l);
      else if (std::abs(l.value) > std::abs(it->value))
        *it = l;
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

}  // namespace flexgrip::study
