#include "app/viz_commands.hpp"
#include "study/validation.hpp"

#include "app/creep_commands.hpp"
#include "app/output_dir.hpp"
#include "app/prbm_commands.hpp"
#include "app/units.hpp"
#include "blm/control_law.hpp"
#include "fem/element/tet10.hpp"
#include "fem/hinge_analysis.hpp"
#include "mesh/mirror_symmetry.hpp"
#include "mesh/tfch_profile.hpp"
#include "mesh/tfch_solid.hpp"
#include "reduction/blm_validation.hpp"
#include "reduction/planar_mechanism.hpp"
#include "reduction/viscoelastic_hinge.hpp"
#include "study/models.hpp"
#include "study/scene.hpp"
#include "study/solves.hpp"
#include "viz/plot.hpp"
#include "viz/renderer.hpp"

#include <fmt/format.h>
#include <plplot.h>
#include <Eigen/SVD>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>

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
  const double angle = parse_quantity(a.angle, Dimension::angle, "--angle");
  if (a.field != "von_mises" && a.field != "strain" && a.field != "displacement")
    throw std::invalid_argument("--field: \"" + a.field + "\" is not valid; expected von_mises, strain or displacement");
  viz::RenderOptions o;
  o.width = a.width;
  o.height = a.height;
  o.colormap = viz::parse_colormap(a.colormap, "--colormap");
  o.camera = camera_preset(a.camera, viz::CameraPreset::isometric);
  o.edges = !a.no_edges;

  const auto r = study::deformed_hinge(ctx.study, *it, angle);
  if (!r.converged) {
    ctx.err << "flexgrip: error: render: " << r.message << "\n";
    return ExitCode::no_convergence;
  }
  const auto m = mesh::mesh_tfch_solid(*it, study::deformed_hinge_options(angle).mesh_3d);
  // nodal values: element values averaged at the nodes, or |u|
  std::vector<double> nodal(static_cast<std::size_t>(m.node_count()), 0.0);
  if (a.field == "displacement") {
    for (int n = 0; n < m.node_count(); ++n) nodal[static_cast<std::size_t>(n)] = 1e3 * r.displacement_at_max.segment<3>(3 * n).norm();
  } else {
    nodal = study::nodal_average(m.elements, m.node_count(), [&](std::size_t e) {
      const auto& st = r.states_at_max[e];
      return a.field == "von_mises" ? st.von_mises / 1e6 : 100.0 * st.max_principal_strain;
    });
  }
  o.field_label = a.field == "von_mises" ? "von Mises stress" : a.field == "strain" ? "max principal strain" : "displacement";
  o.field_unit = a.field == "von_mises" ? "MPa" : a.field == "strain" ? "%" : "mm";
  o.title = fmt::format("Hinge {} rotated {:g} deg (3-D T10, {} elements, block free)", a.id, angle / deg, m.element_count());
  Eigen::VectorXd u = r.displacement_at_max;
  if (angle < 0) u = -u;  // the sweep runs to +|θ|; a negative angle mirrors its sense (display only)
  const auto deformed = study::boundary_surface(m, u, nodal, o.edges);
  auto undeformed = study::boundary_surface(m, Eigen::VectorXd(), std::vector<double>(nodal.size(), 0.0), false);
  std::vector<viz::SurfaceMesh> scene{deformed};
  for (auto& f : study::hinge_furniture(m, u, angle, o.labels)) scene.push_back(std::move(f));
  if (!a.no_ghost) {
    scene.push_back(std::move(undeformed));
    scene.back().field.clear();
    scene.back().colour = {0.55f, 0.55f, 0.58f, 0.28f};
  }
  o.scale_bar = true;
  const viz::Image image = viz::render_scene(scene, o);
  write_atomically(a.out, [&](const std::string& p) { viz::write_png(p, image); });
  const double lo = *std::min_element(nodal.begin(), nodal.end()), hi = *std::max_element(nodal.begin(), nodal.end());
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
                              {"elements", m.element_count()}}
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

viz::Plot creep_plot(const Study& study, const std::vector<study::HingeRelaxation>& rel) {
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
  const auto sm = blm::make_sensor_model(ctx.model, ctx.study.sensors, ids);
  const auto post = blm::estimate_parameters(ctx.study.prior(), sm, Eigen::VectorXd());
  const blm::Direction axis = ctx.study.rank_direction;
  const std::string fe_name = "f_e," + blm::to_string(axis);
  const blm::ControlProblem cp(ctx.model, ctx.model.x_bar, post.cov, axis, ctx.study.control_options());
  const int constraints = cp.constraint_count();
  const auto opt = cp.solve();
  viz::Plot p;
  std::string list;
  for (int id : ids) list += (list.empty() ? "" : ",") + std::to_string(id);
  p.title = fmt::format("Feasible region of the control law, sensors {} (thesis Fig. 6)", list);
  p.x_label = "actuator force f_a [N]";
  p.y_label = "pull-out force " + fe_name + " [N]";
  const auto opts = ctx.study.control_options();
  const double f0 = std::max(opts.actuator_min, 5.0), f1 = std::min(opts.actuator_max, 60.0);
  viz::Series envelope{"largest admissible " + fe_name, {}, {}, false, false};
  std::map<int, viz::Series> limits;
  std::map<int, double> walls;  // constraints that do not depend on f_e: the f_a where they close
  std::vector<double> last_margin(static_cast<std::size_t>(constraints), 0.0);
  for (int k = 0; k <= 200; ++k) {
    const double fa = f0 + (f1 - f0) * k / 200.0;
    for (int j = 0; j < constraints; ++j) {
      const double m0 = cp.margin(j, fa, 0.0);
      auto& last = last_margin[static_cast<std::size_t>(j)];
      if (std::abs(cp.margin(j, fa, 1.0) - m0) < 1e-12 && k > 0 && (m0 < 0.0) != (last < 0.0)) walls[j] = fa;
      last = m0;
    }
    const double fe = cp.max_external_force(fa);
    if (fe >= 0.0) {
      envelope.x.push_back(fa);
      envelope.y.push_back(fe);
    }
    for (int j = 0; j < constraints; ++j) {
      const double m0 = cp.margin(j, fa, 0.0), m1 = cp.margin(j, fa, 1.0);
      if (!(m1 < m0)) continue;  // only constraints that cap f_e
      const double fej = -m0 / (m1 - m0);
      if (fej < 0.0 || fej > 20.0) continue;
      auto& s = limits[j];
      s.label = fmt::format("f{} {} bound", j / 2 + 1, j % 2 ? "upper" : "lower");
      s.dashed = true;
      s.x.push_back(fa);
      s.y.push_back(fej);
    }
  }
  if (envelope.x.empty())
    throw std::invalid_argument("plot control: the control law is infeasible for sensors " + list + "; nothing to draw");
  p.series.push_back(envelope);
  for (auto& [j, s] : limits)
    if (s.x.size() > 1) p.series.push_back(s);
  const double top = *std::max_element(envelope.y.begin(), envelope.y.end());
  for (const auto& [j, fa] : walls)
    p.series.push_back(
        {fmt::format("f{} {} bound (any f_e)", j / 2 + 1, j % 2 ? "upper" : "lower"), {fa, fa}, {0.0, 1.2 * top}, false, true});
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
  std::vector<double> radius;  ///< per circle of the object, that of the first contact touching it, m
  std::string forces;          ///< the contact forces, "7.68, 3.50, …" (N)
};

GripperPose gripper_pose(const Context& ctx, const reduction::Mechanism& m, const RenderArgs& a) {
  GripperPose g{ctx.study.x_bar, ctx.study.u_nominal, {}, {}, {}};
  if (!a.x.empty()) {
    const auto v = parse_value_list(a.x, Dimension::length, static_cast<int>(g.x.size()), "--x");
    g.x = Eigen::Map<const Eigen::VectorXd>(v.data(), g.x.size());
  }
  g.u(2) = parse_quantity(a.fa, Dimension::force, "--fa");
  g.u(1) = parse_quantity(a.fe, Dimension::force, "--fe");
  if (!(g.u(2) >= 0.0 && g.u(2) <= 200.0)) throw std::invalid_argument(fmt::format("--fa: {:g} N is not valid; expected 0..200 N", g.u(2)));
  g.e = study::grasp_at(ctx.study, m, g.x, g.u);
  if (!g.e.converged) throw NoConvergence("render gripper: " + g.e.message);
  g.radius.assign(static_cast<std::size_t>(m.circles), 0.0);
  for (const auto& c : m.contacts)
    if (g.radius[static_cast<std::size_t>(c.circle)] == 0.0) g.radius[static_cast<std::size_t>(c.circle)] = c.radius;
  for (Eigen::Index i = 0; i < g.e.contact_forces.size(); ++i) g.forces += fmt::format("{}{:.2f}", i ? ", " : "", g.e.contact_forces(i));
  return g;
}

viz::Image gripper_image(const Context& ctx, const reduction::Mechanism& m, const RenderArgs& a, const GripperPose& pose) {
  const auto& [x, u, e, radius, forces] = pose;
  // pins of each body: its hinges' points
  std::vector<std::vector<Eigen::Vector2d>> pins(m.bodies.size());
  for (const auto& h : m.hinges) {
    pins[static_cast<std::size_t>(h.body_a)].push_back(h.point);
    pins[static_cast<std::size_t>(h.body_b)].push_back(h.point);
  }
  for (const auto& c : m.contacts) pins[static_cast<std::size_t>(c.body)].push_back(c.point);
  const auto centres = reduction::circle_centres(m, x, e.q);
  // the thesis gripper's window, grown to hold every pin and circle of a larger one (mm)
  double ymin = -150.0, ymax = 10.0, xreach = 0.0;
  for (std::size_t b = 0; b < pins.size(); ++b)
    for (const auto& p : pins[b]) {
      const Eigen::Vector2d w = 1e3 * reduction::body_point(m, e.q, static_cast<int>(b), p);
      ymin = std::min(ymin, w.y() - 10.0);
      ymax = std::max(ymax, w.y() + 10.0);
      xreach = std::max(xreach, std::abs(w.x()) + 10.0);
    }
  for (int i = 0; i < m.circles; ++i) {
    const double r = 1e3 * radius[static_cast<std::size_t>(i)];
    ymin = std::min(ymin, 1e3 * centres(i, 1) - r - 5.0);
    ymax = std::max(ymax, 1e3 * centres(i, 1) + r + 5.0);
    xreach = std::max(xreach, std::abs(1e3 * centres(i, 0)) + r + 5.0);
  }
  viz::Image image(a.width, a.height);
  viz::plplot_draw(image, [&] {
    pladv(0);
    plschr(0.0, 0.9);
    plvpor(0.10, 0.95, 0.09, 0.92);
    const double aspect = static_cast<double>(a.width) / a.height * (0.87 / 0.84);
    const double half = std::max(0.5 * (ymax - ymin) * aspect, xreach);
    const double span = 2.0 * half / aspect;  // keeps x and y at one scale when x needs the room
    if (span > ymax - ymin) ymin = ymax - span;
    plwind(-half, half, ymin, ymax);
    plscol0(15, 0, 0, 0);
    plscol0(1, 160, 160, 160);
    plscol0(2, 0, 114, 178);
    plscol0(3, 213, 94, 0);
    plscol0(4, 0, 158, 115);
    plcol0(15);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    pllab("x [mm]", "y [mm]", fmt::format("Gripper at f_a = {:g} N, f_e,y = {:g} N (grey: unloaded pose)", u(2), u(1)).c_str());
    auto draw_pose = [&](const Eigen::VectorXd& q, int colour, int style) {
      plcol0(colour);
      pllsty(style);
      for (std::size_t b = 1; b < m.bodies.size(); ++b) {
        if (static_cast<int>(b) == m.object) continue;
        const auto& ps = pins[b];
        for (std::size_t i = 0; i + 1 < ps.size(); ++i) {
          const Eigen::Vector2d p0 = 1e3 * reduction::body_point(m, q, static_cast<int>(b), ps[i]);
          const Eigen::Vector2d p1 = 1e3 * reduction::body_point(m, q, static_cast<int>(b), ps[i + 1]);
          pljoin(p0.x(), p0.y(), p1.x(), p1.y());
        }
      }
      pllsty(1);
    };
    // the unloaded pose: hinges at their neutral angles (solve with no object and no load)
    if (const auto eo = study::unloaded_pose(ctx.study, m); eo.converged) draw_pose(eo.q, 1, 2);
    draw_pose(e.q, 2, 1);
    // surfaces on the ground (the palm, a thumb): 60 mm of each
    plcol0(15);
    for (const auto& c : m.contacts)
      if (c.body == 0) {
        const Eigen::Vector2d p = 1e3 * c.point, t(-c.normal.y(), c.normal.x());
        pljoin(p.x() - 30.0 * t.x(), p.y() - 30.0 * t.y(), p.x() + 30.0 * t.x(), p.y() + 30.0 * t.y());
      }
    // hinges
    plcol0(2);
    for (const auto& h : m.hinges) {
      const Eigen::Vector2d p = 1e3 * reduction::body_point(m, e.q, h.body_b, h.point);
      plarc(p.x(), p.y(), 1.6, 1.6, 0.0, 360.0, 0.0, 0);
    }
    // object circles
    plcol0(4);
    for (int i = 0; i < m.circles; ++i) {
      const double r = 1e3 * radius[static_cast<std::size_t>(i)];
      plarc(1e3 * centres(i, 0), 1e3 * centres(i, 1), r, r, 0.0, 360.0, 0.0, 0);
    }
    // contact forces: arrows from the contact point along the normal, 3 mm per N
    plcol0(3);
    plwidth(2.0);
    for (std::size_t i = 0; i < m.contacts.size(); ++i) {
      const auto& c = m.contacts[i];
      const double f = e.contact_forces(static_cast<Eigen::Index>(i));
      if (f <= 0.0) continue;
      const double phi = c.body == 0 ? 0.0 : e.q(3 * (c.body - 1) + 2);
      const Eigen::Vector2d n(std::cos(phi) * c.normal.x() - std::sin(phi) * c.normal.y(),
                              std::sin(phi) * c.normal.x() + std::cos(phi) * c.normal.y());
      const Eigen::Vector2d centre(1e3 * centres(c.circle, 0), 1e3 * centres(c.circle, 1));
      const Eigen::Vector2d q = centre - 1e3 * c.radius * n;  // the arrow ends at the contact point
      const Eigen::Vector2d p = q - 3.0 * f * n;
      pljoin(p.x(), p.y(), q.x(), q.y());
      const Eigen::Vector2d side(-n.y(), n.x());
      const Eigen::Vector2d h1 = q - 2.5 * n + 1.2 * side, h2 = q - 2.5 * n - 1.2 * side;
      pljoin(q.x(), q.y(), h1.x(), h1.y());
      pljoin(q.x(), q.y(), h2.x(), h2.y());
      plptex(p.x() - 1.0 * n.x(), p.y() - 4.0 * n.y() - 2.0, 1.0, 0.0, 0.5, fmt::format("{:.2f} N", f).c_str());
    }
  });
  return image;
}

}  // namespace

/// The gripper in 3-D (OSMesa): study::gripper_scene at the pose, viewed obliquely, coloured by
/// the hinges' strain.
viz::Image gripper_render(const Context& ctx, const reduction::Mechanism& m, const RenderArgs& a, const GripperPose& pose) {
  study::Scene scene = study::gripper_scene(ctx.study, m, pose.x, pose.e, pose.radius);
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
  o.title =
      fmt::format("Gripper at f_a = {:g} N, f_e,y = {:g} N: hinges deformed by the 2-D FEM at the PRBM's angles", pose.u(2), pose.u(1));
  return viz::render_scene(scene.meshes, o);
}

void render_gripper(const Context& ctx, const reduction::Mechanism& m, const RenderArgs& a) {
  if (a.style != "3d" && a.style != "schematic")
    throw InputError("--style", "\"" + a.style + "\"", "expected 3d (OSMesa render) or schematic (the PRBM's lines)");
  const GripperPose pose = gripper_pose(ctx, m, a);
  const auto image = a.style == "3d" ? gripper_render(ctx, m, a, pose) : gripper_image(ctx, m, a, pose);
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
