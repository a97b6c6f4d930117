#include "app/prbm_commands.hpp"

#include "app/dataset_io.hpp"
#include "app/table.hpp"
#include "fem/threads.hpp"
#include "reduction/thesis_gripper.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <sstream>

namespace flexgrip::app {

using nlohmann::json;

namespace {

std::vector<reduction::HingeModel> study_hinge_models(const Study& s) {
  std::vector<mesh::HingeGeometry> hinges;
  for (int id = 1; id <= 7; ++id) {
    const auto it = std::find_if(s.hinges.begin(), s.hinges.end(), [&](const auto& h) { return h.id == id; });
    if (it == s.hinges.end())
      throw std::invalid_argument(s.source + ": hinges: id " + std::to_string(id) +
                                  " is missing; the gripper's PRBM places hinges 1..7 (thesis Table VI) at its joints");
    hinges.push_back(*it);
  }
  if (s.gripper.hinge_model == "table") return reduction::thesis_table_hinge_models(s.material.youngs_modulus);
  return reduction::fem_hinge_models(hinges, s.material.youngs_modulus, s.material.poisson_ratio, fem::default_solve_threads());
}

std::string contact_name(int i) {
  static const char* names[] = {"1 left proximal", "2 left distal", "3 right proximal", "4 right distal", "5 palm"};
  return names[i];
}

std::string sensor_unit(const reduction::Sensor& s) {
  switch (s.kind) {
    case reduction::SensorKind::slider_position: return "mm";
    case reduction::SensorKind::hinge_angle: return "deg";
    default: return "N";
  }
}

double sensor_display(const reduction::Sensor& s, double v) {
  switch (s.kind) {
    case reduction::SensorKind::slider_position: return v * 1e3;
    case reduction::SensorKind::hinge_angle: return v * 180.0 / 3.141592653589793;
    default: return v;
  }
}

}  // namespace

reduction::Mechanism study_gripper(const Study& s) {
  reduction::GripperGeometry g;
  if (s.link_lengths.size() == 12) {
    g.proximal_length = s.link_lengths[0];
    g.crank_coupler_arm = s.link_lengths[2];
    g.actuation_link = s.link_lengths[7];
    g.crank_link_arm = s.link_lengths[8];
  }
  g.contact_radius = s.gripper.contact_radius;
  g.contact_stiffness = s.gripper.contact_stiffness;
  g.object_support = s.gripper.object_support;
  reduction::Mechanism m = reduction::thesis_gripper(study_hinge_models(s), g);
  m.load_dependence = s.gripper.load_dependence;
  return m;
}

blm::BlmModel regenerate_blm(const Study& s) {
  const auto m = study_gripper(s);
  const auto e = reduction::solve_equilibrium(m, s.x_bar, s.u_nominal);
  if (!e.converged) throw std::runtime_error("regenerating the BLM: the nominal grasp has no equilibrium: " + e.message);
  for (int i = 0; i < blm::n_contacts; ++i)
    if (!e.in_contact[static_cast<std::size_t>(i)])
      throw std::invalid_argument(s.source + ": object.x_bar: contact " + contact_name(i) +
                                  " is open in the nominal grasp; the BLM needs all five contacts engaged at x̄ and ū");
  return reduction::linearise(m, s.x_bar, s.u_nominal, e, "regenerated");
}

std::vector<double> parse_value_list(const std::string& text, Dimension d, std::size_t count, const std::string& option) {
  std::vector<std::string> items;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) items.push_back(item);
  if (items.size() != count)
    throw std::invalid_argument(fmt::format("{}: {} values given; expected {} (for example \"{}\")", option, items.size(), count,
                                            count == 3 ? "0,0,20 N" : "0,-102,-4.8,1.5,-2.9,-4,4.8,1.5,2.9,-4,0,5 mm"));
  // a bare number takes the unit written after the last value
  std::string unit;
  {
    const std::string& last = items.back();
    const auto pos = last.find_first_not_of("0123456789+-.eE ");
    if (pos != std::string::npos) unit = last.substr(pos);
  }
  std::vector<double> out;
  for (auto& it : items) {
    const bool bare = it.find_first_not_of("0123456789+-.eE ") == std::string::npos;
    if (bare && unit.empty())
      throw std::invalid_argument(option + ": \"" + it + "\" has no unit; write one after the last value (" + accepted_units(d) + ")");
    out.push_back(parse_quantity(bare ? it + " " + unit : it, d, option));
  }
  return out;
}

ExitCode run_prbm(Context& ctx, const PrbmArgs& a) {
  blm::ParamVector x = ctx.study.x_bar;
  blm::InputVector u = ctx.study.u_nominal;
  if (!a.x.empty()) {
    const auto v = parse_value_list(a.x, Dimension::length, blm::n_params, "--x");
    for (int i = 0; i < blm::n_params; ++i) x(i) = v[static_cast<std::size_t>(i)];
  }
  if (!a.u.empty()) {
    const auto v = parse_value_list(a.u, Dimension::force, blm::n_inputs, "--u");
    for (int i = 0; i < blm::n_inputs; ++i) u(i) = v[static_cast<std::size_t>(i)];
  }
  const auto m = study_gripper(ctx.study);
  // start from the nominal grasp and follow a straight path to (x, u)
  const auto nominal = reduction::solve_equilibrium(m, ctx.study.x_bar, ctx.study.u_nominal);
  const auto e = nominal.converged ? reduction::solve_equilibrium(m, x, u, &nominal, &ctx.study.x_bar, &ctx.study.u_nominal)
                                   : reduction::solve_equilibrium(m, x, u);
  if (!e.converged) {
    ctx.err << "flexgrip: error: prbm: " << e.message << "\n";
    return ExitCode::no_convergence;
  }
  json j;
  j["converged"] = true;
  j["iterations"] = e.iterations;
  j["contact_forces"] = std::vector<double>(e.contact_forces.data(), e.contact_forces.data() + e.contact_forces.size());
  j["sensor_readings"] = std::vector<double>(e.sensor_readings.data(), e.sensor_readings.data() + e.sensor_readings.size());
  j["in_contact"] = e.in_contact;
  j["units"] = {{"contact_forces", "N"}, {"sensor_readings", "SI (m, N, rad)"}, {"x", "m"}, {"u", "N"}};
  j["x"] = std::vector<double>(x.data(), x.data() + x.size());
  j["u"] = std::vector<double>(u.data(), u.data() + u.size());

  std::ostringstream md;
  md << fmt::format("# PRBM equilibrium — f_e = ({:g}, {:g}) N, f_a = {:g} N, hinges from {} ({} Newton iterations)\n\n", u(0), u(1),
                    u(2), ctx.study.gripper.hinge_model == "fem" ? "the 2-D FEM" : "thesis Table VI", e.iterations);
  Table t({"contact", "force [N]", "state"});
  for (int i = 0; i < blm::n_contacts; ++i)
    t.add_row({contact_name(i), fmt::format("{:.3f}", e.contact_forces(i)), e.in_contact[static_cast<std::size_t>(i)] ? "closed" : "open"});
  md << t.markdown() << "\n";
  Table st({"sensor", "reading", "unit"});
  for (std::size_t k = 0; k < m.sensors.size(); ++k)
    st.add_row({m.sensors[k].name, fmt::format("{:.4g}", sensor_display(m.sensors[k], e.sensor_readings(static_cast<Eigen::Index>(k)))),
                sensor_unit(m.sensors[k])});
  md << st.markdown();
  if (ctx.global.json)
    ctx.out << j.dump(2) << "\n";
  else
    ctx.out << md.str();
  write_outputs(ctx, {{"prbm.md", md.str()}, {"prbm.json", j.dump(2) + "\n"}});
  return ExitCode::ok;
}

ExitCode run_blm(Context& ctx) {
  const blm::BlmModel b = regenerate_blm(ctx.study);
  const std::string text = dataset_report(b);
  const json j = dataset_to_json(b);
  if (ctx.global.json)
    ctx.out << j.dump(2) << "\n";
  else
    ctx.out << text;
  write_outputs(ctx, {{"blm.md", text}, {"dataset.json", j.dump(2) + "\n"}});
  return ExitCode::ok;
}

}  // namespace flexgrip::app
