#include "app/creep_commands.hpp"
#include "app/fem_commands.hpp"

#include "app/prbm_commands.hpp"
#include "app/table.hpp"
#include "blm/control_law.hpp"
#include "blm/sensor_selection.hpp"
#include "fem/hinge_analysis.hpp"
#include "fem/hinge_viscoelastic.hpp"
#include "fem/material/neo_hookean.hpp"
#include "fem/threads.hpp"
#include "mesh/mesh_io.hpp"
#include "reduction/gripper_hold.hpp"
#include "reduction/viscoelastic_hinge.hpp"
#include "study/models.hpp"
#include "study/stages.hpp"
#include "study/units.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace flexgrip::app {

using nlohmann::json;

Report creep_table_report(const study::Study& study, const std::vector<study::HingeRelaxation>& rel, double seconds) {
  std::ostringstream md;
  md << fmt::format(
      "# Hinge relaxation — each hinge's viscoelastic spring, fitted to its 2-D viscoelastic FEM relaxation, "
      "integrated with SUNDIALS IDA\n\n"
      "Material Prony series ({}): g∞ = {:.3f}; τ = ",
      study.prony_source == "assumed" ? "ASSUMED — no public PA2200 data exist; fit your own with `flexgrip creep fit`"
                                      : study.prony_source,
      study.prony.long_term());
  for (std::size_t i = 0; i < study.prony.times.size(); ++i)
    md << fmt::format("{}{:g} s ({:.3f})", i ? ", " : "", study.prony.times[i], study.prony.weights[i]);
  md << "\n\n";
  const auto& fem_times = rel.front().spring.fem_times;
  md << fmt::format(
      "The FEM holds each hinge at {:.3f}° from t = 0⁺ and records M(t)/θ at {} times from {:g} s to {:g} s; the spring is\n"
      "K∞ + Σ K_i exp(−t/τ_i), fitted by NNLS with one τ per decade (`flexgrip creep fit`).\n\n",
      1e-3 * 180.0 / std::numbers::pi, fem_times.size(), fem_times.front(), fem_times.back());
  Table t({"hinge", "K(0 s) [N·m/rad]", "K(10 s)", "K(60 s)", "K(1 h)", "K(1e5 s)", "K(1 h)/K(0)", "K∞ [N·m/rad]", "fit RMS [% of K0]",
           "FEM steps"});
  json j = json::array();
  for (const auto& h : rel) {
    std::vector<std::string> row{std::to_string(h.id)};
    for (double k : h.stiffness) row.push_back(fmt::format("{:.4f}", k));
    row.push_back(fmt::format("{:.3f}", h.stiffness[3] / h.stiffness[0]));  // 1 h = times[3] after the prepended 0 s
    row.push_back(fmt::format("{:.4f}", h.spring.k0 * h.spring.series.long_term()));
    row.push_back(fmt::format("{:.2e}", 100 * h.spring.rms_residual / h.spring.k0));
    row.push_back(std::to_string(h.spring.time_steps));
    t.add_row(row);
    j.push_back({{"id", h.id},
                 {"times", h.times},
                 {"stiffness", h.stiffness},
                 {"spring",
                  {{"k0", h.spring.k0},
                   {"times", h.spring.series.times},
                   {"weights", h.spring.series.weights},
                   {"long_term", h.spring.series.long_term()},
                   {"rms_residual", h.spring.rms_residual}}},
                 {"fem", {{"times", h.spring.fem_times}, {"stiffness", h.spring.fem_stiffness}}}});
  }
  md << t.markdown() << fmt::format("\n{} hinges in {:.2f} s.\n", rel.size(), seconds);
  const json doc = {{"prony", {{"source", study.prony_source}, {"times", study.prony.times}, {"weights", study.prony.weights}}},
                    {"units", {{"times", "s"}, {"stiffness", "N*m/rad"}}},
                    {"hinges", j}};
  return {md.str(), doc.dump(2)};
}

namespace {

ExitCode creep_fit(Context& ctx, const CreepArgs& a) {
  if (a.relaxation.empty() == a.creep.empty())
    throw std::invalid_argument(a.relaxation.empty() ? "creep fit: --relaxation or --creep: missing; expected a CSV of time [s], "
                                                       "relaxation modulus (--relaxation) or creep compliance (--creep)"
                                                     : "creep fit: --relaxation and --creep: both given; expected one of them");
  const bool creep = !a.creep.empty();
  const std::string& path = creep ? a.creep : a.relaxation;
  const char* what = creep ? "creep compliance" : "relaxation modulus";
  const auto [t, v] = study::parse_curve_csv(study::read_input_file(path, std::string(what) + " data"), path, what);
  const auto f = with_option_names([&] { return creep ? fem::fit_creep(t, v, a.per_decade) : fem::fit_relaxation(t, v, a.per_decade); },
                                   {{"per_decade", "--per-decade"}});
  std::ostringstream o;
  const double scale = creep ? v.front() : f.instantaneous;  // residuals relative to the data
  o << fmt::format(
      "# Prony series fitted to {} {} ({} points, {:g} s to {:g} s): E0 = {:.6g}{}, RMS residual {:.3g} ({:.3f} % of "
      "the first value), max {:.3g}\n",
      creep ? "creep data" : "relaxation data", path, t.size(), t.front(), t.back(), f.instantaneous,
      creep ? " (1/J0, inverse of the data's unit; converted exactly from the fitted Kelvin chain)" : "", f.rms_residual,
      100 * f.rms_residual / scale, f.max_residual);
  o << "[creep]\nsource = \"" << path << "\"\ntimes = { unit = \"s\", values = [";
  for (std::size_t i = 0; i < f.series.times.size(); ++i) o << (i ? ", " : "") << fmt::format("{:.6g}", f.series.times[i]);
  o << "] }\nweights = [";
  for (std::size_t i = 0; i < f.series.weights.size(); ++i) o << (i ? ", " : "") << fmt::format("{:.6g}", f.series.weights[i]);
  o << "]\n";
  const json j = {{"data", creep ? "creep" : "relaxation"}, {"times", f.series.times},           {"weights", f.series.weights},
                  {"instantaneous", f.instantaneous},       {"long_term", f.series.long_term()}, {"rms_residual", f.rms_residual},
                  {"max_residual", f.max_residual}};
  ctx.out << (ctx.global.json ? j.dump(2) + "\n" : o.str());
  write_outputs(ctx, {{"prony.toml", o.str()}, {"prony.json", j.dump(2) + "\n"}});  // a TOML snippet, not Markdown
  return ExitCode::ok;
}

using Files = std::vector<std::pair<std::string, std::string>>;

/// The deformed hinge of a creep FEM at 0⁺ and at each time, as .vtu files and the .pvd that
/// lists them with their times (ParaView plays it as a time series).
Files creep_series_files(const study::Study& study, const study::CreepFem& c, bool binary) {
  const auto& h = *std::find_if(study.hinges.begin(), study.hinges.end(), [&](const auto& g) { return g.id == c.options.hinge; });
  const bool solid = c.options.model == study::HingeModelKind::solid;
  const fem::HingeAnalysisOptions analysis = fem::ViscoelasticHingeOptions{}.analysis;  // what study::creep_fem solves on
  const std::string stem = fmt::format("hinge{}_{}_creep", h.id, solid ? "3d" : "2d");
  const auto encoding = binary ? mesh::VtuEncoding::binary : mesh::VtuEncoding::ascii;
  Files files;
  std::vector<mesh::SeriesStep> steps;
  const auto add = [&](double time, const Eigen::VectorXd& u) {
    const std::string name = fmt::format("{}_{:03d}.vtu", stem, steps.size());
    files.emplace_back(name, hinge_vtu(h, solid, analysis, u, {}, encoding));
    steps.push_back({time, name});
  };
  add(0.0, c.response.instantaneous_displacement);
  for (std::size_t k = 0; k < c.response.displacements.size(); ++k) add(c.response.times[k], c.response.displacements[k]);
  files.emplace_back(stem + ".pvd", mesh::to_pvd(steps));
  return files;
}

ExitCode creep_fem(Context& ctx, const CreepArgs& a) {
  if (a.angle.empty() == a.moment.empty())
    throw InputError(a.angle.empty() ? "creep fem: --angle or --moment: missing; expected a held rotation (relaxation, e.g. "
                                       "5deg) or a held moment (creep, e.g. \"10 N*mm\")"
                                     : "creep fem: --angle and --moment: both given; expected one of them");
  if (a.model != "2d" && a.model != "3d") throw InputError("--model", "\"" + a.model + "\"", "expected 2d or 3d");
  study::CreepFemOptions o;
  o.hinge = a.hinge;
  o.held = a.angle.empty() ? fem::HeldQuantity::moment : fem::HeldQuantity::angle;
  o.value = a.angle.empty() ? study::parse_quantity(a.moment, study::Dimension::moment, "--moment")
                            : study::parse_quantity(a.angle, study::Dimension::angle, "--angle");
  o.model = a.model == "3d" ? study::HingeModelKind::solid : study::HingeModelKind::plane;
  o.until = study::parse_quantity(a.until, study::Dimension::time, "--until");
  if (a.vtu && ctx.global.out_dir.empty()) throw std::invalid_argument("--vtu: needs --out DIR for the .vtu files");
  if (a.vtu_binary && !a.vtu) throw std::invalid_argument("--vtu-binary: needs --vtu");
  const auto c =
      with_option_names([&] { return study::creep_fem(ctx.study, o); }, {{"hinge", "--hinge"}, {"angle", "--angle"}, {"until", "--until"}});
  const auto r = creep_fem_report(ctx.study, c);
  report(ctx, "creep_fem", r.markdown, r.json, a.vtu ? creep_series_files(ctx.study, c, a.vtu_binary) : Files{});
  return ExitCode::ok;
}

}  // namespace

Report creep_fem_report(const study::Study& study, const study::CreepFem& c) {
  const bool relax = c.options.held == fem::HeldQuantity::angle;
  const double value = c.options.value;
  const auto& r = c.response;
  const auto& times = c.times;
  const double seconds = c.seconds;
  const std::string model = c.options.model == study::HingeModelKind::solid ? "3d" : "2d";
  const int hinge = c.options.hinge;
  std::ostringstream md;
  md << fmt::format(
      "# Hinge {} {} — {} viscoelastic FEM ({} DOFs) against the reduced spring (SUNDIALS IDA)\n\n"
      "Held {} from t = 0⁺; Prony series {}. θ(0⁺) = {:.4f}°, M(0⁺) = {:.5g} N·mm. {} time steps ({} rejected), {} Newton "
      "iterations, {:.2f} s.\n\n",
      hinge, relax ? "relaxation" : "creep", model == "3d" ? "3-D T10" : "2-D T6", r.dofs,
      relax ? fmt::format("rotation {:g}°", value * 180 / std::numbers::pi) : fmt::format("moment {:g} N·mm", value * 1e3),
      study.prony_source == "assumed" ? "ASSUMED (no public PA2200 data)" : study.prony_source,
      r.instantaneous_angle * 180 / std::numbers::pi, r.instantaneous_moment * 1e3, r.time_steps, r.rejected_steps, r.newton_iterations,
      seconds);
  Table t({"time [s]", relax ? "M FEM [N·mm]" : "θ FEM [deg]", relax ? "M spring [N·mm]" : "θ spring [deg]", "FEM/spring − 1",
           relax ? "M/M(0⁺)" : "θ/θ(0⁺)"});
  json rows = json::array();
  double worst = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double fe = relax ? r.moments[k] : r.angles[k], red = c.spring[k];
    const double shown = relax ? 1e3 : 180 / std::numbers::pi;
    worst = std::max(worst, std::abs(fe / red - 1.0));
    t.add_row({fmt::format("{:g}", times[k]), fmt::format("{:.5f}", fe * shown), fmt::format("{:.5f}", red * shown),
               fmt::format("{:+.2e}", fe / red - 1.0),
               fmt::format("{:.4f}", relax ? fe / r.instantaneous_moment : fe / r.instantaneous_angle)});
    rows.push_back({{"time", times[k]}, {"angle", r.angles[k]}, {"moment", r.moments[k]}, {"spring", red}});
  }
  md << t.markdown()
     << fmt::format("\nLargest |FEM/spring − 1| = {:.2e}{}.\n", worst,
                    relax ? "" : " (the spring is linear: beyond a few degrees the FEM's geometric nonlinearity shows)");
  const json doc = {{"hinge", hinge},
                    {"held", relax ? "angle" : "moment"},
                    {"value", value},
                    {"model", model},
                    {"units", {{"time", "s"}, {"angle", "rad"}, {"moment", "N*m"}}},
                    {"instantaneous_angle", r.instantaneous_angle},
                    {"instantaneous_moment", r.instantaneous_moment},
                    {"dofs", r.dofs},
                    {"time_steps", r.time_steps},
                    {"newton_iterations", r.newton_iterations},
                    {"seconds", seconds},
                    {"curve", rows}};
  return {md.str(), doc.dump(2)};
}

namespace {

ExitCode creep_hold(Context& ctx, const CreepArgs& a) {
  if (a.mode != "force" && a.mode != "position")
    throw InputError("--mode", "\"" + a.mode + "\"", "expected force (actuator force held) or position (slider held)");
  const auto r =
      hold_report(ctx.study, study::hold_stage(ctx.study, a.mode == "force" ? reduction::HoldMode::force : reduction::HoldMode::position));
  report(ctx, "hold", r.markdown, r.json);
  return ExitCode::ok;
}

}  // namespace

Report hold_report(const study::Study& study, const study::HoldStage& h) {
  const auto& hold = h.hold;
  const bool force = h.mode == reduction::HoldMode::force;
  const double seconds = h.seconds;
  std::ostringstream md;
  md << fmt::format(
      "# The gripper holding the nominal object at {} (PRBM with quasi-linear viscoelastic hinges, SUNDIALS IDA)\n\n"
      "Prony series: {}. {} IDA steps, {} residuals, {} Jacobians, {:.3f} s.\n\n",
      force ? fmt::format("constant actuator force {:g} N", study.u_nominal(2)) : "constant actuator position",
      study.prony_source == "assumed" ? "ASSUMED (no public PA2200 data)" : study.prony_source, hold.steps, hold.residual_evaluations,
      hold.jacobian_evaluations, seconds);
  // the thesis gripper's layout adds its slider (sensor 1) and palm (sensor 10) readings
  const bool thesis_sensors = !hold.states.empty() && hold.states.front().sensor_readings.size() >= 10;
  const auto contacts = hold.states.empty() ? Eigen::Index{0} : hold.states.front().contact_forces.size();
  std::vector<std::string> header{"time [s]"};
  for (Eigen::Index i = 1; i <= contacts; ++i) header.push_back(fmt::format("f{} [N]", i));
  header.push_back("actuator [N]");
  if (thesis_sensors) header.insert(header.end(), {"slider [mm]", "palm sensor [N]"});
  Table t(header);
  json states = json::array();
  for (const auto& st : hold.states) {
    std::vector<std::string> row{fmt::format("{:g}", st.time)};
    for (Eigen::Index i = 0; i < contacts; ++i) row.push_back(fmt::format("{:.3f}", st.contact_forces(i)));
    row.push_back(fmt::format("{:.3f}", st.actuator_force));
    if (thesis_sensors)
      row.insert(row.end(), {fmt::format("{:.3f}", 1e3 * st.sensor_readings(0)), fmt::format("{:.3f}", st.sensor_readings(9))});
    t.add_row(row);
    states.push_back(
        {{"time", st.time},
         {"contact_forces", std::vector<double>(st.contact_forces.data(), st.contact_forces.data() + st.contact_forces.size())},
         {"sensor_readings", std::vector<double>(st.sensor_readings.data(), st.sensor_readings.data() + st.sensor_readings.size())},
         {"actuator_force", st.actuator_force}});
  }
  md << t.markdown() << "\n";
  // the control law on the BLM of the relaxed gripper at t
  Table c({"after", "g(t)", "f_e,y [N]", "at f_a [N]", "active constraints"});
  json control = json::array();
  for (const auto& row : h.control) {
    const auto& r = row.control;
    std::string active;
    for (const auto& k : r.active) active += (active.empty() ? "" : ", ") + blm::to_string(k);
    c.add_row({fmt::format("{:g} s", row.time), fmt::format("{:.3f}", row.relaxation),
               r.status == blm::ControlStatus::feasible ? fmt::format("{:.3f}", r.external_force) : "infeasible",
               fmt::format("{:.2f}", r.actuator_force), active});
    control.push_back({{"time", row.time},
                       {"relaxation", row.relaxation},
                       {"feasible", r.status == blm::ControlStatus::feasible},
                       {"external_force", r.external_force},
                       {"actuator_force", r.actuator_force}});
  }
  md << "## The control law on the BLM of the gripper after a hold (hinges relaxed to g(t)·K)\n\n" << c.markdown();
  if (!h.friction_note.empty()) md << "\nNote: " << h.friction_note << ".\n";
  const json doc = {{"mode", force ? "force" : "position"},
                    {"states", states},
                    {"control", control},
                    {"ida_steps", hold.steps},
                    {"friction_note", h.friction_note}};
  return {md.str(), doc.dump(2)};
}

ExitCode run_creep(Context& ctx, const CreepArgs& a) {
  if (a.action.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto rel = study::hinge_relaxations(ctx.study, study::creep_table_times());
    const auto r = creep_table_report(ctx.study, rel, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    report(ctx, "creep", r.markdown, r.json);
    return ExitCode::ok;
  }
  if (a.action == "hold") return creep_hold(ctx, a);
  if (a.action == "fit") return creep_fit(ctx, a);
  if (a.action == "fem") return creep_fem(ctx, a);
  throw std::invalid_argument("creep: \"" + a.action + "\" is not valid; expected nothing (the hinge table), fit, hold or fem");
}

}  // namespace flexgrip::app
