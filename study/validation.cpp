#include "study/validation.hpp"

#include "blm/thesis_dataset.hpp"
#include "errors/errors.hpp"
#include "study/grasp_check.hpp"
#include "study/models.hpp"

#include <fmt/format.h>

#include <cmath>

namespace flexgrip::study {

std::vector<TestObject> thesis_test_objects() {
  return {{"nominal", blm::thesis_dataset().x_bar}, {"variation 1", blm::thesis_variation_1()}, {"variation 2", blm::thesis_variation_2()}};
}

double thesis_pull_out_gap(double fa) { return 2.0 + (fa - 20.0) * (8.0 - 2.0) / (47.0 - 20.0); }

namespace {

int contact_named(const reduction::Mechanism& m, const std::string& name) {
  for (std::size_t i = 0; i < m.contacts.size(); ++i)
    if (m.contacts[i].name == name) return static_cast<int>(i);
  throw InputError("validation: the gripper has no contact named \"" + name +
                   "\"; the thesis's experiments read the left proximal, left distal and palm contacts");
}

/// The palm's onset over the scan (each solve from the last, frictionless): the last open →
/// closed transition bisected to 0.01 N, and apart from it whether the palm is closed at the
/// scan's start and with what force (the object support spring's preload, not an onset).
void palm_onset(const Study& s, const reduction::Mechanism& m, const blm::ParamVector& x, int palm, PalmOnset& o) {
  const auto p = static_cast<std::size_t>(palm);
  blm::InputVector u = s.u_nominal;
  u(reduction::actuator_input) = o.scan_from;
  reduction::Equilibrium last = closing_from_open(s, m, x, u);  // as the experiment: closing on the placed object
  if (!last.converged) {
    o.actuator = -2.0;
    return;
  }
  o.closed_at_start = last.in_contact[p];
  o.preload = o.closed_at_start ? last.contact_forces(palm) : 0.0;
  o.actuator = o.closed_at_start ? 0.0 : -1.0;
  double at = o.scan_from;
  const double step = 0.5;
  while (at < o.scan_to) {
    const double next = std::min(o.scan_to, at + step);
    blm::InputVector v = u, w = u;
    v(reduction::actuator_input) = next;
    w(reduction::actuator_input) = at;
    const reduction::Equilibrium e = reduction::solve_equilibrium(m, x, v, &last, &x, &w);
    if (!e.converged) {
      o.actuator = -2.0;
      return;
    }
    if (e.in_contact[p] && !last.in_contact[p]) {  // closes in (at, next]
      double lo = at, hi = next;
      while (hi - lo > 0.01) {
        const double mid = 0.5 * (lo + hi);
        v(reduction::actuator_input) = mid;
        const reduction::Equilibrium b = reduction::solve_equilibrium(m, x, v, &last, &x, &w);
        if (!b.converged) break;
        (b.in_contact[p] ? hi : lo) = mid;
      }
      o.actuator = 0.5 * (lo + hi);
    } else if (!e.in_contact[p] && o.actuator == 0.0) {
      o.actuator = -1.0;  // the preloaded palm opened: an onset must follow
    }
    last = e;
    at = next;
  }
}

}  // namespace

namespace {

/// The thesis's test objects, for a study whose object has their parameters.
std::vector<TestObject> test_objects_for(const Study& s) {
  auto objects = thesis_test_objects();
  if (s.x_bar.size() != objects[0].x.size())
    throw InputError(fmt::format("validation: the study's object has {} parameters; the thesis's test objects have {}", s.x_bar.size(),
                                 objects[0].x.size()));
  return objects;
}

}  // namespace

std::vector<ControlExperiment> thesis_control_experiments(const Study& s, const reduction::Mechanism& m) {
  const int palm = contact_named(m, "palm"), proximal = contact_named(m, "left proximal"), distal = contact_named(m, "left distal");
  const auto objects = test_objects_for(s);
  std::vector<ControlExperiment> out;
  // Table IV: the control law on the study's own BLM, sensors 2, 8, 10, vertical pull-out
  const reduction::Equilibrium nominal = nominal_grasp(s, m);
  const blm::BlmModel model = linearise_nominal(s, m, nominal);
  const std::vector<int> ids{2, 8, 10};
  const blm::SensorModel sm = blm::make_sensor_model(model, s.sensors, ids);
  // thesis Table IV: measured, {simulated}
  const double table[3][10] = {{5.8, 39, 14.5, 11.7, 4.3, 4.4, 37, 15.0, 7.8, 0.3},
                               {4.9, 38, 10.9, 13.1, 6.2, 5.9, 38, 8.3, 14.9, 0.4},
                               {6.3, 39, 15.2, 8.0, 3.9, 4.3, 37, 15.1, 5.9, 0.3}};
  for (std::size_t k = 0; k < objects.size(); ++k) {
    ControlExperiment e;
    e.object = objects[k].name;
    const double* t = table[k];
    e.measured_fe = t[0], e.measured_fa = t[1], e.measured_f1 = t[2], e.measured_f2 = t[3], e.measured_f5 = t[4];
    e.thesis_fe = t[5], e.thesis_fa = t[6], e.thesis_f1 = t[7], e.thesis_f2 = t[8], e.thesis_f5 = t[9];
    const auto g = study::grasp_under_control(
        m, model, nominal, s.prior(), sm, ids, objects[k].x, [](int) { return 0.0; }, blm::Direction::y, s.control_options());
    e.feasible = g.status == study::ControlledGrasp::Status::applied || g.status == study::ControlledGrasp::Status::applied_failed;
    if (e.feasible) e.external_force = g.control.external_force, e.actuator_force = g.control.actuator_force;
    e.converged = g.status == study::ControlledGrasp::Status::applied;
    if (e.converged) {
      e.f1 = g.applied.contact_forces(proximal);
      e.f2 = g.applied.contact_forces(distal);
      e.f5 = g.applied.contact_forces(palm);
    }
    out.push_back(e);
  }
  return out;
}

ThesisValidation validate_thesis(const Study& s) {
  ThesisValidation v;
  const reduction::Mechanism m = frictionless(gripper_mechanism(s));
  const int palm = contact_named(m, "palm");
  const auto objects = test_objects_for(s);
  const double thesis_onsets[] = {15.0, 8.0, 25.0};
  for (std::size_t k = 0; k < objects.size(); ++k) {
    PalmOnset o;
    o.object = objects[k].name;
    o.thesis = thesis_onsets[k];
    palm_onset(s, m, objects[k].x, palm, o);
    v.onsets.push_back(o);
  }

  v.blm_source = "regenerated from the study's PRBM";
  v.experiments = thesis_control_experiments(s, m);

  // Fig. 15: μ from the 2 N gap at 20 N, the curve to 47 N
  try {
    const double mu = fit_path_friction(s, gripper_mechanism(s), 20.0, v.gap_at_20);
    v.pull_out = pull_out_curve(s, gripper_mechanism(s), {20.0, 25.0, 30.0, 35.0, 40.0, 47.0}, mu);
  } catch (const InputError& e) {
    v.pull_out_problem = e.what();
  } catch (const NoConvergence& e) {
    v.pull_out_problem = e.what();
  }
  return v;
}

}  // namespace flexgrip::study
