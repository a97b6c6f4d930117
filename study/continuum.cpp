#include "study/continuum.hpp"

#include "errors/errors.hpp"
#include "reduction/blm_validation.hpp"
#include "reduction/continuum_deck.hpp"
#include "reduction/continuum_gripper.hpp"
#include "reduction/pull_out.hpp"
#include "study/grasp_check.hpp"
#include "study/models.hpp"
#include "study/solves.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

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

/// The grasp check with the continuum as the gripper: each of the PRBM's check's objects read by
/// the continuum's sensors (the same noise), estimated and controlled on the PRBM's BLM, its
/// inputs applied to the continuum.
template <int Dim>
ContinuumGraspCheck closed_loop(const Study& s, const ReductionErrorOptions& o, const reduction::Mechanism& m,
                                const reduction::Equilibrium& nominal, const blm::BlmModel& model, reduction::ContinuumGripper<Dim>& g) {
  const auto t0 = std::chrono::steady_clock::now();
  const GraspCheckOptions go = grasp_check_options(s, o.grasp_check);
  const GraspCheck prbm = check_grasps(m, model, nominal, s.prior(), s.sensors, go);
  const blm::SensorModel sm = blm::make_sensor_model(model, s.sensors, go.sensors);
  ContinuumGraspCheck out;
  out.samples = prbm.samples;
  out.prbm_held = prbm.held;
  out.prbm_crushed = prbm.crushed;
  out.prbm_dropped = prbm.dropped;
  out.prbm_infeasible = prbm.infeasible;
  out.prbm_failed = prbm.failed;
  out.prbm_margins = prbm.margins;
  out.min_force = std::numeric_limits<double>::infinity();
  for (int k = 0; k < prbm.samples; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const blm::ParamVector& x = prbm.objects[i];
    const bool prbm_held = prbm.margins[i] > 0.0;
    const auto fail = [&](double reached = 0.0) {
      ++out.failed;
      out.reached.push_back(reached);
      out.margins.push_back(-go.control.force_bound);
      if (prbm_held) ++out.changed;
    };
    // the robot reads the gripper it holds: the continuum at (x, ū), with the sample's noise
    const reduction::Equilibrium e0 = reduction::solve_equilibrium(m, x, s.u_nominal, &nominal, &s.x_bar, &s.u_nominal);
    if (!e0.converged || prbm.noises[i].size() != go.sensors.size()) {
      fail();
      continue;
    }
    const auto c0 = g.solve(x, s.u_nominal, e0.q);
    if (!c0.equilibrium.converged) {
      fail();
      continue;
    }
    Eigen::VectorXd z(static_cast<Eigen::Index>(go.sensors.size()));
    for (std::size_t j = 0; j < go.sensors.size(); ++j)
      z(static_cast<Eigen::Index>(j)) = c0.equilibrium.sensor_readings(go.sensors[j] - 1) + prbm.noises[i][j];
    const blm::Posterior post = blm::estimate_parameters(s.prior(), sm, z);
    const blm::ControlResult c = blm::solve_control(model, post.mean, post.cov, go.direction, go.control);
    if (c.status != blm::ControlStatus::feasible) {
      ++out.infeasible;
      out.reached.push_back(0.0);
      out.margins.push_back(-c.min_violation);
      if (prbm_held) ++out.changed;
      continue;
    }
    blm::InputVector u = model.u_bar;
    u(model.actuator) = c.actuator_force;
    const Eigen::Vector2d pull = blm::pull_out_direction(c.angle);
    u(0) = c.external_force * pull.x();
    u(1) = c.external_force * pull.y();
    const reduction::Equilibrium e1 = reduction::solve_equilibrium(m, x, u, &e0, &x, &s.u_nominal);
    auto c1 = g.solve(x, u, e1.converged ? e1.q : c0.equilibrium.q);
    if (!c1.equilibrium.converged) {
      // from the continuum's grasp at ū along the straight path to u, the step halved where a
      // solve fails: the inputs the continuum carries (a leaf that buckles stops it short)
      // (a failed solve leaves the hinges cold: the next places them at its start, the last converged state)
      Eigen::VectorXd q = c0.equilibrium.q;
      double done = 0.0, step = 0.25;
      std::string why = c1.equilibrium.message;
      while (done < 1.0 && step > 1.0 / 32) {
        const double to = std::min(1.0, done + step);
        const blm::InputVector ut = s.u_nominal + to * (u - s.u_nominal);
        const auto ct = g.solve(x, ut, q, {}, false);
        if (ct.equilibrium.converged) {
          done = to;
          q = ct.equilibrium.q;
          c1 = ct;
        } else {
          why = ct.equilibrium.message;
          step *= 0.5;
        }
      }
      if (done < 1.0) {
        ++out.short_of_inputs;
        if (out.first_failure.empty())
          out.first_failure = fmt::format("object {}: the continuum carries {:.0f} % of the chosen inputs: {}", k + 1, 100.0 * done, why);
        fail(done);
        continue;
      }
    }
    const reduction::Equilibrium& e = c1.equilibrium;
    bool crushed = false;
    double margin = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < e.contact_forces.size(); ++j) {
      const double bound = go.control.upper_bound(static_cast<int>(j));
      crushed = crushed || e.contact_forces(j) > bound;
      margin = std::min({margin, e.signed_contact_forces(j), bound - e.contact_forces(j)});
    }
    out.margins.push_back(margin);
    out.reached.push_back(1.0);
    const bool dropped = !std::all_of(e.in_contact.begin(), e.in_contact.end(), [](bool b) { return b; });
    out.crushed += crushed;
    out.dropped += dropped;
    const bool held = !crushed && !dropped;
    out.held += held;
    out.changed += held != prbm_held;
    out.max_force = std::max(out.max_force, e.contact_forces.maxCoeff());
    out.min_force = std::min(out.min_force, e.contact_forces.minCoeff());
  }
  if (!std::isfinite(out.min_force)) out.min_force = 0.0;
  out.seconds = seconds_from(t0);
  return out;
}

/// The path pull-out (study::pull_out_curve's path: held frictionless at f_a = 2 N, closed on to
/// f_a with friction, pulled until the palm lets go) on the PRBM and on the continuum `g`.
template <int Dim>
PullOutError path_pull_outs(const Study& s, const reduction::Mechanism& m, double fa, reduction::ContinuumGripper<Dim>& g) {
  const auto t0 = std::chrono::steady_clock::now();
  constexpr double start_actuator = 2.0;
  PullOutError out;
  out.actuator = fa;
  out.friction = s.gripper.friction;
  blm::InputVector u0;
  const reduction::Equilibrium e0 = path_start(s, m, start_actuator, u0);
  blm::InputVector u = s.u_nominal;
  u(reduction::actuator_input) = fa;
  reduction::PathPullOutOptions po;
  po.palm = palm_contact(m);
  po.tolerance = 1e-5;  // N: the release bisected to 10 μN on both (the calibration's 1e-8 N is for its differences)
  const auto release = [&](double mu, bool continuum) {
    const std::vector<double> mus(m.contacts.size(), mu);
    if (!continuum) {
      const auto r = reduction::palm_release_along_path(m, s.x_bar, u, mus, e0, u0, po);
      if (!r.converged)
        throw NoConvergence(fmt::format("reduction error: the PRBM's pull-out at f_a = {:g} N, μ = {:g}: {}", fa, mu, r.message));
      return r.release;
    }
    // each path from the continuum's own start, its hinges placed there afresh
    const auto c0 = g.solve(s.x_bar, u0, e0.q);
    if (!c0.equilibrium.converged)
      throw NoConvergence(
          fmt::format("reduction error: the continuum at the pull-out's start (f_a = {:g} N): {}", start_actuator, c0.equilibrium.message));
    const auto r = reduction::palm_release_along_path(
        m, s.x_bar, u, c0.equilibrium, u0,
        [&](const blm::InputVector& v, const reduction::Equilibrium& from, reduction::FrictionHistory& h) {
          return g.solve_increment(s.x_bar, v, from.q, mus, h).equilibrium;
        },
        po);
    out.increments += r.increments;
    if (!r.converged)
      throw NoConvergence(fmt::format("reduction error: the continuum's pull-out at f_a = {:g} N, μ = {:g}: {}", fa, mu, r.message));
    return r.release;
  };
  out.frictionless.prbm = release(0.0, false);
  out.frictionless.continuum = release(0.0, true);
  if (out.friction > 0.0) {
    out.path.prbm = release(out.friction, false);
    out.path.continuum = release(out.friction, true);
  }
  out.seconds = seconds_from(t0);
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
  if (o.blm && o.grasp_check > 0) r.grasp_check = closed_loop(s, o, m, nominal, r.prbm_blm, g);
  if (s.gripper.friction > 0.0) {
    // the study's own gripper, friction on both sides, from the frictionless grasps
    const reduction::Mechanism mf = gripper_mechanism(s);
    const reduction::Equilibrium pf = reduction::solve_equilibrium(mf, s.x_bar, s.u_nominal, &nominal, &s.x_bar, &s.u_nominal);
    if (!pf.converged) throw NoConvergence("reduction error: the PRBM's nominal grasp with friction: " + pf.message);
    reduction::ContinuumGripper<Dim> gf(mf, designs<Dim>(s, mf, co.analysis), material_law(s.material), co);
    const auto cf = gf.solve(s.x_bar, s.u_nominal, pf.q);
    if (!cf.equilibrium.converged)
      throw NoConvergence("reduction error: the continuum gripper's nominal grasp with friction: " + cf.equilibrium.message);
    r.friction = s.gripper.friction;
    r.friction_iterations = cf.equilibrium.iterations;
    for (std::size_t k = 0; k < m.contacts.size(); ++k)
      r.friction_contacts.push_back({contact_name(m, static_cast<int>(k)), "N", pf.contact_forces(static_cast<Eigen::Index>(k)),
                                     cf.equilibrium.contact_forces(static_cast<Eigen::Index>(k))});
  }
  if (o.pull_out > 0.0) r.pull_out = path_pull_outs(s, m, o.pull_out, g);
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
  if (o.grasp_check < 0 || o.grasp_check > 100000)
    throw InputError("grasp_check", std::to_string(o.grasp_check), "expected 0..100000 objects");
  if (o.pull_out != 0.0 && !(o.pull_out > 2.0 && o.pull_out >= s.actuator_min && o.pull_out <= s.actuator_max))
    throw InputError("pull_out", fmt::format("{:g} N", o.pull_out),
                     fmt::format("expected an actuator force above the path's start (2 N) within the study's range {:g}–{:g} N (0: none)",
                                 s.actuator_min, s.actuator_max));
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
