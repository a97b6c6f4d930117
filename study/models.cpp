#include "study/models.hpp"

#include "errors/errors.hpp"
#include "fem/material/neo_hookean.hpp"
#include "fem/material/st_venant_kirchhoff.hpp"
#include "fem/threads.hpp"
#include "reduction/mechanism_description.hpp"
#include "reduction/thesis_gripper.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace flexgrip::study {

std::shared_ptr<const fem::MaterialLaw> material_law(const Material& material, LawKind kind) {
  const auto lame = fem::lame_parameters(material.youngs_modulus, material.poisson_ratio);
  if (kind == LawKind::st_venant_kirchhoff) return std::make_shared<fem::StVenantKirchhoff>(lame);
  return std::make_shared<fem::NeoHookean>(lame);
}

namespace {

/// Hinges 1..7 of the study in id order (the joints of the thesis gripper and the ids a
/// [mechanism] names).
std::vector<mesh::HingeGeometry> gripper_hinges(const Study& s) {
  std::vector<mesh::HingeGeometry> hinges;
  for (int id = 1; id <= 7; ++id) {
    const auto it = std::find_if(s.hinges.begin(), s.hinges.end(), [&](const auto& h) { return h.id == id; });
    if (it == s.hinges.end())
      throw InputError(s.source + ": hinges: id " + std::to_string(id) +
                       " is missing; the gripper's PRBM places hinges 1..7 (thesis Table VI) at its joints");
    hinges.push_back(*it);
  }
  return hinges;
}

/// The first of the study's hinges 1..7 that is not the thesis's, or 0.
int first_non_thesis_hinge(const std::vector<mesh::HingeGeometry>& hinges) {
  const auto thesis = mesh::thesis_hinges();
  const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); };
  for (std::size_t i = 0; i < hinges.size() && i < thesis.size(); ++i) {
    const auto &h = hinges[i], &t = thesis[i];
    const auto x = h.sizes(), y = t.sizes();
    for (std::size_t k = 0; k < x.size(); ++k)
      if (!near(x[k], y[k])) return h.id;
  }
  return 0;
}

}  // namespace

std::vector<fem::StrainGauge> gauge_locations(const Study& s) {
  std::vector<fem::StrainGauge> out;
  if (!s.mechanism) return out;
  for (const auto& sensor : s.mechanism->sensors) {
    if (sensor.kind != "strain_gauge") continue;
    const auto h = std::find_if(s.mechanism->hinges.begin(), s.mechanism->hinges.end(), [&](const auto& x) { return x.name == sensor.of; });
    const fem::StrainGauge g = h != s.mechanism->hinges.end() && h->mirrored ? sensor.gauge.mirrored() : sensor.gauge;
    if (std::find(out.begin(), out.end(), g) == out.end()) out.push_back(g);
  }
  return out;
}

std::vector<reduction::HingeModel> spring_models(const Study& s) {
  std::vector<reduction::HingeModel> out;
  for (const auto& sp : s.springs)
    out.push_back(reduction::hinge_model_from_table(sp.id, sp.stiffness, Eigen::Matrix2d::Identity() * sp.support));
  return out;
}

std::vector<reduction::HingeModel> width_corrected(const Study& s, std::vector<reduction::HingeModel> models,
                                                   const std::vector<mesh::HingeGeometry>& hinges) {
  if (!s.gripper.hinge_width_correction || hinges.empty()) return models;
  fem::HingeAnalysisOptions o;  // K0 only: the undeformed tangent
  o.angle_intervals = 0;
  o.axial_loads = {};
  o.support_angles = {};
  const auto solid = fem::analyse_hinges<3>(hinges, material_law(s.material), s.material.youngs_modulus, s.material.poisson_ratio, o,
                                            fem::default_solve_threads());
  for (std::size_t i = 0; i < hinges.size(); ++i) {
    if (!solid[i].converged) throw NoConvergence("hinge width correction: " + solid[i].message);
    for (auto& m : models)
      if (m.id == hinges[i].id && m.fitted_range > 0.0) m = reduction::scaled(m, solid[i].small_angle_stiffness / m.k0);
  }
  return models;
}

std::vector<reduction::HingeModel> hinge_models(const Study& s) {
  if (s.mechanism && s.gripper.hinge_model == "fem") {
    // a [mechanism] names its hinges by id: every TFCH of the study from its FEM, and the springs
    auto out = s.hinges.empty()
                   ? std::vector<reduction::HingeModel>{}
                   : width_corrected(s,
                                     reduction::fem_hinge_models(s.hinges, s.material.youngs_modulus, s.material.poisson_ratio,
                                                                 fem::default_solve_threads(), gauge_locations(s), s.gripper.hinge_stroke),
                                     s.hinges);
    const auto springs = spring_models(s);
    out.insert(out.end(), springs.begin(), springs.end());
    return out;
  }
  const auto hinges = gripper_hinges(s);
  if (s.gripper.hinge_model == "table") {
    auto out = reduction::thesis_table_hinge_models(s.material.youngs_modulus);
    // Table VI is the stiffness of the thesis's hinges: other hinges need their own FEM
    if (const int id = first_non_thesis_hinge(hinges))
      throw InputError(
          fmt::format("{}: gripper.hinge_model: \"table\" is not valid for these hinges; thesis Table VI holds the "
                      "stiffness of the thesis's hinges and hinge {} differs from them (use \"fem\")",
                      s.source, id));
    const auto springs = spring_models(s);
    out.insert(out.end(), springs.begin(), springs.end());
    return out;
  }
  return width_corrected(s,
                         reduction::fem_hinge_models(hinges, s.material.youngs_modulus, s.material.poisson_ratio,
                                                     fem::default_solve_threads(), {}, s.gripper.hinge_stroke),
                         hinges);
}

reduction::Mechanism gripper_mechanism(const Study& s) { return gripper_mechanism(s, hinge_models(s)); }

reduction::Mechanism gripper_mechanism(const Study& s, const std::vector<reduction::HingeModel>& models, reduction::GripperStates* states) {
  validate(s);
  reduction::Mechanism m;
  if (s.mechanism) {
    try {
      m = reduction::build_mechanism(*s.mechanism, models, s.gripper.object_support);
    } catch (const InputError&) {
      rethrow_with_prefix(s.source + ": ");
    }
  } else {
    reduction::GripperGeometry g;
    if (s.link_lengths.size() == 12) {
      g.proximal_length = s.link_lengths[0];
      g.crank_coupler_arm = s.link_lengths[2];
      g.actuation_link = s.link_lengths[7];
      g.crank_link_arm = s.link_lengths[8];
    }
    g.linkage = s.gripper.linkage;
    g.contact_radius = s.gripper.contact_radius;
    g.contact_stiffness = s.gripper.contact_stiffness;
    g.object_support = s.gripper.object_support;
    m = reduction::thesis_gripper(models, g, states);
  }
  m.load_dependence = s.gripper.load_dependence;
  m.friction = s.gripper.friction;
  return m;
}

reduction::Mechanism layout_mechanism(const Study& s) {
  std::vector<reduction::HingeModel> stand_ins;
  if (s.mechanism) {
    const auto gauges = gauge_locations(s);
    for (const auto& h : s.hinges) {
      stand_ins.push_back(reduction::hinge_model_from_table(h.id, 1.0, Eigen::Matrix2d::Identity() * 1e6));
      stand_ins.back().fitted_range = 1.0;  // a TFCH: it carries the gauges (both frames, for mirrored hinges)
      for (const auto& g : gauges)
        for (const auto& where : {g, g.mirrored()})
          stand_ins.back().gauges.push_back({where, Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero()});
    }
    for (const auto& h : s.springs) stand_ins.push_back(reduction::hinge_model_from_table(h.id, 1.0, Eigen::Matrix2d::Identity() * 1e6));
  } else {
    stand_ins = reduction::thesis_table_hinge_models(s.material.youngs_modulus);
  }
  return gripper_mechanism(s, stand_ins);
}

void check_sensors(const Study& s, const blm::BlmModel& model) {
  if (model.sensor_count() < 1) throw InputError(model.name + ": the dataset has no sensor rows");
  for (const auto& c : s.sensors)
    if (c.id > model.sensor_count())
      throw InputError(s.source + ": sensors: id " + std::to_string(c.id) + " is not valid; the dataset '" + model.name +
                       "' has sensor rows 1.." + std::to_string(model.sensor_count()));
  // the layout only: springs stand in for the hinges, whose stiffness no kind depends on (Table VI
  // for the thesis gripper, whose unloaded pose is solved with them; unit springs for a [mechanism])
  const auto m = layout_mechanism(s);
  const auto rows = reduction::describe_mechanism(m).sensors;
  for (const auto& c : s.sensors) {
    if (c.id < 1 || c.id > static_cast<int>(rows.size())) continue;  // a dataset of another gripper: rows checked above
    const auto& row = rows[static_cast<std::size_t>(c.id - 1)];
    const bool same = c.kind == row.kind || (c.kind == "palm_force" && row.kind == "contact_force");
    // the thesis's sensor 10 is a contact_force of the palm, which its tables call palm_force
    if (!same)
      throw InputError(fmt::format("{}: sensors: id {} kind \"{}\" is not valid; the gripper's sensor {} (\"{}\") is a {}", s.source, c.id,
                                   c.kind, c.id, row.name, row.kind == "contact_force" ? "palm_force" : row.kind));
  }
}

reduction::Mechanism frictionless(reduction::Mechanism m) {
  m.friction = 0.0;
  return m;
}

reduction::Equilibrium nominal_grasp(const Study& s, const reduction::Mechanism& m) {
  auto e = reduction::solve_equilibrium(m, s.x_bar, s.u_nominal);
  if (!e.converged) throw NoConvergence("the nominal grasp has no equilibrium: " + e.message);
  return e;
}

std::string contact_name(const reduction::Mechanism& m, int i) {
  const auto& c = m.contacts[static_cast<std::size_t>(i)];
  return c.name.empty() ? std::to_string(i + 1) : fmt::format("{} {}", i + 1, c.name);
}

blm::BlmModel linearise_nominal(const Study& s, const reduction::Mechanism& m, const reduction::Equilibrium& e) {
  for (std::size_t i = 0; i < m.contacts.size(); ++i)
    if (!e.in_contact[i])
      throw InputError(s.source + ": contact " + contact_name(m, static_cast<int>(i)) +
                       " is open in the nominal grasp (object.x_bar, inputs.nominal): its point, normal or radius, or the object's "
                       "circle it touches, place it off the object; the BLM needs every contact engaged at x̄ and ū");
  return reduction::linearise(m, s.x_bar, s.u_nominal, e, "regenerated");
}

blm::BlmModel regenerate_blm(const Study& s) {
  const auto m = frictionless(gripper_mechanism(s));
  try {
    return linearise_nominal(s, m, nominal_grasp(s, m));
  } catch (const NoConvergence&) {
    rethrow_with_prefix("regenerating the BLM: ");
  }
}

double HingeRelaxation::at(double time) const {
  for (std::size_t i = 0; i < times.size(); ++i)
    if (times[i] == time) return stiffness[i];
  throw InputError(fmt::format("hinge {} relaxation: t = {:g} s", id, time), "not computed", "ask hinge_relaxations for it");
}

namespace {

HingeRelaxation spring_relaxation(const reduction::ViscoelasticSpring& sp, const std::vector<double>& times) {
  const double angle = 1e-3;  // rad: IDA on the fitted spring, linear in the angle
  const auto c = reduction::hinge_relaxation(sp.k0, sp.series, angle, times);
  HingeRelaxation h;
  h.id = sp.id;
  h.times = {0.0};  // t = 0⁺: the instantaneous (glassy) stiffness
  h.stiffness = {sp.k0};
  h.times.insert(h.times.end(), times.begin(), times.end());
  for (double m : c.values) h.stiffness.push_back(m / angle);
  h.spring = sp;
  return h;
}

}  // namespace

std::vector<HingeRelaxation> hinge_relaxations(const Study& s, const std::vector<double>& times) {
  std::vector<HingeRelaxation> out;
  for (const auto& sp : reduction::fem_viscoelastic_springs(s.hinges, material_law(s.material), s.prony))
    out.push_back(spring_relaxation(sp, times));
  return out;
}

HingeRelaxation relaxation_curve(const HingeRelaxation& fitted, const std::vector<double>& times) {
  return spring_relaxation(fitted.spring, times);
}

}  // namespace flexgrip::study
