/// @file The stages of a study (study/stages.hpp) in Python: each a function of the study
/// returning its result struct, vectors and matrices as NumPy arrays in SI. The long solves
/// release the GIL; a hinge table's progress callback takes it back for the call.

#include "study/continuum.hpp"
#include "study/dataset_file.hpp"
#include "study/tolerance.hpp"

#include <nlohmann/json.hpp>
#include "blm/control_law.hpp"
#include "blm/sensor_selection.hpp"
#include "errors/errors.hpp"
#include "python/bindings.hpp"
#include "reduction/hinge_model.hpp"
#include "study/models.hpp"
#include "study/run.hpp"
#include "study/solves.hpp"
#include "study/stages.hpp"
#include "study/units.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;

namespace flexgrip::python {
namespace {

using release_gil = py::call_guard<py::gil_scoped_release>;

/// One field of every point of a curve, as a NumPy-ready vector.
template <class Point, class Get>
Eigen::VectorXd column(const std::vector<Point>& points, Get get) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) v(static_cast<Eigen::Index>(i)) = get(points[i]);
  return v;
}

/// A hinge table's per-point gauge strains as a points × gauges matrix.
Eigen::MatrixXd gauge_matrix(const std::vector<fem::HingeCurvePoint>& curve) {
  const Eigen::Index gauges = curve.empty() ? 0 : static_cast<Eigen::Index>(curve.front().gauge_strains.size());
  Eigen::MatrixXd out(static_cast<Eigen::Index>(curve.size()), gauges);
  for (std::size_t i = 0; i < curve.size(); ++i)
    for (Eigen::Index k = 0; k < gauges; ++k) out(static_cast<Eigen::Index>(i), k) = curve[i].gauge_strains[static_cast<std::size_t>(k)];
  return out;
}

study::HingeModelKind model_kind(const std::string& text) {
  if (text == "plane" || text == "2d") return study::HingeModelKind::plane;
  if (text == "solid" || text == "3d") return study::HingeModelKind::solid;
  throw InputError("model", "\"" + text + "\"", "\"plane\" (2-D T6 profile) or \"solid\" (3-D T10 leaves)");
}

study::LawKind law_kind(const std::string& text) {
  if (text == "neo-hookean") return study::LawKind::neo_hookean;
  if (text == "st-venant-kirchhoff") return study::LawKind::st_venant_kirchhoff;
  throw InputError("law", "\"" + text + "\"", "\"neo-hookean\" or \"st-venant-kirchhoff\"");
}

/// The pull-out direction: "x", "y", an angle with its unit ("30 deg", as --direction takes) or
/// a number in rad.
double direction_angle(const py::object& direction) {
  if (py::isinstance<py::str>(direction)) {
    const auto text = direction.cast<std::string>();
    if (text == "x") return blm::angle_of(blm::Direction::x);
    if (text == "y") return blm::angle_of(blm::Direction::y);
    return study::direction_angle(text, "direction");
  }
  return direction.cast<double>();
}

/// The sensor ids of `sensors` (ids or names), or the study's chosen sensors when None.
std::vector<int> sensor_ids(const study::Study& s, const py::object& sensors) {
  if (sensors.is_none()) return s.chosen_sensors();
  std::vector<int> ids;
  for (const auto& item : sensors)
    ids.push_back(py::isinstance<py::str>(item) ? blm::find_sensor(s.sensors, item.cast<std::string>()) : item.cast<int>());
  return ids;
}

void bind_hinges(py::module_& m) {
  py::class_<fem::HingeResponse>(m, "HingeResponse", "One hinge's FEM characterisation. Arrays run over the curve's angles, ascending.")
      .def_readonly("id", &fem::HingeResponse::id)
      .def_readonly("k0", &fem::HingeResponse::small_angle_stiffness, "small-angle stiffness K0, N m/rad")
      .def_readonly("formula_stiffness", &fem::HingeResponse::formula_stiffness, "sum of E I / L of the leaves, N m/rad")
      .def_property_readonly(
          "angles", [](const fem::HingeResponse& r) { return column(r.curve, [](const auto& p) { return p.angle; }); }, "rad")
      .def_property_readonly(
          "moments", [](const fem::HingeResponse& r) { return column(r.curve, [](const auto& p) { return p.moment; }); },
          "about the displaced crossing point, N m")
      .def_property_readonly(
          "tangent_stiffness",
          [](const fem::HingeResponse& r) { return column(r.curve, [](const auto& p) { return p.tangent_stiffness; }); },
          "dM/dtheta, N m/rad")
      .def_property_readonly(
          "centre_shift", [](const fem::HingeResponse& r) { return column(r.curve, [](const auto& p) { return p.centre_shift; }); },
          "|translation| of the crossing point, m")
      .def_property_readonly(
          "translation",
          [](const fem::HingeResponse& r) {
            Eigen::MatrixXd t(static_cast<Eigen::Index>(r.curve.size()), 2);
            for (std::size_t i = 0; i < r.curve.size(); ++i) t.row(static_cast<Eigen::Index>(i)) = r.curve[i].translation.transpose();
            return t;
          },
          "in-plane (x, y) translation of the crossing point per angle, points x 2, m")
      .def_property_readonly(
          "max_principal_strain",
          [](const fem::HingeResponse& r) { return column(r.curve, [](const auto& p) { return p.max_principal_strain; }); })
      .def_property_readonly(
          "root_strain", [](const fem::HingeResponse& r) { return column(r.curve, [](const auto& p) { return p.root_strain; }); },
          "the leaves' structural strain at their ends (fem::root_strain), mesh-converged; 0 in 3-D")
      .def_property_readonly(
          "max_von_mises", [](const fem::HingeResponse& r) { return column(r.curve, [](const auto& p) { return p.max_von_mises; }); }, "Pa")
      .def_property_readonly(
          "gauge_strains", [](const fem::HingeResponse& r) { return gauge_matrix(r.curve); },
          "the options' gauges per angle, points x gauges, engineering strain (2-D)")
      .def_property_readonly(
          "axial_loads", [](const fem::HingeResponse& r) { return column(r.axial, [](const auto& p) { return p.load; }); },
          "N, tension > 0")
      .def_property_readonly(
          "axial_stiffness", [](const fem::HingeResponse& r) { return column(r.axial, [](const auto& p) { return p.stiffness; }); },
          "small-angle stiffness under each axial load, N m/rad")
      .def_property_readonly(
          "support_angles", [](const fem::HingeResponse& r) { return column(r.support, [](const auto& p) { return p.angle; }); }, "rad")
      .def_property_readonly(
          "support_matrices",
          [](const fem::HingeResponse& r) {
            std::vector<Eigen::MatrixXd> out;
            for (const auto& p : r.support) out.push_back(p.matrix);
            return out;
          },
          "condensed stiffness of the moving block at each support angle: 2-D (u_x, u_y, theta) 3x3, 3-D (u_x, "
          "u_y, u_z, a, b, c) 6x6; N/m, N/rad, N m/rad")
      .def_readonly("allowable_strain_angle", &fem::HingeResponse::allowable_strain_angle,
                    "smallest |theta| where the allowable strain is reached, rad (0 if not within theta_max)")
      .def_readonly("allowable_strain_reached", &fem::HingeResponse::allowable_strain_reached)
      .def_readonly("displacement_at_max", &fem::HingeResponse::displacement_at_max, "nodal displacements at +theta_max, m")
      .def_readonly("dofs", &fem::HingeResponse::dofs)
      .def_readonly("elements", &fem::HingeResponse::elements)
      .def_readonly("mirrored", &fem::HingeResponse::mirrored, "the -theta half is the mirror image of the +theta half")
      .def_property_readonly("converged", [](const fem::HingeResponse& r) { return r.converged; })
      .def_readonly("last_converged_angle", &fem::HingeResponse::last_converged_angle, "rad, when the sweep stopped short")
      .def_readonly("message", &fem::HingeResponse::message)
      .def("__repr__", [](const fem::HingeResponse& r) {
        return "HingeResponse(id=" + std::to_string(r.id) + ", K0=" + number(r.small_angle_stiffness) + " N m/rad, " +
               std::to_string(r.curve.size()) + " angles, " + std::to_string(r.dofs) + " DOFs)";
      });

  py::class_<study::HingeTable>(m, "HingeTable", "The FEM characterisation of a study's hinges (`flexgrip hinges`).")
      .def_readonly("hinges", &study::HingeTable::hinges)
      .def_readonly("responses", &study::HingeTable::responses, "one per hinge, in the study's order")
      .def_property_readonly(
          "relaxation_times", [](const study::HingeTable& t) { return t.options.relaxation_times; }, "s")
      .def_readonly("relaxed", &study::HingeTable::relaxed, "per hinge, K(t) at relaxation_times, N m/rad")
      .def_readonly("seconds", &study::HingeTable::seconds, "wall time of the table, s")
      .def_property_readonly("converged", &study::HingeTable::converged)
      .def("response", &study::HingeTable::response, py::arg("id"), py::return_value_policy::reference_internal,
           "The response of hinge `id`; InputError when it is not in the table.")
      .def("__len__", [](const study::HingeTable& t) { return t.responses.size(); });

  m.def(
      "hinge_table",
      [](const study::Study& s, const std::string& model, std::optional<int> hinge, const std::string& law, std::optional<double> max_angle,
         std::optional<int> angle_intervals, int threads, const py::object& progress) {
        study::HingeTableOptions o;
        o.analysis = study::HingeTableOptions::default_analysis(s.gripper.hinge_stroke);  // the models' stroke
        o.model = model_kind(model);
        o.law = law_kind(law);
        o.hinge = hinge;
        o.threads = threads;
        if (max_angle) o.analysis.max_angle = *max_angle;
        if (angle_intervals) o.analysis.angle_intervals = *angle_intervals;
        fem::HingeProgress report;
        if (!progress.is_none()) {
          // shared, so that the table's threads copy the callback without touching its reference count
          auto callback = std::make_shared<py::object>(progress);
          report = [callback](const fem::HingeResponse& r, int done, int total) {
            py::gil_scoped_acquire hold;
            (*callback)(r, done, total);
          };
        }
        py::gil_scoped_release free;
        return study::hinge_table(s, o, report);
      },
      py::arg("study"), py::arg("model") = "plane", py::arg("hinge") = py::none(), py::arg("law") = "neo-hookean",
      py::arg("max_angle") = py::none(), py::arg("angle_intervals") = py::none(), py::arg("threads") = 0, py::arg("progress") = py::none(),
      "The FEM characterisation of the study's hinges: K0, the moment and stiffness over +-max_angle (rad, "
      "default 20 deg in 5 intervals per side), axial-load dependence (+-1 N), support stiffness at 0 and 10 deg, "
      "strain. model: \"plane\" (2-D T6) or \"solid\" (3-D T10); hinge: one id, default all; threads: hinges at "
      "once, 0 = one per core; progress(response, done, total) after each hinge.");
  py::class_<reduction::HingeModel>(m, "HingeModel",
                                    "A hinge reduced from its FEM curve for the PRBM: M(θ) = θ(K0 + θ(m2 + θ m3)), the centre path, "
                                    "the support stiffness and the load dependence (SI)")
      .def_readonly("id", &reduction::HingeModel::id)
      .def_readonly("k0", &reduction::HingeModel::k0, "small-angle stiffness, N·m/rad")
      .def_readonly("m2", &reduction::HingeModel::m2, "N·m/rad²")
      .def_readonly("m3", &reduction::HingeModel::m3, "N·m/rad³")
      .def_readonly("support", &reduction::HingeModel::support, "K_t, 2 x 2, N/m")
      .def_readonly("dk_dn", &reduction::HingeModel::dk_dn, "dK/dN, N·m/rad per N of axial load")
      .def_readonly("fitted_range", &reduction::HingeModel::fitted_range, "|θ| the curve was fitted up to, rad (0: a table model)")
      .def("moment", &reduction::HingeModel::moment, py::arg("theta"), "M(θ), N·m; θ in rad")
      .def("centre_path", &reduction::HingeModel::centre_path, py::arg("theta"), "the moving block's centre shift at θ, 2, m")
      .def("__repr__",
           [](const reduction::HingeModel& h) { return "HingeModel(" + std::to_string(h.id) + ", K0=" + number(h.k0) + " N·m/rad)"; });
  m.def("hinge_models", py::overload_cast<const study::Study&, const study::HingeTable&>(&study::hinge_models), py::arg("study"),
        py::arg("table"), "The gripper's hinge models from a 2-D table with the default analysis.");
}

void bind_control(py::module_& m) {
  py::class_<blm::BlmModel>(m, "BlmModel",
                            "The bi-linear force model f = f_bar + J_f dx + H_f df_a dx + L_f du and its sensors "
                            "s = s_bar + J_s dx (docs/thesis-notes conventions), SI.")
      .def_readonly("name", &blm::BlmModel::name)
      .def_readonly("x_bar", &blm::BlmModel::x_bar, "nominal object parameters, n_x, m")
      .def_readonly("u_bar", &blm::BlmModel::u_bar, "nominal inputs, n_u, N")
      .def_readonly("f_bar", &blm::BlmModel::f_bar, "nominal contact forces, n_c, N")
      .def_readonly("J_f", &blm::BlmModel::J_f, "df/dx, n_c x n_x, N/m")
      .def_readonly("H_f", &blm::BlmModel::H_f, "d2f/df_a dx, n_c x n_x, 1/m")
      .def_readonly("L_f", &blm::BlmModel::L_f, "df/du, n_c x n_u, N/N")
      .def_readonly("s_bar", &blm::BlmModel::s_bar, "nominal sensor readings, n_s, SI")
      .def_readonly("J_s", &blm::BlmModel::J_z, "ds/dx, n_s x n_x, SI/m")
      .def_readonly("actuator", &blm::BlmModel::actuator, "index in u of the controlled actuator force")
      .def("contact_forces", &blm::BlmModel::contact_forces, py::arg("x"), py::arg("u"), "f(x, u), N; x in m, u in N")
      .def("sensor_readings", &blm::BlmModel::sensor_readings, py::arg("x"), "s(x), SI")
      .def(
          "to_json", [](const blm::BlmModel& b) { return study::dataset_to_json(b).dump(2); },
          "The dataset JSON that `flexgrip blm --out` writes and --dataset reads.")
      .def("__repr__", [](const blm::BlmModel& b) {
        return "BlmModel(" + b.name + ", n_x=" + std::to_string(b.param_count()) + ", n_c=" + std::to_string(b.contact_count()) +
               ", n_s=" + std::to_string(b.sensor_count()) + ")";
      });
  m.def(
      "load_dataset", [](const std::string& path) { return study::load_dataset(path); }, py::arg("name_or_path"),
      "A BLM dataset: \"thesis\" (Appendix C) or a dataset JSON file.");
  m.def(
      "resolve_dataset",
      [](const study::Study& s, const std::string& dataset) {
        std::string warning;
        auto model = study::resolve_dataset(s, dataset, warning);
        if (!warning.empty()) PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1);
        return model;
      },
      py::arg("study"), py::arg("dataset") = "",
      "The BLM the study runs on (its [study] dataset, or `dataset`: auto, thesis, regenerated or a file); warns when "
      "the thesis's matrices are used for another design.");
  m.def("regenerate_blm", &study::regenerate_blm, py::arg("study"), release_gil(),
        "The BLM linearised from the study's PRBM at its nominal grasp.");

  py::class_<blm::ControlResult>(m, "ControlResult", "The control law's optimum for one pull-out direction.")
      .def_property_readonly(
          "status", [](const blm::ControlResult& r) { return blm::to_string(r.status); }, "feasible, infeasible or unbounded")
      .def_property_readonly("feasible", [](const blm::ControlResult& r) { return r.status == blm::ControlStatus::feasible; })
      .def_readonly("angle", &blm::ControlResult::angle, "pull-out direction, rad")
      .def_readonly("external_force", &blm::ControlResult::external_force, "largest admissible f_e, N")
      .def_readonly("actuator_force", &blm::ControlResult::actuator_force, "f_a at the optimum, N")
      .def_property_readonly(
          "active",
          [](const blm::ControlResult& r) {
            std::vector<std::string> out;
            for (const auto& c : r.active) out.push_back(blm::to_string(c));
            return out;
          },
          "constraints with zero margin, e.g. \"f1 upper\"")
      .def_readonly("at_actuator_limit", &blm::ControlResult::at_actuator_limit)
      .def_readonly("min_violation", &blm::ControlResult::min_violation, "infeasible: the least worst violation, N")
      .def_readonly("forces", &blm::ControlResult::forces, "estimated contact forces at the optimum, n_c, N")
      .def_readonly("sigma", &blm::ControlResult::sigma, "their standard deviations, n_c, N")
      .def_readonly("iterations", &blm::ControlResult::iterations)
      .def("__repr__", [](const blm::ControlResult& r) {
        return "ControlResult(" + blm::to_string(r.status) + ", f_e=" + number(r.external_force) + " N, f_a=" + number(r.actuator_force) +
               " N)";
      });
  py::class_<blm::SubsetEvaluation>(m, "SubsetEvaluation", "One sensor subset: the control law at x_bar and its Monte-Carlo metrics.")
      .def_readonly("sensors", &blm::SubsetEvaluation::sensors)
      .def_readonly("rank", &blm::SubsetEvaluation::rank, "1 = best")
      .def_readonly("control_x", &blm::SubsetEvaluation::control_x)
      .def_readonly("control_y", &blm::SubsetEvaluation::control_y)
      .def_readonly("eigenvalues_nominal", &blm::SubsetEvaluation::eigenvalues_nominal, "of P_f at u_bar, descending, N^2")
      .def_readonly("eigenvalues_at_optimum", &blm::SubsetEvaluation::eigenvalues_at_optimum, "N^2")
      .def_readonly("sampled", &blm::SubsetEvaluation::sampled, "the Monte-Carlo metrics were computed")
      .def_readonly("mean_abs_param_error", &blm::SubsetEvaluation::mean_abs_param_error, "m")
      .def_readonly("mean_param_error_norm", &blm::SubsetEvaluation::mean_param_error_norm, "m")
      .def_readonly("mean_abs_force_error", &blm::SubsetEvaluation::mean_abs_force_error, "n_c, N");
  py::class_<study::SensorStudy>(m, "SensorStudy", "Every sensor subset ranked, and the greedy selection (`flexgrip sensors`).")
      .def_readonly("all", &study::SensorStudy::all)
      .def_readonly("greedy", &study::SensorStudy::greedy)
      .def_readonly("seconds", &study::SensorStudy::seconds);
  py::class_<study::ControlCases>(m, "ControlCases", "Thesis Table III's three cases (`flexgrip control`).")
      .def_readonly("sensors", &study::ControlCases::sensors, "case 3's")
      .def_property_readonly("round_no_sensors", [](const study::ControlCases& c) { return c.cases.round_no_sensors; })
      .def_property_readonly("shaped_no_sensors", [](const study::ControlCases& c) { return c.cases.shaped_no_sensors; })
      .def_property_readonly("shaped_with_sensors", [](const study::ControlCases& c) { return c.cases.shaped_with_sensors; });

  m.def("sensor_study", &study::sensor_study, py::arg("model"), py::arg("study"), release_gil(),
        "Every sensor subset of the study up to max_subset_size on `model`, ranked, and the greedy selection.");
  m.def(
      "best_sensor_set", [](const blm::BlmModel& b, const study::Study& s) { return study::best_sensor_set(b, s); }, py::arg("model"),
      py::arg("study"), release_gil(), "The study's best_sensors, else the best-ranked subset of max_subset_size.");
  m.def(
      "control_cases",
      [](const blm::BlmModel& b, const study::Study& s, const py::object& sensors) {
        const auto ids = sensor_ids(s, sensors);
        py::gil_scoped_release free;
        return study::control_cases(b, s, ids);
      },
      py::arg("model"), py::arg("study"), py::arg("sensors") = py::none(),
      "Thesis Table III's cases; sensors by id or name, default the study's chosen ones.");
  m.def(
      "evaluate_sensors",
      [](const blm::BlmModel& b, const study::Study& s, const py::object& sensors) {
        const auto ids = sensor_ids(s, sensors);
        py::gil_scoped_release free;
        return blm::evaluate_subset(b, s.prior(), s.sensors, ids, blm::MonteCarloSamples{}, s.selection_options());
      },
      py::arg("model"), py::arg("study"), py::arg("sensors") = py::none(),
      "The control law at x_bar along x and y with these sensors' posterior (no Monte Carlo).");
  m.def(
      "solve_control",
      [](const blm::BlmModel& b, const study::Study& s, const Eigen::VectorXd& x_hat, const Eigen::MatrixXd& P,
         const py::object& direction) {
        const double angle = direction_angle(direction);
        py::gil_scoped_release free;
        return blm::solve_control(b, x_hat, P, angle, s.control_options());
      },
      py::arg("model"), py::arg("study"), py::arg("x_hat"), py::arg("P"), py::arg("direction") = "y",
      "The control law for an estimate x_hat (n_x, m) with covariance P (n_x x n_x, m^2) and the study's bound, "
      "actuator range and z-score; direction \"x\", \"y\" or an angle in rad.");
  m.def("acceleration", &blm::acceleration, py::arg("external_force"), py::arg("mass"), py::arg("safety_factor"),
        "The largest acceleration of thesis eq. 15 (safety factor once), m/s^2; force in N, mass in kg.");
}

void bind_gripper(py::module_& m) {
  py::class_<reduction::Equilibrium>(m, "Equilibrium", "A static equilibrium of the gripper's PRBM.")
      .def_readonly("converged", &reduction::Equilibrium::converged)
      .def_readonly("q", &reduction::Equilibrium::q, "body displacements (u_x, u_y, phi) per body, m, rad")
      .def_readonly("contact_forces", &reduction::Equilibrium::contact_forces, "n_c, N")
      .def_readonly("sensor_readings", &reduction::Equilibrium::sensor_readings, "SI")
      .def_readonly("in_contact", &reduction::Equilibrium::in_contact)
      .def_readonly("iterations", &reduction::Equilibrium::iterations)
      .def_readonly("residual", &reduction::Equilibrium::residual, "N")
      .def_readonly("message", &reduction::Equilibrium::message);
  py::class_<study::GraspCheck>(m, "GraspCheck", "The closed loop on the PRBM over sampled objects.")
      .def_readonly("samples", &study::GraspCheck::samples)
      .def_readonly("held", &study::GraspCheck::held)
      .def_readonly("crushed", &study::GraspCheck::crushed)
      .def_readonly("dropped", &study::GraspCheck::dropped)
      .def_readonly("infeasible", &study::GraspCheck::infeasible)
      .def_readonly("failed", &study::GraspCheck::failed)
      .def_readonly("max_force", &study::GraspCheck::max_force, "N")
      .def_readonly("min_force", &study::GraspCheck::min_force, "N")
      .def_readonly("mean_external_force", &study::GraspCheck::mean_external_force, "N")
      .def_property_readonly(
          "held_percent", [](const study::GraspCheck& g) { return g.samples > 0 ? 100.0 * g.held / g.samples : 0.0; }, "%");
  py::class_<reduction::ContactErrors>(m, "ContactErrors", "One contact's BLM error against the PRBM, relative to f_bar.")
      .def_readonly("mean_linear", &reduction::ContactErrors::mean_linear)
      .def_readonly("p90_linear", &reduction::ContactErrors::p90_linear)
      .def_readonly("max_linear", &reduction::ContactErrors::max_linear)
      .def_readonly("mean_bilinear", &reduction::ContactErrors::mean_bilinear)
      .def_readonly("p90_bilinear", &reduction::ContactErrors::p90_bilinear)
      .def_readonly("max_bilinear", &reduction::ContactErrors::max_bilinear)
      .def_readonly("max_bilinear_abs", &reduction::ContactErrors::max_bilinear_abs, "N");
  py::class_<reduction::BlmComparison>(m, "BlmComparison", "Thesis Fig. 11: the BLM against the frictionless PRBM.")
      .def_readonly("errors", &reduction::BlmComparison::errors, "per contact")
      .def_readonly("kept_all", &reduction::BlmComparison::kept_all)
      .def_readonly("lost_contact", &reduction::BlmComparison::lost_contact)
      .def_readonly("failed", &reduction::BlmComparison::failed);
  py::class_<study::BlmStage>(m, "BlmStage", "PRBM, regenerated BLM, Fig. 11 comparison and grasp check (`flexgrip blm`).")
      .def_readonly("nominal", &study::BlmStage::nominal, "frictionless nominal grasp at x_bar, u_bar")
      .def_readonly("model", &study::BlmStage::model)
      .def_readonly("comparison", &study::BlmStage::comparison)
      .def_readonly("grasp", &study::BlmStage::grasp)
      .def_readonly("seconds", &study::BlmStage::seconds);
  m.def(
      "blm_stage",
      [](const study::Study& s, int samples, int grasp_samples, const study::HingeTable* hinges) {
        return study::blm_stage(s, {samples, grasp_samples}, hinges);
      },
      py::arg("study"), py::arg("samples") = 180, py::arg("grasp_samples") = 200, py::arg("hinges") = nullptr, release_gil(),
      "The PRBM's nominal grasp, the regenerated BLM, its comparison over `samples` objects and the closed-loop "
      "grasp check of `grasp_samples`; hinge models from `hinges` (a 2-D table) when given.");
  m.def(
      "nominal_grasp", [](const study::Study& s) { return study::nominal_grasp(s, study::frictionless(study::gripper_mechanism(s))); },
      py::arg("study"), release_gil(), "The frictionless PRBM holding the nominal object at the nominal inputs.");
  m.def(
      "prbm",
      [](const study::Study& s, const std::optional<Eigen::VectorXd>& x, const std::optional<Eigen::VectorXd>& u) {
        py::gil_scoped_release free;
        return study::grasp_at(s, study::gripper_mechanism(s), x.value_or(s.x_bar), u.value_or(s.u_nominal));
      },
      py::arg("study"), py::arg("x") = py::none(), py::arg("u") = py::none(),
      "The gripper's PRBM (with the study's friction) holding object x (n_x, m; default x_bar) at inputs u (N; "
      "default the nominal), as `flexgrip prbm` solves it; a failed solve is returned with its message.");
  m.def(
      "grasp_check",
      [](const study::Study& s, int samples, const blm::BlmModel* model) {
        py::gil_scoped_release free;
        const auto mechanism = study::gripper_mechanism(s);
        const auto plain = study::frictionless(mechanism);
        const auto nominal = study::nominal_grasp(s, plain);
        const blm::BlmModel blm = model ? *model : study::linearise_nominal(s, plain, nominal);
        return study::check_grasps(mechanism, blm, nominal, s.prior(), s.sensors, study::grasp_check_options(s, samples));
      },
      py::arg("study"), py::arg("samples") = 200, py::arg("model") = nullptr,
      "The closed-loop grasp check of `samples` objects (blm_stage's): the study's chosen sensors read on the PRBM "
      "with their noise, the estimate and the control law on `model` (default the BLM regenerated from the PRBM), "
      "the PRBM under the chosen inputs.");
}

/// study::reduction_error: the PRBM against the whole-gripper continuum.
void bind_reduction_error(py::module_& m) {
  py::class_<study::OutputError>(m, "OutputError", "One output at the nominal grasp, PRBM and continuum.")
      .def_readonly("name", &study::OutputError::name)
      .def_readonly("unit", &study::OutputError::unit, "N, m or rad (a gauge: none)")
      .def_readonly("prbm", &study::OutputError::prbm)
      .def_readonly("continuum", &study::OutputError::continuum)
      .def_property_readonly("relative", &study::OutputError::relative, "(PRBM - continuum) / |continuum|");
  py::class_<study::MatrixError>(m, "MatrixError", "A BLM matrix's relative Frobenius error.")
      .def_readonly("name", &study::MatrixError::name)
      .def_readonly("relative", &study::MatrixError::relative);
  py::class_<study::SampleError>(m, "SampleError", "One contact's error over the sample, N.")
      .def_readonly("contact", &study::SampleError::contact)
      .def_readonly("max", &study::SampleError::max, "N")
      .def_readonly("rms", &study::SampleError::rms, "N")
      .def_readonly("max_relative", &study::SampleError::max_relative, "of the nominal force");
  py::class_<study::ContinuumGraspCheck>(m, "ContinuumGraspCheck",
                                         "The grasp check closed around the continuum, beside the PRBM's (the same objects and noise).")
      .def_readonly("samples", &study::ContinuumGraspCheck::samples)
      .def_readonly("held", &study::ContinuumGraspCheck::held)
      .def_readonly("crushed", &study::ContinuumGraspCheck::crushed)
      .def_readonly("dropped", &study::ContinuumGraspCheck::dropped)
      .def_readonly("infeasible", &study::ContinuumGraspCheck::infeasible)
      .def_readonly("failed", &study::ContinuumGraspCheck::failed)
      .def_readonly("prbm_held", &study::ContinuumGraspCheck::prbm_held)
      .def_readonly("changed", &study::ContinuumGraspCheck::changed, "objects held on one and not on the other")
      .def_readonly("max_force", &study::ContinuumGraspCheck::max_force, "N")
      .def_readonly("min_force", &study::ContinuumGraspCheck::min_force, "N")
      .def_readonly("seconds", &study::ContinuumGraspCheck::seconds);
  py::class_<study::PullOutError>(m, "PullOutError", "The path pull-out (thesis Fig. 15) on the PRBM and on the continuum.")
      .def_readonly("actuator", &study::PullOutError::actuator, "f_a, N")
      .def_readonly("friction", &study::PullOutError::friction, "μ of the path with friction (0: frictionless only)")
      .def_readonly("frictionless", &study::PullOutError::frictionless, "N")
      .def_readonly("path", &study::PullOutError::path, "with the path friction model, N")
      .def_readonly("increments", &study::PullOutError::increments)
      .def_readonly("seconds", &study::PullOutError::seconds);
  py::class_<study::ReductionError>(m, "ReductionError", "The PRBM against the whole gripper as a continuum (`flexgrip reduction-error`).")
      .def_readonly("model", &study::ReductionError::model)
      .def_readonly("contacts", &study::ReductionError::contacts)
      .def_readonly("sensors", &study::ReductionError::sensors)
      .def_readonly("hinge_angles", &study::ReductionError::hinge_angles, "deflections, rad")
      .def_readonly("hinges", &study::ReductionError::hinges)
      .def_readonly("hinge_dofs", &study::ReductionError::hinge_dofs)
      .def_readonly("iterations", &study::ReductionError::iterations)
      .def_readonly("seconds", &study::ReductionError::seconds)
      .def_readonly("matrices", &study::ReductionError::matrices)
      .def_readonly("prbm_blm", &study::ReductionError::prbm_blm)
      .def_readonly("continuum_blm", &study::ReductionError::continuum_blm)
      .def_readonly("prbm_control", &study::ReductionError::prbm_control)
      .def_readonly("continuum_control", &study::ReductionError::continuum_control)
      .def_readonly("sample", &study::ReductionError::sample)
      .def_readonly("sampled", &study::ReductionError::sampled)
      .def_readonly("skipped", &study::ReductionError::skipped)
      .def_readonly("failed", &study::ReductionError::failed)
      .def_readonly("grasp_check", &study::ReductionError::grasp_check)
      .def_readonly("friction_contacts", &study::ReductionError::friction_contacts,
                    "with gripper.friction > 0: the nominal grasp with friction in both models")
      .def_readonly("friction", &study::ReductionError::friction)
      .def_readonly("pull_out", &study::ReductionError::pull_out, "with pull_out > 0: the path pull-out both ways");
  m.def(
      "reduction_error",
      [](const study::Study& s, const std::string& model, int samples, bool blm, int grasp_check, double pull_out) {
        study::ReductionErrorOptions o;
        if (model == "2d")
          o.model = study::HingeModelKind::plane;
        else if (model == "3d")
          o.model = study::HingeModelKind::solid;
        else
          throw InputError("model", "\"" + model + "\"", "expected \"2d\" or \"3d\"");
        o.samples = samples;
        o.blm = blm;
        o.grasp_check = grasp_check;
        o.pull_out = pull_out;
        py::gil_scoped_release free;
        return study::reduction_error(s, o);
      },
      py::arg("study"), py::arg("model") = "2d", py::arg("samples") = 200, py::arg("blm") = true, py::arg("grasp_check") = 0,
      py::arg("pull_out") = 0.0,
      "The study's PRBM against its gripper as a continuum, every TFCH hinge its own FEM (\"2d\": T6, \"3d\": T10): "
      "contact forces, sensors and hinge deflections at the nominal grasp, each BLM matrix's error and the control law on "
      "both (blm), the contact-force error over `samples` objects of the Fig. 11 comparison, the grasp check of "
      "`grasp_check` objects closed around the continuum, and the path pull-out at f_a = `pull_out` N (0: none), frictionless "
      "and at the study's gripper.friction.");
}

void bind_creep(py::module_& m) {
  py::class_<study::HingeRelaxation>(m, "HingeRelaxation", "One hinge's relaxed stiffness K(t).")
      .def_readonly("id", &study::HingeRelaxation::id)
      .def_readonly("times", &study::HingeRelaxation::times, "s; times[0] = 0+")
      .def_readonly("stiffness", &study::HingeRelaxation::stiffness, "N m/rad")
      .def("at", &study::HingeRelaxation::at, py::arg("time"), "K(t) at a computed time (s)");
  py::class_<reduction::HoldState>(m, "HoldState")
      .def_readonly("time", &reduction::HoldState::time, "s")
      .def_readonly("contact_forces", &reduction::HoldState::contact_forces, "N")
      .def_readonly("sensor_readings", &reduction::HoldState::sensor_readings, "SI")
      .def_readonly("actuator_force", &reduction::HoldState::actuator_force, "N");
  py::class_<study::HoldControl>(m, "HoldControl")
      .def_readonly("time", &study::HoldControl::time, "s after the grasp")
      .def_readonly("relaxation", &study::HoldControl::relaxation, "g(t)")
      .def_readonly("control", &study::HoldControl::control);
  py::class_<study::HoldStage>(m, "HoldStage", "The gripper holding the nominal object (`flexgrip creep hold`).")
      .def_property_readonly(
          "states", [](const study::HoldStage& h) { return h.hold.states; }, "t = 0+ first")
      .def_readonly("control", &study::HoldStage::control)
      .def_readonly("friction_note", &study::HoldStage::friction_note)
      .def_readonly("seconds", &study::HoldStage::seconds);
  py::class_<fem::HingeTimeResponse>(m, "HingeTimeResponse", "The viscoelastic FEM of one hinge.")
      .def_readonly("id", &fem::HingeTimeResponse::id)
      .def_readonly("instantaneous_angle", &fem::HingeTimeResponse::instantaneous_angle, "rad")
      .def_readonly("instantaneous_moment", &fem::HingeTimeResponse::instantaneous_moment, "N m")
      .def_readonly("times", &fem::HingeTimeResponse::times, "s")
      .def_readonly("angles", &fem::HingeTimeResponse::angles, "rad")
      .def_readonly("moments", &fem::HingeTimeResponse::moments, "N m")
      .def_readonly("dofs", &fem::HingeTimeResponse::dofs)
      .def_readonly("time_steps", &fem::HingeTimeResponse::time_steps);
  py::class_<study::CreepFem>(m, "CreepFem", "One hinge's viscoelastic FEM against its reduced spring (`flexgrip creep fem`).")
      .def_readonly("times", &study::CreepFem::times, "s")
      .def_readonly("response", &study::CreepFem::response)
      .def_readonly("spring", &study::CreepFem::spring, "the reduced spring's prediction of the same quantity")
      .def_readonly("seconds", &study::CreepFem::seconds);
  py::class_<study::CreepStage>(m, "CreepStage", "Relaxation table, hold and hinge 1's FEM creep (the run's creep stage).")
      .def_readonly("relaxations", &study::CreepStage::relaxations)
      .def_readonly("hold", &study::CreepStage::hold)
      .def_readonly("fem", &study::CreepStage::fem);

  m.def("hinge_relaxations", &study::hinge_relaxations, py::arg("study"), py::arg("times"), release_gil(),
        "Every hinge's K(t) at `times` (s).");
  m.def(
      "hold_stage",
      [](const study::Study& s, const std::string& mode) {
        if (mode != "force" && mode != "position") throw InputError("mode", "\"" + mode + "\"", "\"force\" or \"position\"");
        py::gil_scoped_release free;
        return study::hold_stage(s, mode == "force" ? reduction::HoldMode::force : reduction::HoldMode::position);
      },
      py::arg("study"), py::arg("mode") = "force",
      "The gripper holding the nominal object over 1e5 s (actuator force or slider held) and the control law after "
      "0, 10, 60 and 3600 s.");
  m.def(
      "creep_fem",
      [](const study::Study& s, int hinge, const std::string& held, double value, const std::string& model, double until) {
        study::CreepFemOptions o;
        o.hinge = hinge;
        if (held == "moment")
          o.held = fem::HeldQuantity::moment;
        else if (held == "angle")
          o.held = fem::HeldQuantity::angle;
        else
          throw InputError("held", "\"" + held + "\"", "\"moment\" (creep) or \"angle\" (relaxation)");
        o.value = value;
        o.model = model_kind(model);
        o.until = until;
        py::gil_scoped_release free;
        return study::creep_fem(s, o);
      },
      py::arg("study"), py::arg("hinge") = 1, py::arg("held") = "moment", py::arg("value") = 5e-3, py::arg("model") = "plane",
      py::arg("until") = 1e5, "One hinge's viscoelastic FEM under a held moment (N m) or angle (rad) until `until` s.");
  m.def(
      "creep_stage",
      [](const study::Study& s, const study::BlmStage* blm) { return study::creep_stage(s, blm ? &blm->mechanism : nullptr); },
      py::arg("study"), py::arg("blm") = nullptr, release_gil(),
      "Relaxation table, hold and hinge 1's FEM creep; on `blm`'s gripper (a blm_stage result) when given.");
}

void bind_summary(py::module_& m) {
  py::class_<study::HingeSummary>(m, "HingeSummary")
      .def_readonly("id", &study::HingeSummary::id)
      .def_readonly("stiffness", &study::HingeSummary::stiffness, "K0, N m/rad")
      .def_readonly("stroke", &study::HingeSummary::stroke, "rad")
      .def_readonly("strain", &study::HingeSummary::strain, "the leaves' structural root strain over the stroke (2-D; 3-D: the peak)")
      .def_readonly("peak_strain", &study::HingeSummary::peak_strain,
                    "the elements' largest principal strain (mesh-dependent at sharp roots)")
      .def_readonly("allowable_strain", &study::HingeSummary::allowable_strain)
      .def_readonly("strain_margin", &study::HingeSummary::strain_margin, "1 - strain/allowable");
  py::class_<study::DesignSummary>(m, "DesignSummary", "What limits the design.")
      .def_readonly("hinges", &study::DesignSummary::hinges)
      .def_readonly("least_margin_hinge", &study::DesignSummary::least_margin_hinge)
      .def_readonly("grasp", &study::DesignSummary::grasp)
      .def_readonly("sensors", &study::DesignSummary::sensors)
      .def_readonly("pull_out", &study::DesignSummary::pull_out, "vertical")
      .def_readonly("acceleration", &study::DesignSummary::acceleration, "m/s^2")
      .def_readonly("creep_loss", &study::DesignSummary::creep_loss)
      .def_readonly("hold_time", &study::DesignSummary::hold_time, "s");
  m.def("design_summary", &study::design_summary, py::arg("study"), py::arg("hinges") = nullptr, py::arg("blm") = nullptr,
        py::arg("control_model") = nullptr, py::arg("hold") = nullptr,
        "The design at a glance from the results at hand (each may be None).");
  m.def(
      "run_stages",
      [](const study::Study& s, const std::vector<std::string>& stages, const std::optional<blm::BlmModel>& model) {
        const blm::BlmModel dataset = model ? *model : blm::BlmModel{};
        study::StudyRun run(s, dataset);
        {
          const py::gil_scoped_release unlocked;
          study::run_study(run, study::stages_to_run(s, stages, dataset.name, "stages"));
        }
        py::dict out;  // what ran, by the stage's name; the summary of it all
        const auto put = [&](const char* key, const char* result, auto get) {
          if (run.has(result)) out[key] = py::cast(get());
        };
        put("hinges", "hinges", [&] { return run.hinge_table(); });
        put("hinges-3d", "hinges-3d", [&] { return run.hinge_table_3d(); });
        put("blm", "blm", [&] { return run.blm(); });
        put("creep", "creep", [&] { return run.creep(); });
        put("sensors", "sensors", [&] { return run.sensors(); });
        put("sensors-regenerated", "sensors-regenerated", [&] { return run.sensors_regenerated(); });
        put("control", "control", [&] { return run.control(); });
        put("control-regenerated", "control-regenerated", [&] { return run.control_regenerated(); });
        out["summary"] = run.summary();
        return out;
      },
      py::arg("study"), py::arg("stages"), py::arg("dataset") = py::none(),
      "study::run_study: the stages (run order, each result computed once) on the study with `dataset` as its BLM "
      "(None: no sensors or control stage); "
      "a dict of the results by stage name and 'summary'. flexgrip.run wraps it.");
}

/// study::tolerance_study: the design as printed.
void bind_tolerance(py::module_& m) {
  py::class_<study::BinomialInterval>(m, "BinomialInterval")
      .def_readonly("lower", &study::BinomialInterval::lower)
      .def_readonly("upper", &study::BinomialInterval::upper);
  m.def("clopper_pearson", &study::clopper_pearson, py::arg("successes"), py::arg("trials"), py::arg("confidence") = 0.95,
        "The exact (Clopper-Pearson) interval on a probability.");
  py::class_<study::RuleViolation>(m, "RuleViolation", "One hinge size below a design rule, m.")
      .def_readonly("hinge", &study::RuleViolation::hinge)
      .def_readonly("rule", &study::RuleViolation::rule)
      .def_readonly("value", &study::RuleViolation::value)
      .def_readonly("limit", &study::RuleViolation::limit)
      .def("__str__", &study::RuleViolation::text);
  m.def("check_design_rules", &study::check_design_rules, py::arg("hinges"), py::arg("rules"),
        "Every hinge's leaf thickness, gap and fillet against the rules.");
  py::class_<study::PrintedGripper>(m, "PrintedGripper", "One printed instance: its deviations (m) and its grasps.")
      .def_readonly("index", &study::PrintedGripper::index)
      .def_readonly("thickness", &study::PrintedGripper::thickness)
      .def_readonly("height", &study::PrintedGripper::height)
      .def_readonly("gap", &study::PrintedGripper::gap)
      .def_readonly("modulus_factor", &study::PrintedGripper::modulus_factor)
      .def_readonly("held", &study::PrintedGripper::held)
      .def_readonly("crushed", &study::PrintedGripper::crushed)
      .def_readonly("dropped", &study::PrintedGripper::dropped)
      .def_readonly("infeasible", &study::PrintedGripper::infeasible)
      .def_readonly("failed", &study::PrintedGripper::failed)
      .def_readonly("mean_external_force", &study::PrintedGripper::mean_external_force, "N")
      .def_readonly("contact_forces", &study::PrintedGripper::contact_forces, "its f_bar, N")
      .def_readonly("error", &study::PrintedGripper::error);
  py::class_<study::VarianceShare>(m, "VarianceShare")
      .def_readonly("name", &study::VarianceShare::name)
      .def_readonly("main_effect", &study::VarianceShare::main_effect, "first-order Sobol index")
      .def_readonly("linear", &study::VarianceShare::linear)
      .def_readonly("slope", &study::VarianceShare::slope, "held fraction per standard deviation");
  py::class_<study::ToleranceResult>(m, "ToleranceResult", "The design as printed (`flexgrip tolerance`).")
      .def_readonly("process", &study::ToleranceResult::process)
      .def_readonly("violations", &study::ToleranceResult::violations)
      .def_readonly("hinge_ids", &study::ToleranceResult::hinge_ids)
      .def_readonly("objects", &study::ToleranceResult::objects)
      .def_readonly("instances", &study::ToleranceResult::instances)
      .def_readonly("nominal_held", &study::ToleranceResult::nominal_held)
      .def_readonly("nominal_contact_forces", &study::ToleranceResult::nominal_contact_forces)
      .def_readonly("trials", &study::ToleranceResult::trials)
      .def_readonly("held", &study::ToleranceResult::held)
      .def_readonly("crushed", &study::ToleranceResult::crushed)
      .def_readonly("dropped", &study::ToleranceResult::dropped)
      .def_readonly("p_held", &study::ToleranceResult::p_held)
      .def_readonly("interval", &study::ToleranceResult::interval)
      .def_readonly("design_effect", &study::ToleranceResult::design_effect)
      .def_readonly("external_force_quantiles", &study::ToleranceResult::external_force_quantiles, "5, 50, 95 %, N")
      .def_readonly("shares", &study::ToleranceResult::shares)
      .def_readonly("hinge_solves", &study::ToleranceResult::hinge_solves)
      .def_readonly("seconds", &study::ToleranceResult::seconds);
  m.def(
      "tolerance",
      [](const study::Study& s, int instances, int objects, std::uint64_t seed, int threads, const std::string& hinge_model) {
        study::ToleranceOptions o;
        o.instances = instances;
        o.objects = objects;
        o.seed = seed;
        o.threads = threads;
        if (hinge_model == "interpolated")
          o.hinge_model = study::PrintedHingeModel::interpolated;
        else if (hinge_model == "solved")
          o.hinge_model = study::PrintedHingeModel::solved;
        else
          throw InputError("hinge_model", "\"" + hinge_model + "\"", "expected \"interpolated\" or \"solved\"");
        py::gil_scoped_release free;
        return study::tolerance_study(s, o);
      },
      py::arg("study"), py::arg("instances") = 1000, py::arg("objects") = 200, py::arg("seed") = 11, py::arg("threads") = 0,
      py::arg("hinge_model") = "interpolated",
      "Printed instances of the study's design drawn from its manufacturing process, each under the design's own control "
      "law on sampled objects: P(held) with a Clopper-Pearson interval, which tolerance matters (`flexgrip tolerance`).");
}

}  // namespace

void bind_stages(py::module_& m) {
  bind_hinges(m);
  bind_control(m);
  bind_gripper(m);
  bind_creep(m);
  bind_reduction_error(m);
  bind_tolerance(m);
  bind_summary(m);
}

}  // namespace flexgrip::python
