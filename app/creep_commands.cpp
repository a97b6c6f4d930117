#include "app/creep_commands.hpp"

#include "app/table.hpp"
#include "fem/hinge_analysis.hpp"
#include "fem/material/neo_hookean.hpp"
#include "fem/threads.hpp"
#include "app/prbm_commands.hpp"
#include "blm/control_law.hpp"
#include "blm/sensor_selection.hpp"
#include "reduction/gripper_hold.hpp"
#include "reduction/viscoelastic_hinge.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <sstream>

namespace flexgrip::app {

using nlohmann::json;

std::vector<HingeRelaxation> hinge_relaxations(const Study& s, const std::vector<double>& times) {
  fem::HingeAnalysisOptions o;
  o.angle_intervals = 0;  // K0 only: relaxation at small angles is linear viscoelastic
  o.support_angles = {};
  const auto law = std::make_shared<fem::NeoHookean>(fem::lame_parameters(s.material.youngs_modulus, s.material.poisson_ratio));
  const auto fe = fem::analyse_hinges<2>(s.hinges, law, s.material.youngs_modulus, s.material.poisson_ratio, o, fem::default_solve_threads());
  std::vector<HingeRelaxation> out;
  const double angle = 1e-3;  // rad: the small-angle stiffness's regime
  for (const auto& r : fe) {
    const auto c = reduction::hinge_relaxation(r.small_angle_stiffness, s.prony, angle, times);
    HingeRelaxation h;
    h.id = r.id;
    h.times = {0.0};  // t = 0⁺: the instantaneous (glassy) stiffness, the FEM's K0
    h.stiffness = {r.small_angle_stiffness};
    h.times.insert(h.times.end(), times.begin(), times.end());
    for (double m : c.values) h.stiffness.push_back(m / angle);
    out.push_back(h);
  }
  return out;
}

namespace {

ExitCode creep_table(Context& ctx) {
  const std::vector<double> times{10.0, 60.0, 3600.0, 1e5};
  const auto t0 = std::chrono::steady_clock::now();
  const auto rel = hinge_relaxations(ctx.study, times);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream md;
  md << fmt::format("# Hinge relaxation — small-angle stiffness over time (2-D FEM K0 × Prony series, SUNDIALS IDA)\n\n"
                    "Prony series ({}): g∞ = {:.3f}; τ = ",
                    ctx.study.prony_source == "assumed" ? "ASSUMED — no public PA2200 data exist; fit your own with `flexgrip creep fit`"
                                                        : ctx.study.prony_source,
                    ctx.study.prony.long_term());
  for (std::size_t i = 0; i < ctx.study.prony.times.size(); ++i)
    md << fmt::format("{}{:g} s ({:.3f})", i ? ", " : "", ctx.study.prony.times[i], ctx.study.prony.weights[i]);
  md << "\n\n";
  Table t({"hinge", "K(0 s) [N·m/rad]", "K(10 s)", "K(60 s)", "K(1 h)", "K(1e5 s)", "K(1 h)/K(0)"});
  json j = json::array();
  for (const auto& h : rel) {
    std::vector<std::string> row{std::to_string(h.id)};
    for (double k : h.stiffness) row.push_back(fmt::format("{:.4f}", k));
    row.push_back(fmt::format("{:.3f}", h.stiffness[3] / h.stiffness[0]));  // 1 h = times[3] after the prepended 0 s
    t.add_row(row);
    j.push_back({{"id", h.id}, {"times", h.times}, {"stiffness", h.stiffness}});
  }
  md << t.markdown() << fmt::format("\n{} hinges in {:.2f} s.\n", rel.size(), seconds);
  const json doc = {{"prony", {{"source", ctx.study.prony_source}, {"times", ctx.study.prony.times}, {"weights", ctx.study.prony.weights}}},
                    {"units", {{"times", "s"}, {"stiffness", "N*m/rad"}}},
                    {"hinges", j}};
  report(ctx, "creep", md.str(), doc.dump(2));
  return ExitCode::ok;
}

ExitCode creep_fit(Context& ctx, const CreepArgs& a) {
  if (a.relaxation.empty()) throw std::invalid_argument("creep fit: --relaxation: missing; expected a CSV of time [s], relaxation modulus");
  std::ifstream in(a.relaxation);
  if (!in) throw IoError(a.relaxation + ": cannot open the relaxation data");
  std::vector<double> t, E;
  std::string line;
  int row = 0;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string a1, a2;
    if (!std::getline(ss, a1, ',') || !std::getline(ss, a2, ',')) {
      if (t.empty()) continue;  // a header
      throw std::invalid_argument(fmt::format("{}:{}: \"{}\" is not valid; expected two comma-separated numbers (time s, modulus)",
                                              a.relaxation, row, line));
    }
    try {
      std::size_t used1 = 0, used2 = 0;
      const double tv = std::stod(a1, &used1), ev = std::stod(a2, &used2);
      t.push_back(tv);
      E.push_back(ev);
    } catch (const std::exception&) {
      if (t.empty()) continue;  // a header line
      throw std::invalid_argument(fmt::format("{}:{}: \"{}\" is not valid; expected two numbers", a.relaxation, row, line));
    }
  }
  const auto f = fem::fit_relaxation(t, E, a.per_decade);
  std::ostringstream o;
  o << fmt::format("# Prony series fitted to {} ({} points, {:g} s to {:g} s): E0 = {:.6g}, RMS residual {:.3g} ({:.3f} % of E0), "
                   "max {:.3g}\n",
                   a.relaxation, t.size(), t.front(), t.back(), f.instantaneous, f.rms_residual, 100 * f.rms_residual / f.instantaneous,
                   f.max_residual);
  o << "[creep]\nsource = \"" << a.relaxation << "\"\ntimes = { unit = \"s\", values = [";
  for (std::size_t i = 0; i < f.series.times.size(); ++i) o << (i ? ", " : "") << fmt::format("{:g}", f.series.times[i]);
  o << "] }\nweights = [";
  for (std::size_t i = 0; i < f.series.weights.size(); ++i) o << (i ? ", " : "") << fmt::format("{:.6g}", f.series.weights[i]);
  o << "]\n";
  const json j = {{"times", f.series.times}, {"weights", f.series.weights}, {"instantaneous", f.instantaneous},
                  {"long_term", f.series.long_term()}, {"rms_residual", f.rms_residual}, {"max_residual", f.max_residual}};
  ctx.out << (ctx.global.json ? j.dump(2) + "\n" : o.str());
  write_outputs(ctx, {{"prony.toml", o.str()}, {"prony.json", j.dump(2) + "\n"}});  // a TOML snippet, not Markdown
  return ExitCode::ok;
}

ExitCode creep_hold(Context& ctx, const CreepArgs& a) {
  if (a.mode != "force" && a.mode != "position")
    throw std::invalid_argument("--mode: \"" + a.mode + "\" is not valid; expected force (actuator force held) or position (slider held)");
  const auto m = study_gripper(ctx.study);
  const std::vector<double> times{10.0, 60.0, 3600.0, 1e5};
  const auto t0 = std::chrono::steady_clock::now();
  const auto hold = reduction::hold_grasp(m, ctx.study.prony, ctx.study.x_bar, ctx.study.u_nominal,
                                          a.mode == "force" ? reduction::HoldMode::force : reduction::HoldMode::position, times);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream md;
  md << fmt::format("# The gripper holding the nominal object at {} (PRBM with quasi-linear viscoelastic hinges, SUNDIALS IDA)\n\n"
                    "Prony series: {}. {} IDA steps, {} residuals, {} Jacobians, {:.3f} s.\n\n",
                    a.mode == "force" ? fmt::format("constant actuator force {:g} N", ctx.study.u_nominal(2)) : "constant actuator position",
                    ctx.study.prony_source == "assumed" ? "ASSUMED (no public PA2200 data)" : ctx.study.prony_source, hold.steps,
                    hold.residual_evaluations, hold.jacobian_evaluations, seconds);
  Table t({"time [s]", "f1 [N]", "f2 [N]", "f3 [N]", "f4 [N]", "f5 [N]", "actuator [N]", "slider [mm]", "palm sensor [N]"});
  json states = json::array();
  for (const auto& st : hold.states) {
    t.add_row({fmt::format("{:g}", st.time), fmt::format("{:.3f}", st.contact_forces(0)), fmt::format("{:.3f}", st.contact_forces(1)),
               fmt::format("{:.3f}", st.contact_forces(2)), fmt::format("{:.3f}", st.contact_forces(3)), fmt::format("{:.3f}", st.contact_forces(4)),
               fmt::format("{:.3f}", st.actuator_force), fmt::format("{:.3f}", 1e3 * st.sensor_readings(0)),
               fmt::format("{:.3f}", st.sensor_readings(9))});
    states.push_back({{"time", st.time},
                      {"contact_forces", std::vector<double>(st.contact_forces.data(), st.contact_forces.data() + 5)},
                      {"sensor_readings", std::vector<double>(st.sensor_readings.data(), st.sensor_readings.data() + st.sensor_readings.size())},
                      {"actuator_force", st.actuator_force}});
  }
  md << t.markdown() << "\n";
  // the control law on the BLM of the relaxed gripper at t
  const std::vector<int> ids = ctx.study.best_sensors.empty() ? std::vector<int>{2, 8, 10} : ctx.study.best_sensors;
  Table c({"after", "g(t)", "f_e,y [N]", "at f_a [N]", "active constraints"});
  json control = json::array();
  for (double time : {0.0, 10.0, 60.0, 3600.0}) {
    const double g = ctx.study.prony.relaxation(time);
    const auto mt = reduction::relaxed(m, g);
    const auto e = reduction::solve_equilibrium(mt, ctx.study.x_bar, ctx.study.u_nominal);
    if (!e.converged) throw std::runtime_error("creep hold: the relaxed grasp at " + fmt::format("{:g}", time) + " s has no equilibrium: " + e.message);
    const auto b = reduction::linearise(mt, ctx.study.x_bar, ctx.study.u_nominal, e, fmt::format("relaxed {:g} s", time));
    const auto sm = blm::make_sensor_model(b, ctx.study.sensors, ids);
    const auto post = blm::estimate_parameters(ctx.study.prior(), sm, Eigen::VectorXd());
    const auto r = blm::solve_control(b, b.x_bar, post.cov, blm::Direction::y, ctx.study.control_options());
    std::string active;
    for (const auto& k : r.active) active += (active.empty() ? "" : ", ") + blm::to_string(k);
    c.add_row({fmt::format("{:g} s", time), fmt::format("{:.3f}", g), r.status == blm::ControlStatus::feasible ? fmt::format("{:.3f}", r.external_force) : "infeasible",
               fmt::format("{:.2f}", r.actuator_force), active});
    control.push_back({{"time", time}, {"relaxation", g}, {"feasible", r.status == blm::ControlStatus::feasible}, {"external_force", r.external_force},
                       {"actuator_force", r.actuator_force}});
  }
  md << "## The control law on the BLM of the gripper after a hold (hinges relaxed to g(t)·K)\n\n" << c.markdown();
  const json doc = {{"mode", a.mode}, {"states", states}, {"control", control}, {"ida_steps", hold.steps}};
  report(ctx, "hold", md.str(), doc.dump(2));
  return ExitCode::ok;
}

}  // namespace

ExitCode run_creep(Context& ctx, const CreepArgs& a) {
  if (a.action.empty()) return creep_table(ctx);
  if (a.action == "hold") return creep_hold(ctx, a);
  if (a.action == "fit") return creep_fit(ctx, a);
  throw std::invalid_argument("creep: \"" + a.action + "\" is not valid; expected nothing (the hinge table), fit or hold");
}

}  // namespace flexgrip::app
