#include "study/continuum.hpp"

#include "errors/errors.hpp"
#include "reduction/blm_validation.hpp"
#include "reduction/continuum_deck.hpp"
#include "reduction/continuum_gripper.hpp"
#include "study/models.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace flexgrip::study {

namespace {

double seconds_from(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string sensor_unit(reduction::SensorKind k) {
  switch (k) {
    case reduction::SensorKind::slider_position:
      return "m";
    case reduction::SensorKind::hinge_angle:
      return "rad";
    case reduction::SensorKind::strain_gauge:
      return "";
    default:
      return "N";
  }
}

double relative_frobenius(const Eigen::MatrixXd& prbm, const Eigen::MatrixXd& continuum) {
  const double n = continuum.norm();
  return n > 0.0 ? (prbm - continuum).norm() / n : (prbm - continuum).norm();
}

/// The continuum's FEM hinges: the study's designs; in 2-D each × its model's width correction
/// (the 3-D FEM is what the correction stands for).
template <int Dim>
std::vector<reduction::ContinuumHingeDesign> designs(const Study& s, const reduction::Mechanism& m, const fem::HingeAnalysisOptions& o) {
  std::vector<reduction::ContinuumHingeDesign> out;
  for (const auto& h : s.hinges) {
    const auto used = std::find_if(m.hinges.begin(), m.hinges.end(), [&](const auto& x) { return x.model.id == h.id; });
    if (used == m.hinges.end()) continue;
    double scale = 1.0;
    if (Dim == 2 && s.gripper.hinge_width_correction)  // the model's K0 is the 3-D one: the plane FEM's moduli scaled to it
      scale = used->model.k0 / fem::CondensedHinge<2>(h, material_law(s.material), o).small_angle_stiffness();
    out.push_back({h, scale});
  }
  return out;
}

template <int Dim>
ReductionError solve_both(const Study& s, const ReductionErrorOptions& o, const reduction::Mechanism& m,
                          const reduction::Equilibrium& nominal) {
  ReductionError r;
  r.model = Dim == 2 ? "2-D (T6)" : "3-D (T10)";
  reduction::ContinuumOptions co;
  co.threads = o.threads;
  const auto hinge_designs = designs<Dim>(s, m, co.analysis);
  reduction::ContinuumGripper<Dim> g(m, hinge_designs, material_law(s.material), co);
  r.hinges = static_cast<int>(g.fem_hinges().size());
  const reduction::ContinuumEquilibrium c = g.solve(s.x_bar, s.u_nominal, nominal.q);
  if (!c.equilibrium.converged) throw NoConvergence("reduction error: the continuum gripper's nominal grasp: " + c.equilibrium.message);
  r.hinge_dofs = c.hinge_dofs;
  r.iterations = c.equilibrium.iterations;
  r.seconds = c.seconds;
  for (std::size_t k = 0; k < m.contacts.size(); ++k)
    r.contacts.push_back({contact_name(m, static_cast<int>(k)), "N", nominal.contact_forces(static_cast<Eigen::Index>(k)),
                          c.equilibrium.contact_forces(static_cast<Eigen::Index>(k))});
  for (std::size_t k = 0; k < m.sensors.size(); ++k)
    r.sensors.push_back({fmt::format("{} {}", k + 1, m.sensors[k].name), sensor_unit(m.sensors[k].kind),
                         nominal.sensor_readings(static_cast<Eigen::Index>(k)),
                         c.equilibrium.sensor_readings(static_cast<Eigen::Index>(k))});
  for (int i : g.fem_hinges()) {
    const auto& h = m.hinges[static_cast<std::size_t>(i)];
    r.hinge_angles.push_back({h.name, "rad", reduction::hinge_state(m, nominal.q, i).second - h.neutral,
                              reduction::hinge_state(m, c.equilibrium.q, i).second - h.neutral});
  }

  if (o.blm) {
    const auto t0 = std::chrono::steady_clock::now();
    r.prbm_blm = linearise_nominal(s, m, nominal);
    r.continuum_blm = g.linearise(s.x_bar, s.u_nominal, c);
    r.blm_seconds = seconds_from(t0);
    const auto& a = r.prbm_blm;
    const auto& b = r.continuum_blm;
    r.matrices = {{"f̄", relative_frobenius(a.f_bar, b.f_bar)}, {"J_f", relative_frobenius(a.J_f, b.J_f)},
                  {"H_f", relative_frobenius(a.H_f, b.H_f)},   {"L_f", relative_frobenius(a.L_f, b.L_f)},
                  {"s̄", relative_frobenius(a.s_bar, b.s_bar)}, {"J_z", relative_frobenius(a.J_z, b.J_z)}};
    const auto ids = s.chosen_sensors();
    const auto control = [&](const blm::BlmModel& model) {
      const blm::Posterior p = posterior(model, s, ids);
      return blm::solve_control(model, p.mean, p.cov, s.rank_direction, s.control_options());
    };
    r.prbm_control = control(a);
    r.continuum_control = control(b);
  }

  if (o.samples > 0) {
    const auto t0 = std::chrono::steady_clock::now();
    // the Fig. 11 comparison's objects and actuator forces
    const blm::BlmModel& reference = o.blm ? r.prbm_blm : linearise_nominal(s, m, nominal);
    const auto comparison = reduction::compare_blm_with_prbm(m, reference, nominal, comparison_options(s, o.samples));
    const auto nc = static_cast<std::size_t>(m.contacts.size());
    std::vector<double> sum(nc, 0.0);
    r.sample.resize(nc);
    for (std::size_t k = 0; k < nc; ++k) r.sample[k].contact = r.contacts[k].name;
    for (const auto& sample : comparison.samples) {
      if (!sample.converged || !sample.all_contacts) {
        ++r.skipped;
        continue;
      }
      const reduction::Equilibrium e = reduction::solve_equilibrium(m, sample.x, sample.u, &nominal, &s.x_bar, &s.u_nominal);
      const auto cs = g.solve(sample.x, sample.u, e.q);
      if (!cs.equilibrium.converged) {
        ++r.failed;
        continue;
      }
      ++r.sampled;
      for (std::size_t k = 0; k < nc; ++k) {
        const auto i = static_cast<Eigen::Index>(k);
        const double d = std::abs(e.contact_forces(i) - cs.equilibrium.contact_forces(i));
        r.sample[k].max = std::max(r.sample[k].max, d);
        r.sample[k].max_relative = std::max(r.sample[k].max_relative, d / r.contacts[k].continuum);  // of the nominal force
        sum[k] += d * d;
      }
    }
    for (std::size_t k = 0; k < nc; ++k) r.sample[k].rms = r.sampled > 0 ? std::sqrt(sum[k] / r.sampled) : 0.0;
    r.sample_seconds = seconds_from(t0);
  }
  return r;
}

}  // namespace

ContinuumGrasp continuum_grasp(const Study& s, const reduction::Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u,
                               const reduction::Equilibrium& start) {
  reduction::ContinuumOptions co;
  reduction::ContinuumGripper<2> g(m, designs<2>(s, m, co.analysis), material_law(s.material), co);
  const auto c = g.solve(x, u, start.q);
  if (!c.equilibrium.converged) throw NoConvergence("the gripper as a continuum: " + c.equilibrium.message);
  ContinuumGrasp out;
  out.equilibrium = c.equilibrium;
  for (std::size_t k = 0; k < g.fem_hinges().size(); ++k) {
    auto& h = g.hinge(static_cast<int>(k));
    HingeProfileField f;
    f.hinge = g.fem_hinges()[k];
    f.displacement = h.displacements();
    for (const auto& st : h.element_states()) f.strain.push_back(st.max_principal_strain);
    out.fields.push_back(std::move(f));
  }
  return out;
}

namespace {

/// What a continuum of the study's gripper needs.
void require_continuum(const Study& s) {
  validate(s);
  if (s.gripper.hinge_model == "table")
    throw InputError("gripper.hinge_model", "\"table\"",
                     "expected \"fem\": the continuum meshes the hinges that the PRBM's FEM hinge models stand for");
  if (s.hinges.empty())
    throw InputError("hinges", "none",
                     "expected at least one TFCH hinge in the study: the continuum meshes each one (its [[springs]] stay springs)");
}

}  // namespace

ReductionError reduction_error(const Study& s, const ReductionErrorOptions& o, const reduction::Mechanism* mechanism,
                               const reduction::Equilibrium* nominal) {
  require_continuum(s);
  if (o.samples < 0 || o.samples > 100000) throw InputError("samples", std::to_string(o.samples), "expected 0..100000 objects");
  const reduction::Mechanism own = mechanism ? reduction::Mechanism{} : frictionless(gripper_mechanism(s));
  const reduction::Mechanism& m = mechanism ? *mechanism : own;
  const reduction::Equilibrium own_nominal = nominal ? reduction::Equilibrium{} : nominal_grasp(s, m);
  const reduction::Equilibrium& n = nominal ? *nominal : own_nominal;
  return o.model == HingeModelKind::solid ? solve_both<3>(s, o, m, n) : solve_both<2>(s, o, m, n);
}

CalculixGripper calculix_gripper(const Study& s, const CalculixGripperOptions& o) {
  require_continuum(s);
  if (o.increments < 1 || o.increments > 1000) throw InputError("increments", std::to_string(o.increments), "expected 1..1000");
  const reduction::Mechanism m = frictionless(gripper_mechanism(s));
  const reduction::Equilibrium nominal = nominal_grasp(s, m);
  reduction::ContinuumOptions co;
  co.threads = o.threads;
  co.analysis.mesh_3d = o.mesh;
  reduction::ContinuumGripper<3> g(m, designs<3>(s, m, co.analysis), material_law(s.material, LawKind::st_venant_kirchhoff), co);
  const auto c = g.solve(s.x_bar, s.u_nominal, nominal.q);
  if (!c.equilibrium.converged) throw NoConvergence("the gripper as a 3-D continuum (St Venant–Kirchhoff): " + c.equilibrium.message);
  CalculixGripper out;
  out.hinges = static_cast<int>(g.fem_hinges().size());
  out.hinge_dofs = c.hinge_dofs;
  out.iterations = c.equilibrium.iterations;
  out.seconds = c.seconds;
  for (int k = 0; k < out.hinges; ++k) {
    out.nodes += g.hinge(k).mesh().node_count();
    out.elements += g.hinge(k).mesh().element_count();
  }
  reduction::GripperDeckOptions d;
  d.youngs_modulus = s.material.youngs_modulus;
  d.poisson_ratio = s.material.poisson_ratio;
  d.anchor_distance = o.anchor_distance;
  d.increments = o.increments;
  d.title = fmt::format("flexgrip gripper ({}), f_a = {:g} N", s.material.name, s.u_nominal(reduction::actuator_input));
  d.notes.push_back(fmt::format("leaves meshed {}x{}x{} (along, across, layers), grading {:g}; *ELASTIC E = {:g} Pa, nu = {:g}",
                                o.mesh.divisions_along, o.mesh.divisions_across, o.mesh.layers, o.mesh.grading, d.youngs_modulus,
                                d.poisson_ratio));
  for (std::size_t k = 0; k < m.contacts.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    out.contacts.push_back({contact_name(m, static_cast<int>(k)), "N", nominal.contact_forces(i), c.equilibrium.contact_forces(i)});
    d.notes.push_back(fmt::format("flexgrip's continuum on this mesh: contact {} \"{}\" {:.9g} N (the PRBM: {:.9g} N)", k + 1,
                                  out.contacts.back().name, out.contacts.back().continuum, out.contacts.back().prbm));
  }
  out.deck = reduction::to_ccx_deck(g, s.x_bar, s.u_nominal, nominal.q, d);
  return out;
}

}  // namespace flexgrip::study
