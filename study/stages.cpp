#include "study/stages.hpp"

#include "errors/errors.hpp"
#include "fem/threads.hpp"
#include "reduction/hinge_model.hpp"
#include "reduction/viscoelastic_hinge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

namespace flexgrip::study {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// ---------------------------------------------------------------- hinges

fem::HingeAnalysisOptions HingeTableOptions::default_analysis(double stroke) { return reduction::model_analysis(stroke); }

bool HingeTable::converged() const {
  return std::all_of(responses.begin(), responses.end(), [](const auto& r) { return r.converged; });
}

const fem::HingeResponse& HingeTable::response(int id) const {
  for (const auto& r : responses)
    if (r.id == id) return r;
  throw InputError("hinge", std::to_string(id), "the table holds no such hinge");
}

namespace {

/// The hinge analysis's options in their documented ranges (as `flexgrip hinges` checks its
/// flags), for a caller that builds them in code.
void check_analysis(const fem::HingeAnalysisOptions& a) {
  constexpr double deg = std::numbers::pi / 180.0;
  if (!(a.max_angle > 0.0 && a.max_angle < 90 * deg))
    throw InputError("max_angle", fmt::format("{:g} deg", a.max_angle / deg), "expected 0 < max_angle < 90 deg");
  if (a.angle_intervals < 0 || a.angle_intervals > 100)
    throw InputError("angle_intervals", std::to_string(a.angle_intervals), "expected 0..100 curve points per side (0: K0 only)");
  for (const double n : a.axial_loads)
    if (!(std::abs(n) <= 1e3)) throw InputError("axial_loads", fmt::format("{:g} N", n), "expected |N| <= 1000 N");
  for (const double angle : a.support_angles)
    if (!(std::abs(angle) < 90 * deg))
      throw InputError("support_angles", fmt::format("{:g} deg", angle / deg), "expected |angle| < 90 deg");
  if (!(a.allowable_strain > 0.0 && a.allowable_strain < 1.0))
    throw InputError("allowable_strain", fmt::format("{:g}", a.allowable_strain), "expected 0 < strain < 1");
}

}  // namespace

HingeTable hinge_table(const Study& s, const HingeTableOptions& o, const fem::HingeProgress& progress,
                       const std::vector<HingeRelaxation>* relaxations) {
  validate(s);
  check_analysis(o.analysis);
  HingeTable t;
  t.options = o;
  for (const auto& h : s.hinges)
    if (!o.hinge || h.id == *o.hinge) t.hinges.push_back(h);
  if (t.hinges.empty() && o.hinge) (void)s.hinge(*o.hinge);  // throws, naming the study's hinges
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = o.threads > 0 ? o.threads : fem::default_solve_threads();
  const auto law = material_law(s.material, o.law);
  const double E = s.material.youngs_modulus, nu = s.material.poisson_ratio;
  t.responses = o.model == HingeModelKind::solid ? fem::analyse_hinges<3>(t.hinges, law, E, nu, o.analysis, threads, progress)
                                                 : fem::analyse_hinges<2>(t.hinges, law, E, nu, o.analysis, threads, progress);
  // K(t): K0 × the hinge's relaxation K(t)/K(0⁺) (its spring fitted to the 2-D viscoelastic FEM;
  // in 3-D the ratio is the same to 1e-6, tests/fem)
  std::vector<HingeRelaxation> own;
  if (o.relaxation_times.empty()) {
    t.relaxed.assign(t.hinges.size(), {});
    t.seconds = seconds_since(t0);
    return t;
  }
  if (!relaxations) {
    Study only = s;
    only.hinges = t.hinges;
    own = hinge_relaxations(only, o.relaxation_times);
    relaxations = &own;
  }
  for (std::size_t i = 0; i < t.hinges.size(); ++i) {
    const auto rel = std::find_if(relaxations->begin(), relaxations->end(), [&](const auto& r) { return r.id == t.hinges[i].id; });
    if (rel == relaxations->end()) throw InputError("hinge relaxations", "no hinge " + std::to_string(t.hinges[i].id), "one per hinge");
    std::vector<double> k;
    for (double time : o.relaxation_times) k.push_back(t.responses[i].small_angle_stiffness * rel->at(time) / rel->stiffness.front());
    t.relaxed.push_back(k);
  }
  t.seconds = seconds_since(t0);
  return t;
}

std::vector<reduction::HingeModel> hinge_models(const Study& s, const HingeTable& table) {
  // the table's hinges as the models need them: 2-D neo-Hookean, every hinge, no gauges (the
  // table reads none), the support at the stroke's checkpoints
  if (s.gripper.hinge_model == "table" || table.options.model != HingeModelKind::plane || table.options.law != LawKind::neo_hookean ||
      table.options.hinge || !gauge_locations(s).empty() || table.options.analysis.max_angle != s.gripper.hinge_stroke ||
      table.options.analysis.angle_intervals != reduction::model_analysis(s.gripper.hinge_stroke).angle_intervals ||
      table.options.analysis.support_angles != reduction::stroke_angles(table.options.analysis))
    return hinge_models(s);
  std::vector<reduction::HingeModel> out;
  std::vector<int> ids;
  if (s.mechanism)
    for (const auto& h : table.hinges) ids.push_back(h.id);
  else
    ids = {1, 2, 3, 4, 5, 6, 7};
  for (int id : ids) {
    const auto& r = table.response(id);
    if (!r.converged) throw NoConvergence("hinge model: " + r.message);
    out.push_back(reduction::hinge_model_from_fem(r));
  }
  out = width_corrected(s, std::move(out), table.hinges);
  const auto springs = spring_models(s);
  out.insert(out.end(), springs.begin(), springs.end());
  return out;
}

// ---------------------------------------------------------------- blm

study::GraspCheckOptions grasp_check_options(const Study& s, int samples) {
  if (samples < 1 || samples > 100000) throw InputError("grasp_samples", std::to_string(samples), "expected 1..100000 objects");
  study::GraspCheckOptions g;
  g.samples = samples;
  g.sensors = s.chosen_sensors();
  g.direction = s.rank_direction;
  g.control = s.control_options();
  g.seed = s.seed + 1;
  return g;
}

reduction::ComparisonOptions comparison_options(const Study& s, int samples) {
  reduction::ComparisonOptions c;
  c.samples = samples;
  c.seed = s.seed;
  c.sigmas.assign(s.sigma.data(), s.sigma.data() + s.sigma.size());  // the study's prior (thesis: 1 mm each)
  // 60 % to 120 % of the nominal actuator force, as the thesis's validation (12–24 N of 20 N)
  c.actuator_min = 0.6 * s.u_nominal(reduction::actuator_input);
  c.actuator_max = 1.2 * s.u_nominal(reduction::actuator_input);
  return c;
}

BlmStage blm_stage(const Study& s, const BlmStageOptions& o, const HingeTable* hinges) {
  validate(s);
  if (o.samples < 1 || o.samples > 100000) throw InputError("samples", std::to_string(o.samples), "expected 1..100000 objects");
  const auto t0 = std::chrono::steady_clock::now();
  BlmStage b;
  b.mechanism = gripper_mechanism(s, hinges ? hinge_models(s, *hinges) : hinge_models(s));
  const auto plain = frictionless(b.mechanism);
  b.nominal = nominal_grasp(s, plain);
  b.model = linearise_nominal(s, plain, b.nominal);
  b.comparison_options = comparison_options(s, o.samples);
  b.comparison = reduction::compare_blm_with_prbm(plain, b.model, b.nominal, b.comparison_options);
  b.grasp_options = grasp_check_options(s, o.grasp_samples);
  b.grasp = study::check_grasps(b.mechanism, b.model, b.nominal, s.prior(), s.sensors, b.grasp_options);
  b.seconds = seconds_since(t0);
  return b;
}

// ---------------------------------------------------------------- creep

HoldStage hold_stage(const Study& s, reduction::HoldMode mode, const reduction::Mechanism* mechanism) {
  validate(s);
  const auto t0 = std::chrono::steady_clock::now();
  HoldStage h;
  h.mode = mode;
  const reduction::Mechanism m = frictionless(mechanism ? *mechanism : gripper_mechanism(s));
  if (s.gripper.friction > 0.0)
    h.friction_note = fmt::format(
        "gripper.friction = {:g} is left out here: the hold integrates the frictionless PRBM (stick–slip over time is not modelled) "
        "and the control margins use the BLM, which is frictionless by construction",
        s.gripper.friction);
  h.hold = reduction::hold_grasp(m, s.prony, s.x_bar, s.u_nominal, mode, creep_table_times());
  const auto ids = s.chosen_sensors();
  for (double time : {0.0, 10.0, 60.0, 3600.0}) {
    const double g = s.prony.relaxation(time);
    const auto mt = reduction::relaxed(m, g);
    const auto e = reduction::solve_equilibrium(mt, s.x_bar, s.u_nominal);
    if (!e.converged) throw NoConvergence(fmt::format("creep hold: the relaxed grasp at {:g} s has no equilibrium: {}", time, e.message));
    const auto b = reduction::linearise(mt, s.x_bar, s.u_nominal, e, fmt::format("relaxed {:g} s", time));
    const auto post = posterior(b, s, ids);
    h.control.push_back({time, g, blm::solve_control(b, b.x_bar, post.cov, blm::Direction::y, s.control_options())});
  }
  h.seconds = seconds_since(t0);
  return h;
}

CreepFem creep_fem(const Study& s, const CreepFemOptions& o) {
  validate(s);
  const mesh::HingeGeometry& hinge = s.hinge(o.hinge);
  const bool relax = o.held == fem::HeldQuantity::angle;
  if (relax && !(std::abs(o.value) > 0.0 && std::abs(o.value) <= 0.35))
    throw InputError("angle", fmt::format("{:g} deg", o.value * 180 / std::numbers::pi), "expected 0 < |θ| <= 20 deg");
  if (!(o.until > 0.1)) throw InputError("until", fmt::format("{:g} s", o.until), "expected a time > 0.1 s");
  CreepFem c;
  c.options = o;
  const int decades = std::max(1, static_cast<int>(std::ceil(std::log10(o.until / 0.1) - 1e-9)));
  c.times = reduction::log_times(0.1, o.until, 2 * decades + 1);
  const auto law = material_law(s.material);
  const auto t0 = std::chrono::steady_clock::now();
  c.response = o.model == HingeModelKind::solid ? fem::hinge_time_response<3>(hinge, law, s.prony, o.held, o.value, c.times)
                                                : fem::hinge_time_response<2>(hinge, law, s.prony, o.held, o.value, c.times);
  if (!c.response.converged)
    throw NoConvergence(fmt::format("creep fem: {} (reached t = {:g} s)", c.response.message, c.response.time_reached));
  // the reduced spring (IDA) with the FEM's instantaneous secant stiffness, for comparison
  const double k0 = c.response.instantaneous_moment / c.response.instantaneous_angle;
  c.spring =
      (relax ? reduction::hinge_relaxation(k0, s.prony, o.value, c.times) : reduction::hinge_creep(k0, s.prony, o.value, c.times)).values;
  c.seconds = seconds_since(t0);
  return c;
}

const std::vector<double>& creep_table_times() {
  static const std::vector<double> times{10.0, 60.0, 3600.0, 1e5};
  return times;
}

CreepStage creep_stage(const Study& s, const reduction::Mechanism* mechanism, const std::vector<HingeRelaxation>* relaxations) {
  validate(s);
  CreepStage c;
  const auto t0 = std::chrono::steady_clock::now();
  c.relaxations = relaxations ? *relaxations : hinge_relaxations(s, creep_table_times());
  c.relaxation_seconds = seconds_since(t0);
  c.hold = hold_stage(s, reduction::HoldMode::force, mechanism);
  CreepFemOptions f;  // hinge 1 under a held moment of 5 N·mm
  c.fem = creep_fem(s, f);
  return c;
}

// ---------------------------------------------------------------- sensors and control

const blm::SubsetEvaluation* SensorStudy::find(std::vector<int> ids) const {
  std::sort(ids.begin(), ids.end());
  for (const auto& e : all) {
    auto s = e.sensors;
    std::sort(s.begin(), s.end());
    if (s == ids) return &e;
  }
  return nullptr;
}

blm::Posterior posterior(const blm::BlmModel& model, const Study& s, const std::vector<int>& ids,
                         const std::vector<std::pair<int, double>>& readings) {
  const auto sm = blm::make_sensor_model(model, s.sensors, ids);
  if (readings.empty()) return blm::estimate_parameters(s.prior(), sm, Eigen::VectorXd());
  Eigen::VectorXd z = sm.nominal;
  for (const auto& [id, value] : readings) {
    const auto it = std::find(ids.begin(), ids.end(), id);
    z(static_cast<Eigen::Index>(it - ids.begin())) = value;
  }
  return blm::estimate_parameters(s.prior(), sm, z);
}

std::vector<std::vector<int>> thesis_table_viii_sets(const Study& s) {
  const std::vector<std::vector<int>> sets{{2, 3, 10}, {4, 6, 10}, {5, 7, 10}, {8, 9, 10}, {2, 4, 10},
                                           {2, 5, 10}, {2, 8, 10}, {4, 5, 10}, {4, 8, 10}, {5, 8, 10}};
  std::vector<std::vector<int>> out;
  for (const auto& set : sets)
    if (std::all_of(set.begin(), set.end(),
                    [&](int id) { return std::any_of(s.sensors.begin(), s.sensors.end(), [id](const auto& c) { return c.id == id; }); }))
      out.push_back(set);
  return out;
}

SensorStudy sensor_study(const blm::BlmModel& model, const Study& s) {
  validate(s);
  const auto t0 = std::chrono::steady_clock::now();
  SensorStudy r;
  const auto opt = s.selection_options();
  r.all = blm::evaluate_all_subsets(model, s.prior(), s.sensors, opt);
  std::vector<int> start;  // greedy_start = "best": on from the best subset of the exhaustive search's largest size
  if (s.greedy_from_best)
    for (const auto& e : r.all)
      if (static_cast<int>(e.sensors.size()) == s.max_subset_size) {
        start = e.sensors;
        break;
      }
  r.greedy = blm::greedy_selection(model, s.prior(), s.sensors, s.greedy_size, opt, start);
  r.seconds = seconds_since(t0);
  return r;
}

std::vector<int> best_sensor_set(const blm::BlmModel& model, const Study& s, const std::vector<blm::SubsetEvaluation>* all) {
  if (!s.best_sensors.empty()) return s.best_sensors;
  const auto pick = [&](const std::vector<blm::SubsetEvaluation>& ranked) -> std::optional<std::vector<int>> {
    for (const auto& e : ranked)
      if (e.sensors.size() == static_cast<std::size_t>(s.max_subset_size)) return e.sensors;
    return std::nullopt;
  };
  if (all)
    if (auto p = pick(*all)) return *p;
  auto o = s.selection_options();
  o.monte_carlo.samples = 0;
  const auto ranked = blm::evaluate_all_subsets(model, s.prior(), s.sensors, o);
  if (auto p = pick(ranked)) return *p;
  return ranked.front().sensors;
}

ControlCases control_cases(const blm::BlmModel& model, const Study& s, const std::vector<int>& sensors) {
  validate(s);
  return {sensors, blm::control_cases(model, s.prior(), s.sensors, sensors, s.selection_options())};
}

// ---------------------------------------------------------------- the design at a glance

std::optional<double> HingeInUse::margin() const {
  if (!strain || allowable_strain <= 0.0) return std::nullopt;
  return 1.0 - *strain / allowable_strain;
}

std::vector<HingeInUse> hinges_in_use(const BlmStage& b, const HingeTable* table) {
  const reduction::Mechanism& m = b.mechanism;
  std::vector<HingeInUse> out;
  for (std::size_t i = 0; i < m.hinges.size(); ++i) {
    HingeInUse h;
    h.name = m.hinges[i].name;
    h.design = m.hinges[i].model.id;
    h.nominal = reduction::hinge_state(m, b.nominal.q, static_cast<int>(i)).second - m.hinges[i].neutral;
    h.largest = i < b.grasp.hinge_deflection.size() ? b.grasp.hinge_deflection[i] : std::abs(h.nominal);
    h.largest = std::max(h.largest, std::abs(h.nominal));
    if (table) {
      const auto r = std::find_if(table->responses.begin(), table->responses.end(), [&](const auto& x) { return x.id == h.design; });
      // the curve's points at θ ≥ 0, in order (the hinge is symmetric: its −θ half is the mirror image)
      std::vector<std::pair<double, double>> curve;
      if (r != table->responses.end() && r->converged)
        for (const auto& p : r->curve)
          if (p.angle >= 0.0) curve.emplace_back(p.angle, p.design_strain);
      std::sort(curve.begin(), curve.end());
      if (curve.size() >= 2 && h.largest <= curve.back().first * (1.0 + 1e-9)) {
        auto hi = std::lower_bound(curve.begin(), curve.end(), std::make_pair(h.largest, -1e300));
        if (hi == curve.begin()) ++hi;
        if (hi == curve.end()) --hi;
        const auto lo = hi - 1;
        const double t = (h.largest - lo->first) / (hi->first - lo->first);
        h.strain = lo->second + t * (hi->second - lo->second);
        h.allowable_strain = table->options.analysis.allowable_strain;
      }
    }
    out.push_back(h);
  }
  return out;
}

std::vector<HingeSummary> hinge_summaries(const HingeTable& table) {
  std::vector<HingeSummary> out;
  for (const auto& r : table.responses) {
    if (r.curve.empty()) continue;
    HingeSummary h;
    h.id = r.id;
    h.stiffness = r.small_angle_stiffness;
    h.stroke = table.options.analysis.max_angle;
    for (const auto& p : r.curve) {
      h.strain = std::max(h.strain, p.design_strain);
      h.peak_strain = std::max(h.peak_strain, p.max_principal_strain);
    }
    h.allowable_strain = table.options.analysis.allowable_strain;
    h.strain_margin = 1.0 - h.strain / h.allowable_strain;
    out.push_back(h);
  }
  return out;
}

std::optional<int> least_margin_hinge(const std::vector<HingeSummary>& hinges) {
  const auto it =
      std::min_element(hinges.begin(), hinges.end(), [](const auto& a, const auto& b) { return a.strain_margin < b.strain_margin; });
  if (it == hinges.end()) return std::nullopt;
  return it->id;
}

DesignSummary design_summary(const Study& s, const HingeTable* hinges, const BlmStage* blm, const blm::BlmModel* control_model,
                             const HoldStage* hold) {
  DesignSummary d;
  if (hinges) {
    d.hinges = hinge_summaries(*hinges);
    d.least_margin_hinge = least_margin_hinge(d.hinges);
  }
  if (blm) d.grasp = blm->grasp;
  d.sensors = s.chosen_sensors();
  if (control_model) {
    const auto post = posterior(*control_model, s, d.sensors);
    d.pull_out = blm::solve_control(*control_model, control_model->x_bar, post.cov, s.rank_direction, s.control_options());
    if (d.pull_out->status == blm::ControlStatus::feasible)
      d.acceleration = blm::acceleration(d.pull_out->external_force, s.mass, s.safety_factor);
  }
  if (hold && hold->control.size() >= 2) {
    const auto& first = hold->control.front().control;
    const auto& last = hold->control.back().control;
    if (first.status == blm::ControlStatus::feasible && last.status == blm::ControlStatus::feasible && first.external_force > 0.0) {
      d.creep_loss = 1.0 - last.external_force / first.external_force;
      d.hold_time = hold->control.back().time;
    }
  }
  return d;
}

}  // namespace flexgrip::study
