#include "app/viz_commands.hpp"
#include "study/validation.hpp"

#include "app/creep_commands.hpp"
#include "app/output_dir.hpp"
#include "app/prbm_commands.hpp"
#include "blm/control_law.hpp"
#include "blm/feasible_region.hpp"
#include "reduction/blm_validation.hpp"
#include "reduction/planar_mechanism.hpp"
#include "reduction/viscoelastic_hinge.hpp"
#include "study/continuum.hpp"
#include "study/models.hpp"
#include "study/optimize_file.hpp"
#include "study/scene.hpp"
#include "study/solves.hpp"
#include "study/units.hpp"
#include "viz/plot.hpp"
#include "viz/renderer.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>

namespace flexgrip::app {

namespace {

constexpr double deg = std::numbers::pi / 180.0;

void require_out(const std::string& out, const std::string& command) {
  if (out.empty())
    throw std::invalid_argument(command + ": --out: missing; expected the file to write (.png" +
                                (command == "plot" ? std::string(" or .svg)") : std::string(")")));
}

/// A figure through a temporary beside it: no half-written or empty figure replaces one.
void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  write_through_temporary(
      path, [&](const std::filesystem::path& tmp) { write(tmp.string()); }, "the figure");
}

/// --camera: isometric, axis or oblique; empty: `fallback`.
viz::CameraPreset camera_preset(const std::string& name, viz::CameraPreset fallback) {
  if (name.empty()) return fallback;
  if (name == "isometric") return viz::CameraPreset::isometric;
  if (name == "axis") return viz::CameraPreset::axis;
  if (name == "oblique") return viz::CameraPreset::oblique;
  throw std::invalid_argument("--camera: \"" + name + "\" is not valid; expected isometric, axis or oblique");
}

ExitCode render_hinge(Context& ctx, const RenderArgs& a) {
  const auto it = std::find_if(ctx.study.hinges.begin(), ctx.study.hinges.end(), [&](const auto& h) { return h.id == a.id; });
  if (it == ctx.study.hinges.end())
    throw std::invalid_argument("--id: " + std::to_string(a.id) + " is not valid; no such hinge in the study");
  const double angle = study::parse_quantity(a.angle, study::Dimension::angle, "--angle");
  if (a.field != "von_mises" && a.field != "strain" && a.field != "displacement")
    throw std::invalid_argument("--field: \"" + a.field + "\" is not valid; expected von_mises, strain or displacement");
  viz::RenderOptions o;
  o.width = a.width;
  o.height = a.height;
  o.colormap = viz::parse_colormap(a.colormap, "--colormap");
  o.camera = camera_preset(a.camera, viz::CameraPreset::isometric);
  o.edges = !a.no_edges;

  const auto kind = a.field == "von_mises" ? study::HingeField::von_mises
                    : a.field == "strain"  ? study::HingeField::strain
                                           : study::HingeField::displacement;
  study::HingeScene h;
  try {
    h = with_option_names([&] { return study::hinge_scene(ctx.study, *it, angle, kind, o.edges, !a.no_ghost); }, {{"angle", "--angle"}});
  } catch (const NoConvergence& e) {
    ctx.err << "flexgrip: error: render: " << e.what() << "\n";
    return ExitCode::no_convergence;
  }
  o.field_label = a.field == "von_mises" ? "von Mises stress" : a.field == "strain" ? "max principal strain" : "displacement";
  o.field_unit = a.field == "von_mises" ? "MPa" : a.field == "strain" ? "%" : "mm";
  o.title = fmt::format("Hinge {} rotated {:g} deg (3-D T10, {} elements, block free)", a.id, angle / deg, h.elements);
  o.labels = std::move(h.scene.labels);
  o.scale_bar = true;
  const viz::Image image = viz::render_scene(h.scene.meshes, o);
  write_atomically(a.out, [&](const std::string& p) { viz::write_png(p, image); });
  const double lo = h.field_min, hi = h.scene.field_peak;
  if (ctx.global.json)
    ctx.out << nlohmann::json{{"file", a.out},
                              {"width", image.width},
                              {"height", image.height},
                              {"hinge", a.id},
                              {"angle_deg", angle / deg},
                              {"field", a.field},
                              {"unit", o.field_unit},
                              {"min", lo},
                              {"max", hi},
                              {"elements", h.elements}}
                   .dump(2)
            << "\n";
  else
    ctx.out << fmt::format("wrote {} ({}x{}): hinge {} at {:g} deg, {} range {:.4g} … {:.4g} {}\n", a.out, image.width, image.height, a.id,
                           angle / deg, o.field_label, lo, hi, o.field_unit);
  return ExitCode::ok;
}

}  // namespace

viz::Plot hinge_plot(const study::HingeTable& table, const std::string& what) {
  viz::Plot p;
  p.x_label = "hinge angle [deg]";
  for (const auto& r : table.responses) {
    viz::Series s;
    s.label = "hinge " + std::to_string(r.id);
    for (const auto& c : r.curve) {
      s.x.push_back(c.angle / deg);
      s.y.push_back(what == "moment" ? c.moment * 1e3 : what == "stiffness" ? c.tangent_stiffness : 100.0 * c.max_principal_strain);
    }
    p.series.push_back(s);
  }
  if (what == "moment") {
    p.title = "Hinge moment over the stroke (2-D FEM, block free)";
    p.y_label = "moment [N*mm]";
  } else if (what == "stiffness") {
    p.title = "Tangent stiffness over the stroke (2-D FEM, block free)";
    p.y_label = "tangent stiffness [N*m/rad]";
  } else {
    p.title = "Peak strain over the stroke (2-D FEM)";
    p.y_label = "max principal strain [%]";
    viz::Series allow;
    const double allowable = 100.0 * table.options.analysis.allowable_strain;
    allow.label = fmt::format("allowable {:g} %", allowable);
    allow.x = {p.series.front().x.front(), p.series.front().x.back()};
    allow.y = {allowable, allowable};
    allow.dashed = true;
    p.series.push_back(allow);
  }
  return p;
}

std::vector<double> creep_plot_times() { return reduction::log_times(0.1, 1e5, 61); }

viz::Plot creep_plot(const study::Study& study, const std::vector<study::HingeRelaxation>& rel) {
  viz::Plot p;
  p.title =
      study.prony_source == "assumed" ? "Hinge relaxation, held small angle (assumed PA2200 series)" : "Hinge relaxation, held small angle";
  p.x_label = "time [s]";
  p.y_label = "stiffness [N*m/rad]";
  p.log_x = true;
  for (const auto& h : rel) {
    viz::Series s;
    s.label = "hinge " + std::to_string(h.id);
    s.x.assign(h.times.begin() + 1, h.times.end());  // t = 0 is off a log axis
    s.y.assign(h.stiffness.begin() + 1, h.stiffness.end());
    p.series.push_back(s);
  }
  return p;
}

viz::Plot blm_plot(const study::BlmStage& stage) {
  const auto& c = stage.comparison;
  std::vector<const reduction::ComparisonSample*> kept;
  for (const auto& s : c.samples)
    if (s.converged) kept.push_back(&s);
  std::sort(kept.begin(), kept.end(), [](const auto* s1, const auto* s2) { return s1->linear(0) < s2->linear(0); });
  viz::Plot p;
  p.title = "Left proximal contact force: BLM against the PRBM (thesis Fig. 11)";
  p.x_label = "sample (sorted by the linear model's f1)";
  p.y_label = "contact force f1 [N]";
  viz::Series prbm{"nonlinear PRBM", {}, {}, true, false}, lin{"linear", {}, {}, false, true}, bil{"bi-linear", {}, {}, false, false};
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const double x = static_cast<double>(k + 1);
    prbm.x.push_back(x);
    prbm.y.push_back(kept[k]->prbm(0));
    lin.x.push_back(x);
    lin.y.push_back(kept[k]->linear(0));
    bil.x.push_back(x);
    bil.y.push_back(kept[k]->bilinear(0));
  }
  p.series = {prbm, lin, bil};
  return p;
}

viz::Plot control_plot(const Context& ctx) {
  const std::vector<int> ids = ctx.study.chosen_sensors();
  const auto post = study::posterior(ctx.model, ctx.study, ids);
  const blm::Direction axis = ctx.study.rank_direction;
  const std::string fe_name = "f_e," + blm::to_string(axis);
  const blm::ControlProblem cp(ctx.model, ctx.model.x_bar, post.cov, axis, ctx.study.control_options());
  const auto opt = cp.solve();
  viz::Plot p;
  std::string list;
  for (int id : ids) list += (list.empty() ? "" : ",") + std::to_string(id);
  p.title = fmt::format("Feasible region of the control law, sensors {} (thesis Fig. 6)", list);
  p.x_label = "actuator force f_a [N]";
  p.y_label = "pull-out force " + fe_name + " [N]";
  const auto opts = ctx.study.control_options();
  const auto region = blm::feasible_region(cp, std::max(opts.actuator_min, 5.0), std::min(opts.actuator_max, 60.0));
  if (region.fa.empty())
    throw std::invalid_argument("plot control: the control law is infeasible for sensors " + list + "; nothing to draw");
  // each line named by every constraint it is (a symmetric gripper's two fingers give one)
  auto name = [&](const std::vector<int>& constraints) {
    std::string contacts;
    for (const int j : constraints) {
      const std::string c = ctx.model.contact_name(j / 2), number = "f" + std::to_string(j / 2 + 1);
      // a contact alone by its name too; a group by numbers, or the legend outgrows the plot
      contacts += (contacts.empty() ? "" : ", ") + (c == number || constraints.size() > 1 ? number : number + " (" + c + ")");
    }
    const bool lower = constraints.front() % 2 == 0;
    return fmt::format("{} {} bound", contacts, lower ? "lower" : "upper");
  };
  // the bounds first, the envelope over them (it runs along the binding one)
  for (const auto& b : region.bounds)
    if (b.fa.size() > 1) p.series.push_back({name(b.constraints), b.fa, b.fe, false, true});
  const double top = *std::max_element(region.fe.begin(), region.fe.end());
  for (const auto& w : region.walls) p.series.push_back({name(w.constraints) + " (any f_e)", {w.fa, w.fa}, {0.0, 1.2 * top}, false, true});
  p.series.push_back({"largest admissible " + fe_name, region.fa, region.fe, false, false});
  p.series.push_back({fmt::format("optimum {:.2f} N at {:.1f} N", opt.external_force, opt.actuator_force),
                      {opt.actuator_force},
                      {opt.external_force},
                      true,
                      false});
  return p;
}

viz::Plot sensors_plot(const std::vector<blm::SubsetEvaluation>& all) {
  std::vector<const blm::SubsetEvaluation*> ranked;
  for (const auto& e : all) ranked.push_back(&e);
  std::sort(ranked.begin(), ranked.end(), [](const auto* a, const auto* b) { return a->rank < b->rank; });
  viz::Plot p;
  p.title = "Sensor subsets ranked by the largest pull-out force";
  p.x_label = "rank";
  p.y_label = "f_e,y at the optimum [N]";
  viz::Series s{"feasible subsets", {}, {}, true, false};
  for (const auto* e : ranked)
    if (e->control_y.status == blm::ControlStatus::feasible) {
      s.x.push_back(e->rank);
      s.y.push_back(e->control_y.external_force);
    }
  if (s.x.empty()) throw std::invalid_argument("plot sensors: no subset is feasible; nothing to draw");
  p.series.push_back(s);
  // the three best by name, each its own marker in the legend
  int named = 0;
  for (const auto* e : ranked) {
    if (e->control_y.status != blm::ControlStatus::feasible || named == 3) continue;
    p.series.push_back({fmt::format("#{}: sensors {} ({:.2f} N)", e->rank, study::sensors_text(e->sensors), e->control_y.external_force),
                        {1.0 * e->rank},
                        {e->control_y.external_force},
                        true,
                        false});
    ++named;
  }
  return p;
}

/// The gripper in the plane: bodies as lines between their pins, hinges as circles, the object's
/// circles, contact forces as arrows scaled by magnitude; unloaded pose dashed grey.
namespace {

/// The grasp a gripper figure shows: the object (--x or x̄), the inputs (--fa, --fe) and the PRBM's equilibrium.
struct GripperPose {
  blm::ParamVector x;
  blm::InputVector u;
  reduction::Equilibrium e;
  std::string forces;  ///< the contact forces, "7.68, 3.50, …" (N)
};

GripperPose gripper_pose(const Context& ctx, const reduction::Mechanism& m, const RenderArgs& a) {
  GripperPose g{ctx.study.x_bar, ctx.study.u_nominal, {}, {}};
  if (!a.x.empty()) {
    const auto v = parse_value_list(a.x, study::Dimension::length, static_cast<int>(g.x.size()), "--x");
    g.x = Eigen::Map<const Eigen::VectorXd>(v.data(), g.x.size());
  }
  g.u(2) = study::parse_quantity(a.fa, study::Dimension::force, "--fa");
  g.u(1) = study::parse_quantity(a.fe, study::Dimension::force, "--fe");
  if (!(g.u(2) >= 0.0 && g.u(2) <= 200.0)) throw std::invalid_argument(fmt::format("--fa: {:g} N is not valid; expected 0..200 N", g.u(2)));
  g.e = study::grasp_at(ctx.study, m, g.x, g.u);
  if (!g.e.converged) throw NoConvergence("render gripper: " + g.e.message);
  for (Eigen::Index i = 0; i < g.e.contact_forces.size(); ++i) g.forces += fmt::format("{}{:.2f}", i ? ", " : "", g.e.contact_forces(i));
  return g;
}

viz::Image gripper_image(const Context& ctx, const reduction::Mechanism& m, const RenderArgs& a, const GripperPose& pose) {
  const auto unloaded = study::unloaded_pose(ctx.study, m);  // hinges at their neutral angles
  viz::Schematic s = study::gripper_schematic(m, pose.x, pose.u, pose.e, &unloaded);
  s.width = a.width;
  s.height = a.height;
  return viz::draw_schematic(s);
}

}  // namespace

/// The gripper in 3-D (OSMesa): study::gripper_scene at the pose, viewed obliquely, coloured by
/// the hinges' strain.
viz::Image gripper_render(const Context& ctx, const reduction::Mechanism& m, const RenderArgs& a, const GripperPose& pose,
                          const std::vector<study::HingeProfileField>* fields) {
  study::Scene scene = study::gripper_scene(ctx.study, m, pose.x, pose.e, fields);
  viz::RenderOptions o;
  o.labels = std::move(scene.labels);
  o.width = a.width;
  o.height = a.height;
  o.colormap = viz::parse_colormap(a.colormap, "--colormap");
  o.camera = camera_preset(a.camera, viz::CameraPreset::oblique);
  o.edges = !a.no_edges;
  o.field_label = "max principal strain";
  o.field_unit = "%";
  o.field_min = 0.0;
  o.field_max = std::max(scene.field_peak, 1e-3);
  o.scale_bar = true;
  o.title = fields ? fmt::format("Gripper at f_a = {:g} N, f_e,y = {:g} N: the whole-gripper 2-D FEM (continuum)", pose.u(2), pose.u(1))
                   : fmt::format("Gripper at f_a = {:g} N, f_e,y = {:g} N: hinges deformed by the 2-D FEM at the PRBM's angles", pose.u(2),
                                 pose.u(1));
  return viz::render_scene(scene.meshes, o);
}

void render_gripper(const Context& ctx, const reduction::Mechanism& m, const RenderArgs& a) {
  if (a.style != "3d" && a.style != "schematic")
    throw InputError("--style", "\"" + a.style + "\"", "expected 3d (OSMesa render) or schematic (the PRBM's lines)");
  if (a.model != "prbm" && a.model != "continuum")
    throw InputError("--model", "\"" + a.model + "\"", "expected prbm (the PRBM's pose) or continuum (the whole-gripper 2-D FEM)");
  if (a.model == "continuum" && a.style != "3d")
    throw InputError("--model", "\"continuum\"", "expected --style 3d with it (the schematic draws the PRBM's lines)");
  GripperPose pose = gripper_pose(ctx, m, a);
  std::optional<study::ContinuumGrasp> continuum;
  if (a.model == "continuum") {
    continuum = study::continuum_grasp(ctx.study, study::frictionless(m), pose.x, pose.u, pose.e);
    pose.e = continuum->equilibrium;
    pose.forces.clear();
    for (Eigen::Index i = 0; i < pose.e.contact_forces.size(); ++i)
      pose.forces += fmt::format("{}{:.2f}", i ? ", " : "", pose.e.contact_forces(i));
  }
  const auto image =
      a.style == "3d" ? gripper_render(ctx, m, a, pose, continuum ? &continuum->fields : nullptr) : gripper_image(ctx, m, a, pose);
  write_atomically(a.out, [&](const std::string& p) { viz::write_png(p, image); });
  if (ctx.global.json)
    ctx.out << nlohmann::json{{"file", a.out},
                              {"width", image.width},
                              {"height", image.height},
                              {"style", a.style},
                              {"contact_forces", std::vector<double>(pose.e.contact_forces.data(),
                                                                     pose.e.contact_forces.data() + pose.e.contact_forces.size())}}
                   .dump(2)
            << "\n";
  else
    ctx.out << fmt::format("wrote {} ({}x{}): contact forces {} N\n", a.out, image.width, image.height, pose.forces);
}

ExitCode run_render(Context& ctx, const RenderArgs& a) {
  require_out(a.out, "render");
  if (a.width < 64 || a.width > 8192 || a.height < 64 || a.height > 8192)
    throw std::invalid_argument(fmt::format("--width/--height: {}x{} is not valid; expected 64..8192 pixels each way", a.width, a.height));
  if (a.what == "hinge") return render_hinge(ctx, a);
  if (a.what == "gripper") {
    render_gripper(ctx, study::gripper_mechanism(ctx.study), a);
    return ExitCode::ok;
  }
  throw std::invalid_argument("render: \"" + a.what + "\" is not valid; expected hinge or gripper");
}

ExitCode run_plot(Context& ctx, const PlotArgs& a) {
  require_out(a.out, "plot");
  viz::Plot p;
  if (a.what == "stiffness" || a.what == "moment" || a.what == "strain") {
    auto o = study::HingeTableOptions{};
    o.analysis = study::HingeTableOptions::default_analysis(ctx.study.gripper.hinge_stroke);
    o.analysis.support_angles = {};
    o.analysis.axial_loads = {};
    o.relaxation_times = {};
    p = hinge_plot(study::hinge_table(ctx.study, o), a.what);
  } else if (a.what == "blm") {
    p = blm_plot(study::blm_stage(ctx.study));
  } else if (a.what == "creep") {
    p = creep_plot(ctx.study, study::hinge_relaxations(ctx.study, creep_plot_times()));
  } else if (a.what == "control") {
    p = control_plot(ctx);
  } else if (a.what == "sensors") {
    auto s = ctx.study;
    s.monte_carlo_samples = 0;  // the ranking needs no Monte Carlo
    p = sensors_plot(blm::evaluate_all_subsets(ctx.model, s.prior(), s.sensors, s.selection_options()));
  } else {
    throw InputError("plot", "\"" + a.what + "\"", "expected stiffness, moment, strain, creep, blm, sensors or control");
  }
  write_plot_file(p, a, ctx.out, ctx.global.json);
  return ExitCode::ok;
}

viz::Plot pull_out_plot(const study::PullOutCurve& c, bool thesis) {
  viz::Plot plot;
  plot.title = "Pull-out force at which the palm lets go";
  plot.x_label = "actuator force f_a [N]";
  plot.y_label = "pull-out force f_e,y [N]";
  auto series = [&](const std::string& label, auto value, bool dashed) {
    viz::Series s;
    s.label = label;
    s.dashed = dashed;
    for (const auto& p : c.points)
      if (value(p) >= 0.0) s.x.push_back(p.actuator), s.y.push_back(value(p));
    if (!s.x.empty()) plot.series.push_back(s);
  };
  series(
      "frictionless", [](const study::PullOutPoint& p) { return p.frictionless; }, false);
  if (c.friction > 0.0) {
    series(
        fmt::format("path friction, mu = {:.3f}", c.friction), [](const study::PullOutPoint& p) { return p.path; }, false);
    series(
        fmt::format("stick spring, mu = {:.3f}", c.friction), [](const study::PullOutPoint& p) { return p.spring; }, false);
  }
  if (thesis)
    series(
        "frictionless + thesis Fig. 15 gap",
        [](const study::PullOutPoint& p) { return p.frictionless < 0.0 ? -1.0 : p.frictionless + study::thesis_pull_out_gap(p.actuator); },
        true);
  return plot;
}

void write_plot_file(viz::Plot p, const PlotArgs& a, std::ostream& out, bool json) {
  p.width = a.width;
  p.height = a.height;
  write_atomically(a.out, [&](const std::string& path) { viz::write_plot(p, path); });
  auto xr = viz::axis_range(p, false);
  const auto yr = viz::axis_range(p, true);
  if (p.log_x) xr = {std::pow(10.0, xr[0]), std::pow(10.0, xr[1])};  // the axis runs in decades
  if (json)
    out << nlohmann::json{{"file", a.out},    {"title", p.title},          {"width", p.width},         {"height", p.height},
                          {"x_log", p.log_x}, {"x_range", {xr[0], xr[1]}}, {"y_range", {yr[0], yr[1]}}}
               .dump(2)
        << "\n";
  else
    out << fmt::format("wrote {}: {}; x {:.4g} … {:.4g}{}, y {:.4g} … {:.4g}\n", a.out, p.title, xr[0], xr[1], p.log_x ? " (log)" : "",
                       yr[0], yr[1]);
}

}  // namespace flexgrip::app
