#include "study/study.hpp"

#include <algorithm>

namespace flexgrip::study {

double Study::z_score() const {
  if (z_score_override) return *z_score_override;
  return blm::z_score(confidence_level, confidence_mode, 2 * contact_count());
}

int Study::contact_count() const { return mechanism ? static_cast<int>(mechanism->contacts.size()) : 5; }

blm::ControlOptions Study::control_options() const {
  blm::ControlOptions o;
  o.z_score = z_score();
  o.force_bound = force_bound;
  o.actuator_min = actuator_min;
  o.actuator_max = actuator_max;
  if (mechanism) {
    const auto& c = mechanism->contacts;
    const bool any = std::any_of(c.begin(), c.end(), [](const auto& x) { return x.crush_force || x.min_force; });
    if (any)
      for (const auto& x : c) {
        o.upper_bounds.push_back(x.crush_force.value_or(force_bound));
        o.lower_bounds.push_back(x.min_force.value_or(0.0));
      }
  }
  return o;
}

blm::SelectionOptions Study::selection_options() const {
  blm::SelectionOptions o;
  o.max_subset_size = max_subset_size;
  o.monte_carlo.samples = monte_carlo_samples;
  o.monte_carlo.seed = seed;
  o.monte_carlo_subsets = monte_carlo_subsets;
  o.control = control_options();
  o.rank_direction = rank_direction;
  return o;
}

blm::Gaussian Study::prior() const { return blm::make_prior(x_bar, sigma); }

std::vector<int> Study::chosen_sensors() const {
  if (!best_sensors.empty()) return best_sensors;
  if (!mechanism) return {2, 8, 10};
  std::vector<int> ids;  // another gripper: its first candidates, as many as a subset may hold
  for (const auto& c : sensors)
    if (static_cast<int>(ids.size()) < max_subset_size) ids.push_back(c.id);
  return ids;
}

namespace {

bool same_hinges(const std::vector<mesh::HingeGeometry>& a, const std::vector<mesh::HingeGeometry>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const auto& x, const auto& y) {
    return x.id == y.id && x.leaf_length == y.leaf_length && x.height == y.height && x.thickness == y.thickness &&
           x.leaf_gap == y.leaf_gap && x.fillet_radius == y.fillet_radius;
  });
}

}  // namespace

std::string design_differences(const Study& s, const Study& t) {
  std::vector<std::string> d;
  if (s.material.youngs_modulus != t.material.youngs_modulus || s.material.poisson_ratio != t.material.poisson_ratio)
    d.push_back("material");
  if (!same_hinges(s.hinges, t.hinges)) d.push_back("hinges");
  // friction is not part of the BLM (it is linearised from the frictionless PRBM)
  const auto& g = s.gripper;
  const auto& h = t.gripper;
  if (s.link_lengths != t.link_lengths || s.mechanism.has_value() != t.mechanism.has_value() || g.hinge_model != h.hinge_model ||
      g.contact_radius != h.contact_radius || g.contact_stiffness != h.contact_stiffness || g.object_support != h.object_support ||
      g.load_dependence != h.load_dependence || (!s.mechanism && g.linkage != h.linkage))
    d.push_back("gripper");
  if (s.x_bar != t.x_bar) d.push_back("object.x_bar");
  if (s.u_nominal != t.u_nominal) d.push_back("inputs.nominal");
  std::string out;
  for (const auto& x : d) out += (out.empty() ? "" : ", ") + x;
  return out;
}

bool same_design(const Study& s, const Study& t) { return design_differences(s, t).empty(); }

}  // namespace flexgrip::study
