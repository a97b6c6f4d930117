#include "study/tolerance.hpp"

#include "errors/errors.hpp"
#include "fem/threads.hpp"
#include "reduction/hinge_model.hpp"
#include "study/grasp_check.hpp"
#include "study/models.hpp"
#include "study/run.hpp"
#include "study/stages.hpp"
#include "study/sweep.hpp"

#include <fmt/format.h>
#include <Eigen/QR>
#include <boost/math/special_functions/beta.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <numbers>
#include <random>
#include <thread>

namespace flexgrip::study {

BinomialInterval clopper_pearson(double k, double n, double confidence) {
  if (!(n > 0.0 && std::isfinite(n))) throw InputError("trials", fmt::format("{:g}", n), "expected a count > 0");
  if (!(k >= 0.0 && k <= n)) throw InputError("successes", fmt::format("{:g}", k), fmt::format("expected 0 to {:g} (the trials)", n));
  if (!(confidence > 0.0 && confidence < 1.0))
    throw InputError("confidence", fmt::format("{:g}", confidence), "expected a level in (0, 1), e.g. 0.95");
  const double alpha = 1.0 - confidence;
  BinomialInterval out;
  // (Boost.Math's inverse of the regularised incomplete beta; GSL's fails to converge near p = 1 at large n)
  out.lower = k <= 0.0 ? 0.0 : boost::math::ibeta_inv(k, n - k + 1.0, alpha / 2.0);
  out.upper = k >= n ? 1.0 : boost::math::ibeta_inv(k + 1.0, n - k, 1.0 - alpha / 2.0);
  return out;
}

namespace {

/// work(0), …, work(count − 1) on `threads` threads, each index once; after the first exception
/// no new index starts, and it is rethrown once every thread has stopped.
void parallel_for(int count, int threads, const std::function<void(int)>& work) {
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto worker = [&] {
    for (int i; !stop && (i = next++) < count;) try {
        work(i);
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

/// One deviation of a tolerance: U(−b, b) or N(0, σ²) truncated at ±3σ.
double draw(std::mt19937_64& rng, ToleranceShape shape, double tolerance) {
  if (tolerance <= 0.0) return 0.0;
  if (shape == ToleranceShape::uniform) return std::uniform_real_distribution<double>(-tolerance, tolerance)(rng);
  std::normal_distribution<double> n(0.0, tolerance);
  for (;;)
    if (const double x = n(rng); std::abs(x) <= 3.0 * tolerance) return x;
}

/// Instance `index`'s deviations, from the seed and its index alone (so a rank draws what the
/// whole run would).
PrintedGripper draw_instance(const Study& s, const Manufacturing& m, std::uint64_t seed, int index) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), static_cast<std::uint32_t>(index),
                         0x7f4a7c15u};
  std::mt19937_64 rng(sequence);
  PrintedGripper p;
  p.index = index;
  for (std::size_t i = 0; i < s.hinges.size(); ++i) {
    p.thickness.push_back(draw(rng, m.shape, m.thickness_tolerance));
    p.height.push_back(draw(rng, m.shape, m.height_tolerance));
    p.gap.push_back(draw(rng, m.shape, m.gap_tolerance));
  }
  p.modulus_factor = 1.0 + draw(rng, m.shape, m.modulus_scatter);
  // last, so that a process without leaf tolerance draws what it drew before there was one
  for (std::size_t i = 0; i < s.hinges.size(); ++i) {
    std::array<double, 3> d{};
    for (double& x : d) x = draw(rng, m.shape, m.leaf_tolerance);
    p.leaf.push_back(d);
  }
  return p;
}

/// The study as printed: its hinges' sizes and its modulus those of instance `p`.
Study printed_study(const Study& s, const Manufacturing& m, const PrintedGripper& p) {
  Study out = s;
  out.manufacturing.reset();  // the instance is a drawing of its own
  for (std::size_t i = 0; i < out.hinges.size(); ++i) {
    auto& h = out.hinges[i];
    h.thickness += m.thickness_offset + p.thickness[i];
    for (std::size_t k = 0; k < 3; ++k) h.leaf_offsets[k] += p.leaf[i][k];
    h.height += p.height[i];
    h.leaf_gap += p.gap[i];
  }
  out.material.youngs_modulus *= p.modulus_factor * m.orientation_factor();
  return out;
}

/// Σ w_j M_j over every coefficient of the models (one hinge at several thicknesses).
reduction::HingeModel combination(const std::vector<reduction::HingeModel>& models, const std::vector<double>& w) {
  reduction::HingeModel out = models.front();
  out.k0 = out.m2 = out.m3 = out.dk_dn = 0.0;
  out.a1 = out.a2 = out.a3 = out.a4 = Eigen::Vector2d::Zero();
  out.support = Eigen::Matrix2d::Zero();
  for (auto& c : out.compliance) c = Eigen::Vector3d::Zero();
  for (auto& g : out.gauges) g.coefficients = g.load_coefficients = Eigen::Vector4d::Zero();
  for (std::size_t j = 0; j < models.size(); ++j) {
    const auto& h = models[j];
    out.k0 += w[j] * h.k0;
    out.m2 += w[j] * h.m2;
    out.m3 += w[j] * h.m3;
    out.dk_dn += w[j] * h.dk_dn;
    out.a1 += w[j] * h.a1;
    out.a2 += w[j] * h.a2;
    out.a3 += w[j] * h.a3;
    out.a4 += w[j] * h.a4;
    out.support += w[j] * h.support;
    for (std::size_t k = 0; k < out.compliance.size(); ++k) out.compliance[k] += w[j] * h.compliance[k];
    for (std::size_t g = 0; g < out.gauges.size(); ++g) {
      out.gauges[g].coefficients += w[j] * h.gauges[g].coefficients;
      out.gauges[g].load_coefficients += w[j] * h.gauges[g].load_coefficients;
    }
  }
  return out;
}

/// Each TFCH hinge's model at Chebyshev nodes of its printed thickness range, as drawn
/// otherwise (the instance's modulus and leaf width are exact scalings of it). A print whose
/// leaves differ takes the model at their equivalent thickness (mesh::HingeGeometry): its moment
/// over the stroke is within 1e-4 of the uneven hinge's, the grasp's contact forces within 1e-3
/// (tests/fem and tests/study, …EquivalentThickness…).
class ThicknessInterpolant {
 public:
  ThicknessInterpolant(const Study& s, const Manufacturing& m, int nodes, HingeCache& cache, int threads) {
    const int n = m.thickness_tolerance > 0.0 || m.leaf_tolerance > 0.0 ? nodes : 1;
    // the equivalent thickness of a print lies within the hinge's and its leaves' bounds
    const double half = m.largest(m.thickness_tolerance) + m.largest(m.leaf_tolerance);
    // the nodes, and every (hinge, node) solved side by side
    std::vector<std::pair<std::size_t, int>> jobs;
    for (std::size_t i = 0; i < s.hinges.size(); ++i) {
      const double centre = s.hinges[i].equivalent_thickness() + m.thickness_offset;
      std::vector<double> x;
      for (int j = 0; j < n; ++j) x.push_back(n == 1 ? centre : centre + half * std::cos((2.0 * j + 1.0) * std::numbers::pi / (2.0 * n)));
      nodes_.push_back(x);
      models_.emplace_back(n);
      for (int j = 0; j < n; ++j) jobs.emplace_back(i, j);
    }
    parallel_for(static_cast<int>(jobs.size()), threads, [&](int k) {
      const auto [i, j] = jobs[static_cast<std::size_t>(k)];
      mesh::HingeGeometry h = s.hinges[i];
      h.thickness = nodes_[i][static_cast<std::size_t>(j)];
      h.leaf_offsets = {};
      const fem::HingeResponse r = cache.response(s, h, HingeModelKind::plane);
      if (!r.converged)
        throw NoConvergence(fmt::format("hinge {} at a printed thickness of {:g} mm: {}", h.id, 1e3 * h.thickness, r.message));
      models_[i][static_cast<std::size_t>(j)] = reduction::hinge_model_from_fem(r);
    });
  }

  /// Hinge `i`'s model at leaf thickness t (m), for the as-drawn modulus and width.
  [[nodiscard]] reduction::HingeModel at(std::size_t i, double t) const {
    const auto& x = nodes_[i];
    std::vector<double> w(x.size(), 1.0);
    for (std::size_t j = 0; j < x.size(); ++j)
      for (std::size_t k = 0; k < x.size(); ++k)
        if (k != j) w[j] *= (t - x[k]) / (x[j] - x[k]);
    return combination(models_[i], w);
  }

 private:
  std::vector<std::vector<double>> nodes_;
  std::vector<std::vector<reduction::HingeModel>> models_;
};

/// The printed instance's hinge models, in the order gripper_mechanism takes them.
std::vector<reduction::HingeModel> interpolated_models(const Study& s, const Study& printed, const ThicknessInterpolant& k) {
  std::vector<reduction::HingeModel> out;
  std::vector<std::size_t> order;
  if (s.mechanism) {
    for (std::size_t i = 0; i < s.hinges.size(); ++i) order.push_back(i);
  } else {
    for (int id = 1; id <= 7; ++id)
      for (std::size_t i = 0; i < s.hinges.size(); ++i)
        if (s.hinges[i].id == id) order.push_back(i);
  }
  for (const std::size_t i : order) {
    const auto& drawn = s.hinges[i];
    const auto& made = printed.hinges[i];
    const double width = (made.height - 2.0 * made.leaf_gap) / (drawn.height - 2.0 * drawn.leaf_gap);
    const double modulus = printed.material.youngs_modulus / s.material.youngs_modulus;
    out.push_back(reduction::scaled(k.at(i, made.equivalent_thickness()), modulus * width));
  }
  const auto springs = spring_models(printed);
  out.insert(out.end(), springs.begin(), springs.end());
  return out;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

/// The grasp check of printed instance `p` of design `s` under the design's `controller` (with
/// the interpolant's hinge models, or its own FEM's from `ro`'s cache): `p`'s counts and contact
/// forces filled in; a PRBM without a nominal grasp recorded in `p.error`, every object failed.
GraspCheck grasp_printed(const Study& s, const Manufacturing& m, PrintedGripper& p, const ThicknessInterpolant* interpolant,
                         const RunOptions& ro, const blm::BlmModel& controller, const GraspCheckOptions& grasp, int objects) {
  try {
    const Study printed = printed_study(s, m, p);
    reduction::Mechanism mech;
    reduction::Equilibrium at_nominal;
    if (interpolant) {
      mech = gripper_mechanism(printed, interpolated_models(s, printed, *interpolant));
      at_nominal = nominal_grasp(printed, frictionless(mech));
    } else {
      StudyRun run(printed, blm::BlmModel{}, ro);
      mech = run.mechanism();
      at_nominal = run.nominal();
    }
    for (Eigen::Index c = 0; c < at_nominal.contact_forces.size(); ++c) p.contact_forces.push_back(at_nominal.contact_forces(c));
    GraspCheckOptions g = grasp;
    g.seed = grasp.seed + 1000003ull * static_cast<std::uint64_t>(p.index + 1);  // the instance's own objects
    GraspCheck check = check_grasps(mech, controller, at_nominal, s.prior(), s.sensors, g);
    p.held = check.held;
    p.crushed = check.crushed;
    p.dropped = check.dropped;
    p.infeasible = check.infeasible;
    p.failed = check.failed;
    p.mean_external_force = check.mean_external_force;
    return check;
  } catch (const NoConvergence& e) {
    p.error = e.what();
    p.failed = objects;
    GraspCheck none;
    none.samples = objects;
    none.failed = objects;
    none.margins.assign(static_cast<std::size_t>(objects), -s.force_bound);  // as check_grasps scores a PRBM that failed
    return none;
  }
}

}  // namespace

PrintedMargins printed_margins(const Study& s, const blm::BlmModel& controller, const std::vector<int>& sensors, int instances, int objects,
                               std::uint64_t seed, HingeCache& cache, int threads) {
  if (!s.manufacturing)
    throw InputError("manufacturing", "missing", "expected a [manufacturing] table (the robust held constraint draws prints from it)");
  const Manufacturing& m = *s.manufacturing;
  const ThicknessInterpolant interpolant(s, m, 7, cache, threads);
  GraspCheckOptions grasp = grasp_check_options(s, objects);
  if (!sensors.empty()) grasp.sensors = sensors;
  RunOptions ro;
  ro.hinge_cache = &cache;
  std::vector<GraspCheck> checks(static_cast<std::size_t>(instances));
  parallel_for(instances, threads, [&](int i) {
    PrintedGripper p = draw_instance(s, m, seed, i);
    checks[static_cast<std::size_t>(i)] = grasp_printed(s, m, p, &interpolant, ro, controller, grasp, objects);
  });
  PrintedMargins out;
  for (const auto& c : checks) {
    out.margins.insert(out.margins.end(), c.margins.begin(), c.margins.end());
    out.held += c.held;
  }
  return out;
}

void summarise(ToleranceResult& r) {
  r.trials = r.held = r.crushed = r.dropped = r.infeasible = r.failed = 0;
  std::vector<double> forces;
  for (const auto& p : r.instances) {
    r.trials += r.objects;
    r.held += p.held;
    r.crushed += p.crushed;
    r.dropped += p.dropped;
    r.infeasible += p.infeasible;
    r.failed += p.failed;
    if (p.error.empty()) forces.push_back(p.mean_external_force);
  }
  r.p_held = r.trials > 0 ? static_cast<double>(r.held) / static_cast<double>(r.trials) : 0.0;
  r.external_force_quantiles = {quantile(forces, 0.05), quantile(forces, 0.5), quantile(forces, 0.95)};
  // the design effect of objects sharing their print: m·Var(p_i)/(p(1−p)), within [1, m]
  const auto count = static_cast<double>(r.instances.size());
  const double m = r.objects, p = r.p_held;
  r.design_effect = 1.0;
  if (count > 1 && p > 0.0 && p < 1.0) {
    double between = 0.0;
    for (const auto& x : r.instances) between += std::pow(x.held / m - p, 2);
    between /= count - 1.0;
    r.design_effect = std::clamp(m * between / (p * (1.0 - p)), 1.0, m);
  }
  r.interval = {0.0, 1.0};
  if (r.trials > 0) {
    const double effective = static_cast<double>(r.trials) / r.design_effect;
    r.interval = clopper_pearson(p * effective, effective, r.confidence);
  }
  // the variance shares: least squares of the held fraction on the standardised draws
  r.shares.clear();
  const auto& pm = r.process;
  std::vector<std::pair<std::string, std::function<double(const PrintedGripper&)>>> inputs;
  if (!r.instances.empty()) {
    for (std::size_t i = 0; i < r.hinge_ids.size(); ++i) {
      const std::string h = fmt::format("hinges[{}].", r.hinge_ids[i]);
      if (pm.thickness_tolerance > 0.0) inputs.emplace_back(h + "thickness", [i](const auto& g) { return g.thickness[i]; });
      if (pm.leaf_tolerance > 0.0)
        for (std::size_t k = 0; k < 3; ++k)
          inputs.emplace_back(h + fmt::format("leaf_offsets[{}]", k + 1), [i, k](const auto& g) { return g.leaf[i][k]; });
      if (pm.height_tolerance > 0.0) inputs.emplace_back(h + "height", [i](const auto& g) { return g.height[i]; });
      if (pm.gap_tolerance > 0.0) inputs.emplace_back(h + "gap", [i](const auto& g) { return g.gap[i]; });
    }
    if (pm.modulus_scatter > 0.0) inputs.emplace_back("material.youngs_modulus", [](const auto& g) { return g.modulus_factor; });
  }
  const auto n = static_cast<Eigen::Index>(r.instances.size());
  const auto k = static_cast<Eigen::Index>(inputs.size());
  if (k == 0 || n < 10 * (k + 1)) return;
  Eigen::MatrixXd X(n, k + 1);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& g = r.instances[static_cast<std::size_t>(i)];
    y(i) = static_cast<double>(g.held) / m;
    X(i, 0) = 1.0;
    for (Eigen::Index j = 0; j < k; ++j) X(i, j + 1) = inputs[static_cast<std::size_t>(j)].second(g);
  }
  const double mean_y = y.mean();
  const double total = (y.array() - mean_y).square().sum();
  if (!(total > 0.0)) return;  // every instance alike: nothing to share
  // the main effects: y's mean in bins of equal count along each input
  const auto bins = static_cast<Eigen::Index>(std::max(2.0, std::round(std::sqrt(static_cast<double>(n)))));
  const double bias = static_cast<double>(bins - 1) / static_cast<double>(n - 1);
  std::vector<double> main(static_cast<std::size_t>(k));
  for (Eigen::Index j = 0; j < k; ++j) {
    std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
    std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return X(a, j + 1) < X(b, j + 1); });
    double between = 0.0;
    for (Eigen::Index b = 0; b < bins; ++b) {
      const Eigen::Index lo = b * n / bins, hi = (b + 1) * n / bins;
      double sum = 0.0;
      for (Eigen::Index i = lo; i < hi; ++i) sum += y(order[static_cast<std::size_t>(i)]);
      between += static_cast<double>(hi - lo) * std::pow(sum / static_cast<double>(hi - lo) - mean_y, 2);
    }
    main[static_cast<std::size_t>(j)] = std::max(0.0, (between / total - bias) / (1.0 - bias));
  }
  for (Eigen::Index j = 1; j <= k; ++j) {
    const double mean = X.col(j).mean();
    const double sd = std::sqrt((X.col(j).array() - mean).square().sum() / static_cast<double>(n - 1));
    if (sd > 0.0)
      X.col(j) = ((X.col(j).array() - mean) / sd).matrix();
    else
      X.col(j).setZero();
  }
  const double variance = total / static_cast<double>(n - 1);
  const Eigen::VectorXd beta = X.colPivHouseholderQr().solve(y);
  for (Eigen::Index j = 0; j < k; ++j) {
    VarianceShare v;
    v.name = inputs[static_cast<std::size_t>(j)].first;
    v.main_effect = main[static_cast<std::size_t>(j)];
    v.slope = beta(j + 1);
    v.linear = beta(j + 1) * beta(j + 1) / variance;
    r.shares.push_back(v);
  }
  std::sort(r.shares.begin(), r.shares.end(), [](const auto& a, const auto& b) { return a.main_effect > b.main_effect; });
}

ToleranceResult tolerance_study(const Study& s, const ToleranceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!s.manufacturing)
    throw InputError("manufacturing", "missing", "expected a [manufacturing] table (a preset or tolerances; docs/manufacturing.md)");
  if (s.hinges.empty() || s.gripper.hinge_model != "fem")
    throw InputError("hinges", "none printed",
                     "expected TFCH hinges with gripper.hinge_model = \"fem\" (the tolerances act on their leaves)");
  if (s.gripper.hinge_width_correction)
    throw InputError("gripper.hinge_width_correction", "true", "expected false: the printed instances run on the 2-D hinge models");
  if (o.instances < 1 || o.instances > 1000000) throw InputError("instances", std::to_string(o.instances), "expected 1 to 1000000");
  if (o.objects < 1 || o.objects > 100000) throw InputError("objects", std::to_string(o.objects), "expected 1 to 100000");
  if (o.thickness_nodes < 3 || o.thickness_nodes > 15)
    throw InputError("thickness_nodes", std::to_string(o.thickness_nodes), "expected 3 to 15");
  if (o.first < 0 || o.first >= o.instances)
    throw InputError("first", std::to_string(o.first), fmt::format("expected 0 to {} (an instance)", o.instances - 1));
  if (!(o.confidence > 0.0 && o.confidence < 1.0)) throw InputError("confidence", fmt::format("{:g}", o.confidence), "expected (0, 1)");
  const Manufacturing& m = *s.manufacturing;
  validate(s);
  const int last = o.count < 0 ? o.instances : std::min(o.instances, o.first + o.count);
  const int threads = o.threads > 0 ? o.threads : fem::default_solve_threads();

  ToleranceResult r;
  r.process = m;
  r.violations = check_design_rules(s.hinges, m.rules);
  for (const auto& h : s.hinges) r.hinge_ids.push_back(h.id);
  r.objects = o.objects;
  r.instances_total = o.instances;
  r.confidence = o.confidence;

  // the design as drawn: the robot's BLM, and its own grasps on the same control law
  HingeCache cache;
  RunOptions ro;
  ro.hinge_cache = &cache;
  ro.grasp_samples = o.objects;
  Study drawn = s;
  drawn.manufacturing.reset();
  StudyRun nominal(drawn, blm::BlmModel{}, ro);
  const blm::BlmModel& controller = nominal.regenerated();
  const GraspCheckOptions grasp = grasp_check_options(s, o.objects);
  r.nominal_held = nominal.grasp().held;
  r.nominal_interval = clopper_pearson(r.nominal_held, o.objects, o.confidence);
  for (Eigen::Index c = 0; c < nominal.nominal().contact_forces.size(); ++c)
    r.nominal_contact_forces.push_back(nominal.nominal().contact_forces(c));

  std::optional<ThicknessInterpolant> interpolant;
  if (o.hinge_model == PrintedHingeModel::interpolated) interpolant.emplace(s, m, o.thickness_nodes, cache, threads);

  r.instances.resize(static_cast<std::size_t>(last - o.first));
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  parallel_for(last - o.first, threads, [&](int k) {
    const int i = o.first + k;
    PrintedGripper p = draw_instance(s, m, o.seed, i);
    (void)grasp_printed(s, m, p, interpolant ? &*interpolant : nullptr, ro, controller, grasp, o.objects);
    r.instances[static_cast<std::size_t>(k)] = std::move(p);
    const int finished = ++done;
    if (o.progress) {
      const std::lock_guard lock(progress_mutex);
      o.progress(finished, last - o.first);
    }
  });
  summarise(r);
  r.hinge_solves = cache.solved();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace flexgrip::study
