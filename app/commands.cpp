#include "app/commands.hpp"
#include "study/yaml_study.hpp"

#include "app/fem_commands.hpp"
#include "app/inputs.hpp"
#include "app/output_dir.hpp"
#include "app/prbm_commands.hpp"
#include "app/table.hpp"
#include "blm/force_estimate.hpp"
#include "blm/sensor_selection.hpp"
#include "blm/thesis_tables.hpp"
#include "study/dataset_file.hpp"
#include "study/models.hpp"
#include "study/stages.hpp"
#include "study/study_document.hpp"
#include "study/units.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <regex>
#include <sstream>

namespace flexgrip::app {

namespace {

using nlohmann::json;
constexpr double per_mm = 1e3;  // m → mm for display (mesh/ uses mm = 1e-3: a millimetre in m)

/// "x", "y", or the pull-out angle from the x axis ("30°").
std::string direction_text(const blm::ControlResult& r) {
  if (r.angle == blm::angle_of(blm::Direction::x) || r.angle == blm::angle_of(blm::Direction::y)) return blm::to_string(r.direction);
  return fmt::format("{:g}°", r.angle * 180.0 / 3.141592653589793);
}

/// "f1 left proximal": the contact's number and name, as every table labels it.
std::string contact_label(const blm::BlmModel& m, int i) {
  const std::string name = m.contact_name(i);
  const std::string number = "f" + std::to_string(i + 1);
  return name == number ? name : number + " " + name;
}

json vec_json(const Eigen::VectorXd& v) {
  json j = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v(i));
  return j;
}

std::string confidence_text(const study::Study& s) {
  if (s.z_score_override) return fmt::format("s = {:.4g} (given)", *s.z_score_override);
  return fmt::format("s = {:.4g} ({} {:g} %)", s.z_score(), s.confidence_mode == blm::ConfidenceMode::joint ? "joint" : "per-constraint",
                     100 * s.confidence_level);
}

std::string active_text(const blm::ControlResult& r) {
  std::string s;
  for (const auto& c : r.active) s += (s.empty() ? "" : ", ") + blm::to_string(c);
  if (r.at_actuator_limit) s += (s.empty() ? "" : ", ") + std::string("actuator limit");
  return s.empty() ? "none" : s;
}

json control_json(const blm::ControlResult& r, const study::Study& s) {
  json j;
  j["status"] = blm::to_string(r.status);
  j["feasible"] = r.status == blm::ControlStatus::feasible;
  j["direction"] = direction_text(r);
  j["angle_deg"] = r.angle * 180.0 / 3.141592653589793;
  j["external_force"] = r.external_force;
  j["actuator_force"] = r.actuator_force;
  json act = json::array();
  for (const auto& c : r.active) act.push_back(blm::to_string(c));
  j["active_constraints"] = act;
  j["at_actuator_limit"] = r.at_actuator_limit;
  j["min_violation"] = r.min_violation;
  const double a = blm::acceleration(r.external_force, s.mass, s.safety_factor);
  j["acceleration"] = a;
  j["acceleration_g"] = a / blm::standard_gravity;
  j["thesis_acceleration_g"] = blm::thesis_acceleration_g(r.external_force, s.mass, s.safety_factor);
  j["contact_forces"] = vec_json(r.forces);
  j["contact_force_sigma"] = vec_json(r.sigma);
  j["bisection_steps"] = r.iterations;
  return j;
}

std::string control_text(const blm::ControlResult& r, const blm::BlmModel& model, const study::Study& s, const std::vector<int>& sensors) {
  std::ostringstream o;
  const double z = s.z_score();
  o << fmt::format("Control law, external force along {} — sensors {}, {}, f_bound = {:g} N\n\n", direction_text(r), id_list(sensors),
                   confidence_text(s), s.force_bound);
  if (r.status == blm::ControlStatus::infeasible) {
    o << fmt::format("  INFEASIBLE: no actuator force in [{:g}, {:g}] N holds the object even at rest.\n", s.actuator_min, s.actuator_max);
    o << fmt::format("  Least worst-case violation {:.3f} N at f_a = {:.2f} N (binding: {}).\n", r.min_violation, r.actuator_force,
                     active_text(r));
    o << "  Add sensors, lower the confidence, or raise f_bound.\n";
  } else if (r.status == blm::ControlStatus::unbounded) {
    o << "  UNBOUNDED: no contact force depends on this external force (L_f column is zero).\n";
  } else {
    const double a = blm::acceleration(r.external_force, s.mass, s.safety_factor);
    o << fmt::format("  largest external force  f_e,{} = {:.3f} N\n", direction_text(r), r.external_force);
    o << fmt::format("  at actuator force       f_a   = {:.3f} N\n", r.actuator_force);
    o << fmt::format("  active constraints      {}\n", active_text(r));
    o << fmt::format("  acceleration (eq. 15)   a = f_e/(m k) = {:.2f} m/s² = {:.2f} g   (m = {:g} kg, k = {:g})\n", a,
                     a / blm::standard_gravity, s.mass, s.safety_factor);
    o << fmt::format("  thesis Table III reading f_e/(m k² g) = {:.2f} g  (k applied twice; comparison only)\n",
                     blm::thesis_acceleration_g(r.external_force, s.mass, s.safety_factor));
  }
  o << "\n";
  Table t({"contact", "f̂ [N]", "σ [N]", "f̂ − sσ [N]", "f̂ + sσ [N]"});
  for (int i = 0; i < static_cast<int>(r.forces.size()); ++i)
    t.add_row({contact_label(model, i), fixed(r.forces(i), 3), fixed(r.sigma(i), 3), fixed(r.forces(i) - z * r.sigma(i), 3),
               fixed(r.forces(i) + z * r.sigma(i), 3)});
  o << t.markdown();
  return o.str();
}

json subset_json(const blm::SubsetEvaluation& e, const study::Study& s) {
  json j;
  j["sensors"] = e.sensors;
  j["rank"] = e.rank;
  j["eigenvalues_nominal"] = vec_json(e.eigenvalues_nominal);
  j["eigenvalues_at_optimum"] = vec_json(e.eigenvalues_at_optimum);
  if (e.sampled || s.monte_carlo_samples == 0) {
    j["mean_abs_param_error"] = e.mean_abs_param_error;
    j["mean_param_error_norm"] = e.mean_param_error_norm;
    j["mean_abs_force_error"] = vec_json(e.mean_abs_force_error);
  } else {  // beyond the best monte_carlo.subsets: not sampled
    j["mean_abs_param_error"] = nullptr;
    j["mean_param_error_norm"] = nullptr;
    j["mean_abs_force_error"] = nullptr;
  }
  j["control_x"] = control_json(e.control_x, s);
  j["control_y"] = control_json(e.control_y, s);
  return j;
}

std::string fe_cell(const blm::ControlResult& r) {
  return r.status == blm::ControlStatus::feasible ? fixed(r.external_force, 2) : "infeasible";
}
std::string fa_cell(const blm::ControlResult& r) { return r.status == blm::ControlStatus::feasible ? fixed(r.actuator_force, 1) : "—"; }

/// Metrics as rows, subsets as columns (thesis Tables VII/VIII).
Table metrics_table(const std::vector<const blm::SubsetEvaluation*>& cols, bool monte_carlo) {
  std::vector<std::string> header{"metric"};
  for (const auto* e : cols) header.push_back(e->sensors.empty() ? "0 (none)" : id_list(e->sensors));
  Table t(header);
  auto row = [&](const std::string& name, auto&& cell) {
    std::vector<std::string> r{name};
    for (const auto* e : cols) r.push_back(cell(*e));
    t.add_row(r);
  };
  if (monte_carlo) {
    row("mean abs(e_x) [mm]", [](const auto& e) { return fixed(e.mean_abs_param_error * per_mm, 3); });
    row("mean ‖e_x‖ [mm]", [](const auto& e) { return fixed(e.mean_param_error_norm * per_mm, 3); });
  }
  const int contacts = cols.empty() ? 0 : static_cast<int>(cols.front()->eigenvalues_nominal.size());
  for (int k = 0; k < contacts; ++k)
    row(fmt::format("λ{} of P_f at ū [N²]", k + 1), [k](const auto& e) { return sig(e.eigenvalues_nominal(k), 4); });
  if (monte_carlo)
    for (int i = 0; i < contacts; ++i)
      row(fmt::format("mean abs(e_f{}) [N]", i + 1), [i](const auto& e) { return fixed(e.mean_abs_force_error(i), 3); });
  row("f_e,y [N]", [](const auto& e) { return fe_cell(e.control_y); });
  row("f_a (y) [N]", [](const auto& e) { return fa_cell(e.control_y); });
  row("f_e,x [N]", [](const auto& e) { return fe_cell(e.control_x); });
  row("f_a (x) [N]", [](const auto& e) { return fa_cell(e.control_x); });
  return t;
}

Table ranking_table(const std::vector<blm::SubsetEvaluation>& all, std::size_t top) {
  // the three largest eigenvalues of P_f (as many as there are contacts, up to three)
  const int shown = all.empty() ? 0 : std::min(3, static_cast<int>(all.front().eigenvalues_nominal.size()));
  // subsets beyond the study's monte_carlo.subsets carry no Monte-Carlo metrics ("—")
  const bool any_sampled = std::any_of(all.begin(), all.end(), [](const auto& e) { return e.sampled; });
  std::vector<std::string> header{"rank", "sensors", "f_e,y [N]", "f_a [N]", "f_e,x [N]", "f_a [N]"};
  for (int k = 0; k < shown; ++k) header.push_back(fmt::format("λ{} [N²]", k + 1));
  header.insert(header.end(), {"mean abs(e_x) [mm]", "mean ‖e_x‖ [mm]"});
  Table t(header);
  for (std::size_t i = 0; i < all.size() && i < top; ++i) {
    const auto& e = all[i];
    std::vector<std::string> r{std::to_string(e.rank), id_list(e.sensors),   fe_cell(e.control_y),
                               fa_cell(e.control_y),   fe_cell(e.control_x), fa_cell(e.control_x)};
    for (int k = 0; k < shown; ++k) r.push_back(sig(e.eigenvalues_nominal(k), 4));
    r.push_back(e.sampled || !any_sampled ? fixed(e.mean_abs_param_error * per_mm, 3) : "—");
    r.push_back(e.sampled || !any_sampled ? fixed(e.mean_param_error_norm * per_mm, 3) : "—");
    t.add_row(r);
  }
  return t;
}

std::string all_subsets_csv(const std::vector<blm::SubsetEvaluation>& all) {
  const int contacts = all.empty() ? 0 : static_cast<int>(all.front().eigenvalues_nominal.size());
  std::vector<std::string> header{"rank", "sensors"};
  for (int k = 1; k <= contacts; ++k) header.push_back(fmt::format("lambda{}_N2", k));
  header.insert(header.end(), {"mean_abs_param_error_m", "mean_param_error_norm_m"});
  for (int k = 1; k <= contacts; ++k) header.push_back(fmt::format("mean_abs_force_error_{}_N", k));
  header.insert(header.end(),
                {"status_y", "external_force_y_N", "actuator_force_y_N", "status_x", "external_force_x_N", "actuator_force_x_N"});
  Table t(header);
  const bool any_sampled = std::any_of(all.begin(), all.end(), [](const auto& e) { return e.sampled; });
  for (const auto& e : all) {
    std::vector<std::string> r{std::to_string(e.rank), id_list(e.sensors)};
    for (int k = 0; k < contacts; ++k) r.push_back(sig(e.eigenvalues_nominal(k), 8));
    const bool blank = any_sampled && !e.sampled;  // beyond monte_carlo.subsets: empty cells
    r.push_back(blank ? "" : sig(e.mean_abs_param_error, 8));
    r.push_back(blank ? "" : sig(e.mean_param_error_norm, 8));
    for (int k = 0; k < contacts; ++k) r.push_back(blank ? "" : sig(e.mean_abs_force_error(k), 8));
    for (const auto* c : {&e.control_y, &e.control_x}) {
      r.push_back(blm::to_string(c->status));
      r.push_back(sig(c->external_force, 10));
      r.push_back(sig(c->actuator_force, 10));
    }
    t.add_row(r);
  }
  return t.csv();
}

void progress(const Context& ctx, const std::string& what) {
  if (!ctx.global.quiet) ctx.err << "flexgrip: " << what << "\n";
}

blm::Direction parse_direction(const std::string& d, const std::string& option) {
  if (d == "x") return blm::Direction::x;
  if (d == "y") return blm::Direction::y;
  throw std::invalid_argument(option + ": \"" + d + "\" is not valid; expected x or y");
}

using study::SensorStudy;

SensorStudy sensor_study(Context& ctx) {
  progress(ctx, fmt::format("evaluating every subset of up to {} of {} sensors, {} Monte-Carlo objects each", ctx.study.max_subset_size,
                            ctx.study.sensors.size(), ctx.study.monte_carlo_samples));
  SensorStudy s = study::sensor_study(ctx.model, ctx.study);
  progress(ctx, fmt::format("{} subsets and greedy selection to {} sensors in {:.2f} s", s.all.size(), ctx.study.greedy_size, s.seconds));
  return s;
}

std::string sensor_report(const Context& ctx, const SensorStudy& s, std::size_t top, bool mc) {
  std::ostringstream o;
  const study::Study& st = ctx.study;
  o << fmt::format("# Sensor selection — dataset {}, prior σ = {:g} mm, {}, {} Monte-Carlo objects (seed {})\n\n", ctx.model.name,
                   st.sigma.maxCoeff() * per_mm, confidence_text(st), st.monte_carlo_samples, st.seed);
  std::vector<const blm::SubsetEvaluation*> singles{s.find({})};
  for (const auto& c : st.sensors)
    if (const auto* e = s.find({c.id})) singles.push_back(e);
  o << "## Single sensors (thesis Table VII layout)\n\n" << metrics_table(singles, mc).markdown() << "\n";
  std::vector<const blm::SubsetEvaluation*> combos;
  for (const auto& set : study::thesis_table_viii_sets(st))
    if (const auto* e = s.find(set)) combos.push_back(e);
  if (!combos.empty()) o << "## The thesis's sensor combinations (Table VIII layout)\n\n" << metrics_table(combos, mc).markdown() << "\n";
  o << fmt::format("## Ranking by f_e,{} (top {} of {})\n\n", blm::to_string(st.rank_direction), std::min(top, s.all.size()), s.all.size())
    << ranking_table(s.all, top).markdown() << "\n";
  o << "## Greedy forward selection\n\n";
  Table g({"size", "sensors", "f_e,y [N]", "f_a [N]", "f_e,x [N]", "f_a [N]", "λ1 [N²]"});
  for (const auto& e : s.greedy)
    g.add_row({std::to_string(e.sensors.size()), id_list(e.sensors), fe_cell(e.control_y), fa_cell(e.control_y), fe_cell(e.control_x),
               fa_cell(e.control_x), sig(e.eigenvalues_nominal(0), 4)});
  o << g.markdown();
  return o.str();
}

json sensor_json(const Context& ctx, const SensorStudy& s) {
  json j;
  j["dataset"] = ctx.model.name;
  j["z_score"] = ctx.study.z_score();
  j["monte_carlo_samples"] = ctx.study.monte_carlo_samples;
  j["seed"] = ctx.study.seed;
  j["units"] = {{"eigenvalues_nominal", "N^2"}, {"mean_abs_param_error", "m"}, {"mean_param_error_norm", "m"},
                {"mean_abs_force_error", "N"},  {"external_force", "N"},       {"actuator_force", "N"},
                {"acceleration", "m/s^2"}};
  j["subsets"] = json::array();
  for (const auto& e : s.all) j["subsets"].push_back(subset_json(e, ctx.study));
  j["greedy"] = json::array();
  for (const auto& e : s.greedy) j["greedy"].push_back(subset_json(e, ctx.study));
  return j;
}

void apply_confidence_overrides(study::Study& s, std::optional<double> z, std::optional<double> level, bool joint) {
  if (z && level) throw std::invalid_argument("--z-score and --confidence: give one of them, not both");
  if (z) {
    if (!(*z >= 0.0) || !std::isfinite(*z))
      throw std::invalid_argument("--z-score: " + fmt::format("{:g}", *z) + " is not valid; expected a number >= 0");
    s.z_score_override = *z;
  }
  if (level) {
    if (!(*level >= 0.5 && *level < 1.0))
      throw std::invalid_argument("--confidence: " + fmt::format("{:g}", *level) + " is not valid; expected a value in [0.5, 1)");
    s.confidence_level = *level;
    s.z_score_override.reset();
  }
  if (joint) {
    s.confidence_mode = blm::ConfidenceMode::joint;
    s.z_score_override.reset();
  }
}

}  // namespace

void write_outputs(Context& ctx, const std::vector<std::pair<std::string, std::string>>& files) {
  if (ctx.global.out_dir.empty()) return;
  for (const auto& [name, content] : files) {
    const auto ext = std::filesystem::path(name).extension();
    if (ext == ".md" || ext == ".json" || ext == ".csv") check_finite_output(name, content);
  }
  OutputDir dir(ctx.global.out_dir);
  for (const auto& [name, content] : files) dir.write(name, content);
  dir.commit();
  progress(ctx, fmt::format("wrote {} file(s) to {}", files.size(), ctx.global.out_dir));
}

void check_finite_output(const std::string& what, const std::string& text) {
  // fmt writes "inf", "-inf", "nan", "-nan". (nlohmann_json writes a non-finite double as null,
  // which JSON outputs also use for "none", e.g. an allowable-strain angle not reached; each JSON
  // result has a text twin that shows the number.)
  static const std::regex word(R"((^|[^A-Za-z_])-?(inf|nan)($|[^A-Za-z_]))");
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (std::regex_search(line, word))
      throw NoConvergence(fmt::format("{}: the result holds a number that is not finite, nothing written: {}", what, one_line(line)));
}

void report(Context& ctx, const std::string& stem, const std::string& text, const std::string& json_text,
            const std::vector<std::pair<std::string, std::string>>& extra) {
  // checked here, not only as stdout leaves: a command writes its own files (a calibrated study)
  // after its report, and none may be written for a result that is not finite
  check_finite_output("stdout", ctx.global.json ? json_text : text);
  ctx.out << (ctx.global.json ? json_text + "\n" : text);
  std::vector<std::pair<std::string, std::string>> files{{stem + ".md", text}, {stem + ".json", json_text + "\n"}};
  files.insert(files.end(), extra.begin(), extra.end());
  write_outputs(ctx, files);
}

std::string study_text(const GlobalOptions& g) {
  if (g.sets.empty())
    return g.study_path.empty() ? std::string(study::default_study_text()) : study::read_input_file(g.study_path, "a study (TOML or YAML)");
  return study::with_overrides(study::study_toml_text(g.study_path), study::study_source(g.study_path), g.sets);
}

bool study_text_is_yaml(const GlobalOptions& g) { return g.sets.empty() && study::is_yaml_path(g.study_path); }

Context make_context(const GlobalOptions& g, std::ostream& out, std::ostream& err, bool with_model) {
  study::Study study =
      g.sets.empty() ? study::load_study(g.study_path) : study::parse_study(study_text(g), study::study_source(g.study_path));
  if (!with_model) {
    for (const auto& u : study.unused) err << "flexgrip: warning: " << one_line(u) << "\n";
    return Context{g, std::move(study), blm::BlmModel{}, out, err, ""};
  }
  std::string dataset_warning;
  blm::BlmModel model = study::resolve_dataset(study, g.dataset, dataset_warning);
  if (!dataset_warning.empty()) err << "flexgrip: warning: " << one_line(dataset_warning) << "\n";
  for (const auto& u : study.unused) err << "flexgrip: warning: " << one_line(u) << "\n";
  const std::string dataset = model.name;
  study::check_sensors(study, model);
  const double dx = (study.x_bar - model.x_bar).cwiseAbs().maxCoeff();
  if (dx > 1e-9)
    throw std::invalid_argument(study.source + ": object.x_bar differs from the linearisation point of dataset '" + model.name +
                                "' by up to " + fmt::format("{:g}", dx * per_mm) +
                                " mm; a BLM holds only at its own x̄ (regenerate the dataset for a new object)");
  const double du = (study.u_nominal - model.u_bar).cwiseAbs().maxCoeff();
  if (du > 1e-9)
    throw std::invalid_argument(study.source + ": inputs.nominal differs from the dataset '" + model.name + "' ū by up to " +
                                fmt::format("{:g}", du) + " N; a BLM holds only at its own ū");
  return Context{g, std::move(study), std::move(model), out, err, dataset_warning};
}

ExitCode run_config(std::ostream& out, bool yaml, const std::vector<std::string>& sets, bool json) {
  // with --set: the default study with the overrides written in place (checked as a study first)
  const std::string text = study::with_overrides(std::string(study::default_study_text()), "<default>", sets);
  if (!sets.empty()) (void)study::parse_study(text, "<default>");
  if (json)  // the study file's tables as JSON, every value as written (quantities with their units)
    out << toml::json_formatter{toml::parse(std::string_view(text), std::string_view("<default>"))} << "\n";
  else if (yaml)
    out << "# flexgrip's default study (the thesis gripper) in YAML; docs/input-format.md explains every key\n"
        << study::yaml_from_toml(text);
  else
    out << text;
  return ExitCode::ok;
}

std::vector<std::pair<std::string, std::string>> sensor_files(const Context& ctx, const study::SensorStudy& s, std::size_t top) {
  const bool mc = ctx.study.monte_carlo_samples > 0;
  return {{"sensors.md", sensor_report(ctx, s, top, mc)},
          {"sensors.json", sensor_json(ctx, s).dump(2) + "\n"},
          {"sensors.csv", all_subsets_csv(s.all)}};
}

ExitCode run_sensors(Context& ctx, const SensorsArgs& a) {
  study::Study& st = ctx.study;
  if (a.samples) {
    if (*a.samples < 0 || *a.samples > blm::max_monte_carlo_samples)
      throw InputError("--samples", std::to_string(*a.samples), "expected 0.." + std::to_string(blm::max_monte_carlo_samples));
    st.monte_carlo_samples = *a.samples;
  }
  if (a.seed) st.seed = *a.seed;
  if (a.rank) st.rank_direction = parse_direction(*a.rank, "--rank");
  const int n = static_cast<int>(st.sensors.size());
  if (a.max_size) {
    if (*a.max_size < 1 || *a.max_size > n)
      throw std::invalid_argument("--max-size: " + std::to_string(*a.max_size) + " is not valid; expected 1.." + std::to_string(n));
    st.max_subset_size = *a.max_size;
  }
  if (a.greedy) {
    if (*a.greedy < 1 || *a.greedy > n)
      throw std::invalid_argument("--greedy: " + std::to_string(*a.greedy) + " is not valid; expected 1.." + std::to_string(n));
    st.greedy_size = *a.greedy;
  }
  const std::size_t top = a.top ? static_cast<std::size_t>(std::max(1, *a.top)) : 20;
  const auto opt = st.selection_options();
  const bool mc = st.monte_carlo_samples > 0;

  if (a.sensors) {
    const auto ids = parse_sensor_list(*a.sensors, "--sensors", ctx.study.sensors);
    const auto samples = blm::draw_samples(st.prior(), ctx.model.sensor_count(), opt.monte_carlo);
    const auto none = blm::evaluate_subset(ctx.model, st.prior(), st.sensors, {}, samples, opt);
    const auto e = blm::evaluate_subset(ctx.model, st.prior(), st.sensors, ids, samples, opt);
    if (ctx.global.json) {
      json j;
      j["subsets"] = json::array({subset_json(none, st), subset_json(e, st)});
      ctx.out << j.dump(2) << "\n";
    } else {
      ctx.out << fmt::format("# Sensors {} against no sensor — dataset {}, {}, {} Monte-Carlo objects\n\n", id_list(ids), ctx.model.name,
                             confidence_text(st), st.monte_carlo_samples)
              << metrics_table({&none, &e}, mc).markdown();
    }
    return ExitCode::ok;
  }
  const SensorStudy s = sensor_study(ctx);
  const std::string report = sensor_report(ctx, s, top, mc);
  const json j = sensor_json(ctx, s);
  if (ctx.global.json)
    ctx.out << j.dump(2) << "\n";
  else
    ctx.out << report;
  write_outputs(ctx, {{"sensors.md", report}, {"sensors.json", j.dump(2) + "\n"}, {"sensors.csv", all_subsets_csv(s.all)}});
  return ExitCode::ok;
}

namespace {}  // namespace

ExitCode run_control(Context& ctx, const ControlArgs& a) {
  apply_confidence_overrides(ctx.study, a.z_score, a.confidence, a.joint);
  const auto ids = a.sensors ? parse_sensor_list(*a.sensors, "--sensors", ctx.study.sensors) : ctx.study.chosen_sensors();
  std::vector<std::pair<int, double>> readings;
  if (a.readings) {
    readings = parse_readings(*a.readings, ctx.study);
    for (const auto& [id, v] : readings)
      if (std::find(ids.begin(), ids.end(), id) == ids.end())
        throw std::invalid_argument("--readings: sensor " + std::to_string(id) + " is not in --sensors " + id_list(ids));
  }
  const auto post = study::posterior(ctx.model, ctx.study, ids, readings);
  // x, y, or an angle from the x axis ("30 deg"): the pull-out direction
  const std::string direction = a.direction.value_or(blm::to_string(ctx.study.rank_direction));
  const auto r =
      direction == "x" || direction == "y"
          ? blm::solve_control(ctx.model, post.mean, post.cov, parse_direction(direction, "--direction"), ctx.study.control_options())
          : blm::solve_control(ctx.model, post.mean, post.cov, study::direction_angle(direction, "--direction"),
                               ctx.study.control_options());
  json j = control_json(r, ctx.study);
  j["sensors"] = ids;
  j["dataset"] = ctx.model.name;
  j["z_score"] = ctx.study.z_score();
  j["force_bound"] = ctx.study.force_bound;
  const std::string text = control_text(r, ctx.model, ctx.study, ids);
  if (ctx.global.json)
    ctx.out << j.dump(2) << "\n";
  else
    ctx.out << text;
  write_outputs(ctx, {{"control.md", text}, {"control.json", j.dump(2) + "\n"}});
  return r.status == blm::ControlStatus::infeasible ? ExitCode::infeasible : ExitCode::ok;
}

ExitCode run_estimate(Context& ctx, const EstimateArgs& a) {
  const auto readings = parse_readings(a.readings, ctx.study);
  std::vector<int> ids;
  for (const auto& [id, v] : readings) ids.push_back(id);
  const auto post = study::posterior(ctx.model, ctx.study, ids, readings);
  const auto f = blm::estimate_forces(ctx.model, post.mean, post.cov, ctx.model.u_bar);
  const auto lambda = blm::sorted_eigenvalues(f.cov);
  json j;
  j["sensors"] = ids;
  j["x_hat"] = vec_json(post.mean);
  j["x_sigma"] = vec_json(post.cov.diagonal().cwiseSqrt());
  json cov = json::array();
  for (int r = 0; r < ctx.model.param_count(); ++r) cov.push_back(vec_json(post.cov.row(r).transpose()));
  j["x_covariance"] = cov;
  j["contact_forces"] = vec_json(f.mean);
  j["contact_force_sigma"] = vec_json(f.cov.diagonal().cwiseSqrt());
  j["force_eigenvalues"] = vec_json(lambda);
  j["units"] = {{"x_hat", "m"}, {"x_sigma", "m"}, {"x_covariance", "m^2"}, {"contact_forces", "N"}, {"force_eigenvalues", "N^2"}};
  std::ostringstream o;
  o << fmt::format("# Posterior from sensors {} — dataset {}\n\n", id_list(ids), ctx.model.name);
  Table t({"parameter", "x̄ [mm]", "x̂ [mm]", "x̂ − x̄ [mm]", "σ prior [mm]", "σ posterior [mm]"});
  for (int i = 0; i < ctx.model.param_count(); ++i)
    t.add_row({ctx.model.param_name(i), fixed(ctx.model.x_bar(i) * per_mm, 3), fixed(post.mean(i) * per_mm, 3),
               fixed((post.mean(i) - ctx.model.x_bar(i)) * per_mm, 3), fixed(ctx.study.sigma(i) * per_mm, 3),
               fixed(std::sqrt(post.cov(i, i)) * per_mm, 3)});
  o << t.markdown() << "\n";
  Table tf({"contact", "f̂ at ū [N]", "σ [N]"});
  for (int i = 0; i < ctx.model.contact_count(); ++i)
    tf.add_row({contact_label(ctx.model, i), fixed(f.mean(i), 3), fixed(std::sqrt(f.cov(i, i)), 3)});
  o << tf.markdown() << "\n";
  o << "Eigenvalues of P_f at ū [N²]:";
  for (Eigen::Index i = 0; i < lambda.size(); ++i) o << " " << sig(lambda(i));
  o << "\n";
  if (ctx.global.json)
    ctx.out << j.dump(2) << "\n";
  else
    ctx.out << o.str();
  write_outputs(ctx, {{"estimate.md", o.str()}, {"estimate.json", j.dump(2) + "\n"}});
  return ExitCode::ok;
}

namespace {

std::string cases_report(const Context& ctx, const blm::ControlCases& c, const std::vector<int>& best) {
  const study::Study& s = ctx.study;
  std::ostringstream o;
  o << fmt::format("# Control cases (thesis Table III) — dataset {}, {}, case 3 sensors {}\n\n", ctx.model.name, confidence_text(s),
                   id_list(best));
  Table t({"quantity", "case 1 round, no sensor", "thesis", "case 2 shaped, no sensor", "thesis", "case 3 shaped, sensors", "thesis"});
  const blm::SubsetEvaluation* cases[3] = {&c.round_no_sensors, &c.shaped_no_sensors, &c.shaped_with_sensors};
  for (int axis = 0; axis < 2; ++axis) {
    const std::string ax = axis == 0 ? "x" : "y";
    auto pick = [axis](const blm::SubsetEvaluation* e) -> const blm::ControlResult& { return axis == 0 ? e->control_x : e->control_y; };
    std::vector<std::string> fe{"f_e," + ax + " [N]"}, fa{"f_a [N]"}, acc{"a_" + ax + " = f_e/(m k) [g]"},
        acc2{"a_" + ax + " thesis f_e/(m k² g) [g]"}, act{"active"};
    for (int k = 0; k < 3; ++k) {
      const auto& r = pick(cases[k]);
      const bool ok = r.status == blm::ControlStatus::feasible;
      fe.push_back(ok ? fixed(r.external_force, 2) : "infeasible");
      fa.push_back(ok ? fixed(r.actuator_force, 1) : "—");
      acc.push_back(ok ? fixed(blm::acceleration(r.external_force, s.mass, s.safety_factor) / blm::standard_gravity, 2) : "—");
      acc2.push_back(ok ? fixed(blm::thesis_acceleration_g(r.external_force, s.mass, s.safety_factor), 2) : "—");
      act.push_back(ok ? active_text(r) : fmt::format("violation {:.2f} N", r.min_violation));
      fe.push_back(fixed(blm::thesis_table_iii()[static_cast<std::size_t>(k)][static_cast<std::size_t>(3 * axis)], 1));
      fa.push_back(fixed(blm::thesis_table_iii()[static_cast<std::size_t>(k)][static_cast<std::size_t>(3 * axis + 1)], 1));
      acc.push_back("");
      acc2.push_back(fixed(blm::thesis_table_iii()[static_cast<std::size_t>(k)][static_cast<std::size_t>(3 * axis + 2)], 1));
      act.push_back("");
    }
    for (auto* row : {&fe, &fa, &acc, &acc2, &act}) t.add_row(*row);
  }
  o << t.markdown();
  const bool case2_x = c.shaped_no_sensors.control_x.status == blm::ControlStatus::feasible;
  const bool case2_y = c.shaped_no_sensors.control_y.status == blm::ControlStatus::feasible;
  if (!case2_x || !case2_y)
    o << fmt::format(
        "\nCase 2 (no sensor) is infeasible along {} on these matrices: with the prior uncertainty no actuator force keeps\n"
        "every contact inside its bounds{}.\n",
        !case2_x && !case2_y ? "x and y"
        : !case2_x           ? "x"
                             : "y",
        ctx.model.name == "thesis" ? " (the thesis's no-sensor values do not survive the corrected signs of L_f, thesis-notes §2)" : "");
  return o.str();
}

json cases_json(const Context& ctx, const blm::ControlCases& c) {
  auto one = [&](const blm::SubsetEvaluation& e) {
    json j = subset_json(e, ctx.study);
    return j;
  };
  return {{"round_no_sensors", one(c.round_no_sensors)},
          {"shaped_no_sensors", one(c.shaped_no_sensors)},
          {"shaped_with_sensors", one(c.shaped_with_sensors)}};
}
}  // namespace

ExitCode run_cases(Context& ctx, const CasesArgs& a) {
  const auto best =
      a.sensors ? parse_sensor_list(*a.sensors, "--sensors", ctx.study.sensors) : study::best_sensor_set(ctx.model, ctx.study);
  const auto c = study::control_cases(ctx.model, ctx.study, best).cases;
  const std::string text = cases_report(ctx, c, best);
  const json j = cases_json(ctx, c);
  if (ctx.global.json)
    ctx.out << j.dump(2) << "\n";
  else
    ctx.out << text;
  write_outputs(ctx, {{"cases.md", text}, {"cases.json", j.dump(2) + "\n"}});
  return ExitCode::ok;
}

std::string dataset_report(const blm::BlmModel& m) {
  std::ostringstream o;
  o << fmt::format("# BLM dataset '{}' in the thesis's Appendix C layout (printed transposed, as the thesis does)\n\n", m.name);
  o << "x̄ [mm] = [";
  for (int i = 0; i < m.param_count(); ++i) o << (i ? " " : "") << fmt::format("{:g}", m.x_bar(i) * per_mm);
  o << "]\nū [N] = [" << fmt::format("{:g} {:g} {:g}", m.u_bar(0), m.u_bar(1), m.u_bar(2)) << "]\nf̄ [N] = [";
  for (int i = 0; i < m.contact_count(); ++i) o << (i ? " " : "") << fmt::format("{:.3f}", m.f_bar(i));
  o << "]\n\n";
  auto matrix = [&](const std::string& title, const Eigen::MatrixXd& printed, const std::vector<std::string>& cols) {
    std::vector<std::string> header{"x"};
    header.insert(header.end(), cols.begin(), cols.end());
    Table t(header);
    for (Eigen::Index r = 0; r < printed.rows(); ++r) {
      std::vector<std::string> row{printed.rows() == m.param_count() ? m.param_name(static_cast<int>(r))
                                                                     : std::string("u") + std::to_string(r + 1)};
      for (Eigen::Index c = 0; c < printed.cols(); ++c) row.push_back(fmt::format("{:.2f}", printed(r, c)));
      t.add_row(row);
    }
    o << "## " << title << "\n\n" << t.markdown() << "\n";
  };
  std::vector<std::string> f;
  for (int i = 1; i <= m.contact_count(); ++i) f.push_back("f" + std::to_string(i));
  std::vector<std::string> s;
  for (int i = 1; i <= m.sensor_count(); ++i) s.push_back("s" + std::to_string(i));
  const int nx = m.param_count(), nc = m.contact_count();
  matrix(fmt::format("J_f [N/m] (printed {}×{}; used as {}×{})", nx, nc, nc, nx), m.J_f.transpose(), f);
  matrix(fmt::format("H_f [1/m] (printed {}×{})", nx, nc), m.H_f.transpose(), f);
  std::string rows;
  for (int k = 0; k < m.input_count(); ++k) rows += (k ? ", " : "") + m.input_name(k);
  matrix(fmt::format("L_f [N/N] (printed {}×{}; rows {})", m.input_count(), nc, rows), m.L_f.transpose(), f);
  o << "s̄ [SI] = [";
  for (int i = 0; i < m.sensor_count(); ++i) o << (i ? " " : "") << fmt::format("{:g}", m.s_bar(i));
  o << "]\n\n";
  matrix(fmt::format("J_s [SI/m] (printed {}×n; used as J_z, n×{})", nx, nx), m.J_z.transpose(), s);
  return o.str();
}

ExitCode run_dataset(Context& ctx) {
  const std::string text = dataset_report(ctx.model);
  const json j = study::dataset_to_json(ctx.model);
  if (ctx.global.json)
    ctx.out << j.dump(2) << "\n";
  else
    ctx.out << text;
  write_outputs(ctx, {{"dataset.md", text}, {"dataset.json", j.dump(2) + "\n"}});
  return ExitCode::ok;
}

std::vector<std::pair<std::string, std::string>> cases_files(const Context& ctx, const study::ControlCases& c) {
  return {{"cases.md", cases_report(ctx, c.cases, c.sensors)}, {"cases.json", cases_json(ctx, c.cases).dump(2) + "\n"}};
}

}  // namespace flexgrip::app
