#include "blm/sensor_selection.hpp"

#include "blm/force_estimate.hpp"
#include "blm/input_error.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <exception>
#include <random>

namespace flexgrip::blm {

int find_sensor(const std::vector<SensorCandidate>& candidates, const std::string& name_or_id) {
  for (const auto& c : candidates)
    if (c.name == name_or_id || std::to_string(c.id) == name_or_id) return c.id;
  std::string known;
  for (const auto& c : candidates) known += (known.empty() ? "" : ", ") + std::to_string(c.id) + (c.name.empty() ? "" : " " + c.name);
  throw InputError("sensors", "\"" + name_or_id + "\"", "not a sensor; the sensors are " + known);
}

SensorModel make_sensor_model(const BlmModel& model, const std::vector<SensorCandidate>& candidates, const std::vector<int>& ids) {
  SensorModel s;
  s.ids = ids;
  const auto m = static_cast<Eigen::Index>(ids.size());
  s.H.resize(m, model.param_count());
  s.noise_variance.resize(m);
  s.nominal.resize(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    const int id = ids[static_cast<std::size_t>(k)];
    if (std::count(ids.begin(), ids.end(), id) > 1) throw InputError("sensors", std::to_string(id), "each sensor id may appear only once");
    const auto it = std::find_if(candidates.begin(), candidates.end(), [id](const SensorCandidate& c) { return c.id == id; });
    if (it == candidates.end()) {
      std::string known;
      for (const auto& c : candidates) known += (known.empty() ? "" : ",") + std::to_string(c.id);
      throw InputError("sensors", std::to_string(id), "known sensor ids are " + known);
    }
    if (id < 1 || id > model.sensor_count())
      throw InputError("sensors", std::to_string(id),
                       "the dataset '" + model.name + "' has sensor rows 1.." + std::to_string(model.sensor_count()));
    if (!(it->sigma > 0.0) || !std::isfinite(it->sigma))
      throw InputError("sensors[" + std::to_string(id) + "].noise", number(it->sigma), "must be finite and > 0");
    s.H.row(k) = model.J_z.row(id - 1);
    s.noise_variance(k) = it->sigma * it->sigma;
    s.nominal(k) = model.s_bar(id - 1);
  }
  return s;
}

Posterior estimate_parameters(const Gaussian& prior, const SensorModel& sensors, const Eigen::VectorXd& readings) {
  const Eigen::VectorXd z = readings.size() == 0 ? sensors.nominal : readings;
  if (z.size() != sensors.nominal.size())
    throw InputError("readings", std::to_string(z.size()) + " values",
                     "expected one per sensor (" + std::to_string(sensors.nominal.size()) + ")");
  for (Eigen::Index i = 0; i < z.size(); ++i)
    if (!std::isfinite(z(i))) throw InputError("readings[" + std::to_string(i) + "]", number(z(i)), "must be finite");
  // innovation about the prior mean: z − (s̄ + H (x₀ − x̄)); the prior mean is x̄ here
  return kalman_update(prior, sensors.H, sensors.noise_variance, z - sensors.nominal);
}

MonteCarloSamples draw_samples(const Gaussian& prior, int n_sensors, const MonteCarloOptions& options) {
  if (options.samples < 0) throw InputError("monte_carlo.samples", std::to_string(options.samples), "must be >= 0");
  MonteCarloSamples s;
  std::mt19937_64 gen(options.seed);
  std::normal_distribution<double> normal;
  const Eigen::Index n = prior.mean.size();
  Eigen::MatrixXd std_normal(n, options.samples);
  for (Eigen::Index c = 0; c < std_normal.cols(); ++c)
    for (Eigen::Index r = 0; r < n; ++r) std_normal(r, c) = normal(gen);
  // dx = V √Λ ξ with P₀ = V Λ Vᵀ (also for exactly known parameters, σ = 0)
  const Eigen::SelfAdjointEigenSolver<ParamMatrix> eig(prior.cov);
  const ParamMatrix factor = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  s.dx = factor * std_normal;
  s.noise.resize(n_sensors, options.samples);
  for (Eigen::Index c = 0; c < s.noise.cols(); ++c)
    for (Eigen::Index r = 0; r < n_sensors; ++r) s.noise(r, c) = normal(gen);
  return s;
}

SubsetEvaluation evaluate_subset(const BlmModel& model, const Gaussian& prior, const std::vector<SensorCandidate>& candidates,
                                 const std::vector<int>& ids, const MonteCarloSamples& samples, const SelectionOptions& options) {
  SubsetEvaluation e;
  e.sensors = ids;
  const SensorModel sm = make_sensor_model(model, candidates, ids);
  const Posterior post = estimate_parameters(prior, sm, Eigen::VectorXd());
  e.eigenvalues_nominal = sorted_eigenvalues(estimate_forces(model, post.mean, post.cov, model.u_bar).cov);
  e.control_x = solve_control(model, post.mean, post.cov, Direction::x, options.control);
  e.control_y = solve_control(model, post.mean, post.cov, Direction::y, options.control);
  const ControlResult& ranked = options.rank_direction == Direction::x ? e.control_x : e.control_y;
  InputVector u = model.u_bar;
  if (ranked.status == ControlStatus::feasible) u(model.actuator) = ranked.actuator_force;
  e.eigenvalues_at_optimum = sorted_eigenvalues(estimate_forces(model, post.mean, post.cov, u).cov);

  const Eigen::Index n = samples.dx.cols();
  if (n > 0) {
    // x̂ − x = (KH − I) Δx + K (σ ∘ ξ), with readings from the linear sensor model at ū
    const ParamMatrix A = post.gain * sm.H - ParamMatrix::Identity(model.param_count(), model.param_count());
    Eigen::MatrixXd err = A * samples.dx;
    if (!ids.empty()) {
      Eigen::MatrixXd noise(sm.H.rows(), n);
      for (Eigen::Index k = 0; k < noise.rows(); ++k)
        noise.row(k) = samples.noise.row(ids[static_cast<std::size_t>(k)] - 1) * std::sqrt(sm.noise_variance(k));
      err.noalias() += post.gain * noise;
    }
    e.mean_abs_param_error = err.cwiseAbs().mean();
    e.mean_param_error_norm = err.colwise().norm().mean();
    e.mean_abs_force_error = (model.J_f * err).cwiseAbs().rowwise().mean();
    e.sampled = true;
  } else {
    e.mean_abs_force_error = ForceVector::Zero(model.contact_count());
  }
  return e;
}

namespace {
double score(const ControlResult& r) { return r.status == ControlStatus::infeasible ? -r.min_violation : r.external_force; }
bool is_feasible(const ControlResult& r) { return r.status != ControlStatus::infeasible; }
}  // namespace

bool ranks_before(const SubsetEvaluation& a, const SubsetEvaluation& b, Direction axis) {
  const ControlResult& ra = axis == Direction::x ? a.control_x : a.control_y;
  const ControlResult& rb = axis == Direction::x ? b.control_x : b.control_y;
  const ControlResult& oa = axis == Direction::x ? a.control_y : a.control_x;
  const ControlResult& ob = axis == Direction::x ? b.control_y : b.control_x;
  if (is_feasible(ra) != is_feasible(rb)) return is_feasible(ra);
  if (score(ra) != score(rb)) return score(ra) > score(rb);
  if (score(oa) != score(ob)) return score(oa) > score(ob);
  return a.sensors.size() < b.sensors.size();
}

namespace {
void combinations(int n, int k, int start, std::vector<int>& current, std::vector<std::vector<int>>& out) {
  if (static_cast<int>(current.size()) == k) {
    out.push_back(current);
    return;
  }
  for (int i = start; i < n; ++i) {
    current.push_back(i);
    combinations(n, k, i + 1, current, out);
    current.pop_back();
  }
}
}  // namespace

std::vector<SubsetEvaluation> evaluate_all_subsets(const BlmModel& model, const Gaussian& prior,
                                                   const std::vector<SensorCandidate>& candidates, const SelectionOptions& options) {
  const int n = static_cast<int>(candidates.size());
  if (options.max_subset_size < 1 || options.max_subset_size > n)
    throw InputError("max_subset_size", std::to_string(options.max_subset_size), "must lie in 1.." + std::to_string(n));
  std::vector<std::vector<int>> subsets{{}};
  for (int k = 1; k <= options.max_subset_size; ++k) {
    std::vector<std::vector<int>> idx;
    std::vector<int> current;
    combinations(n, k, 0, current, idx);
    for (const auto& c : idx) {
      std::vector<int> ids;
      for (int i : c) ids.push_back(candidates[static_cast<std::size_t>(i)].id);
      subsets.push_back(ids);
    }
  }
  // validate every candidate once, outside the parallel loop (exceptions must not escape it)
  for (const auto& c : candidates) (void)make_sensor_model(model, candidates, {c.id});
  const MonteCarloSamples samples = draw_samples(prior, model.sensor_count(), options.monte_carlo);
  const MonteCarloSamples none = draw_samples(prior, model.sensor_count(), {0, options.monte_carlo.seed});
  // every subset is sampled when the limit allows; else all are ranked first and the best sampled
  const bool all_sampled = static_cast<std::size_t>(std::max(0, options.monte_carlo_subsets)) >= subsets.size();
  std::vector<SubsetEvaluation> out(subsets.size());
  const auto evaluate = [](std::size_t count, const auto& job) {
    // an exception must not leave an OpenMP region (std::terminate): the first is kept and rethrown
    std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic)
    for (std::size_t s = 0; s < count; ++s) {
      try {
        job(s);
      } catch (...) {
#pragma omp critical(flexgrip_subset_failure)
        if (!failure) failure = std::current_exception();
      }
    }
    if (failure) std::rethrow_exception(failure);
  };
  evaluate(subsets.size(),
           [&](std::size_t s) { out[s] = evaluate_subset(model, prior, candidates, subsets[s], all_sampled ? samples : none, options); });
  std::stable_sort(out.begin(), out.end(),
                   [&](const SubsetEvaluation& a, const SubsetEvaluation& b) { return ranks_before(a, b, options.rank_direction); });
  if (!all_sampled && samples.dx.cols() > 0)  // the ranking does not depend on the samples: it stays as it is
    evaluate(static_cast<std::size_t>(std::max(0, options.monte_carlo_subsets)),
             [&](std::size_t s) { out[s] = evaluate_subset(model, prior, candidates, out[s].sensors, samples, options); });
  for (std::size_t i = 0; i < out.size(); ++i) out[i].rank = static_cast<int>(i) + 1;
  return out;
}

std::vector<SubsetEvaluation> greedy_selection(const BlmModel& model, const Gaussian& prior, const std::vector<SensorCandidate>& candidates,
                                               int max_size, const SelectionOptions& options, const std::vector<int>& start) {
  const int n = static_cast<int>(candidates.size());
  const int first = static_cast<int>(start.size()) + 1;
  if (max_size < first || max_size > n)
    throw InputError("greedy size", std::to_string(max_size), "must lie in " + std::to_string(first) + ".." + std::to_string(n));
  for (int id : start) (void)find_sensor(candidates, std::to_string(id));
  const MonteCarloSamples samples = draw_samples(prior, model.sensor_count(), options.monte_carlo);
  std::vector<SubsetEvaluation> chosen;
  std::vector<int> current = start;
  for (int size = first; size <= max_size; ++size) {
    SubsetEvaluation best;
    bool have = false;
    for (const auto& c : candidates) {
      if (std::find(current.begin(), current.end(), c.id) != current.end()) continue;
      std::vector<int> trial = current;
      trial.push_back(c.id);
      SubsetEvaluation e = evaluate_subset(model, prior, candidates, trial, samples, options);
      if (!have || ranks_before(e, best, options.rank_direction)) {
        best = std::move(e);
        have = true;
      }
    }
    current = best.sensors;
    best.rank = size;
    chosen.push_back(best);
  }
  return chosen;
}

ControlCases control_cases(const BlmModel& model, const Gaussian& prior, const std::vector<SensorCandidate>& candidates,
                           const std::vector<int>& best_sensors, const SelectionOptions& options) {
  const MonteCarloSamples none = draw_samples(prior, model.sensor_count(), {0, options.monte_carlo.seed});
  ControlCases c;
  Gaussian round = prior;
  round.cov.setZero();
  c.round_no_sensors = evaluate_subset(model, round, candidates, {}, none, options);
  c.shaped_no_sensors = evaluate_subset(model, prior, candidates, {}, none, options);
  c.shaped_with_sensors = evaluate_subset(model, prior, candidates, best_sensors, none, options);
  return c;
}

}  // namespace flexgrip::blm
