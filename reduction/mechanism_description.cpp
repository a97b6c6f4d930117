#include "reduction/mechanism_description.hpp"

#include "errors/errors.hpp"

#include <algorithm>
#include <string>

namespace flexgrip::reduction {

namespace {

/// "a, b, c" of the names.
template <class T>
std::string names_of(const std::vector<T>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i.name;
  return out.empty() ? "(none)" : out;
}

/// Index of the item called `name`, or an InputError at `field` listing the names of `what`.
template <class T>
int resolve(const std::vector<T>& items, const std::string& name, const std::string& field, const std::string& what) {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<int>(i);
  throw InputError(field, "\"" + name + "\"", "the " + what + " are " + names_of(items));
}

template <class T>
void unique_names(const std::vector<T>& items, const std::string& field) {
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].name.find_first_not_of(" \t") == std::string::npos)
      throw InputError(field + "[" + std::to_string(i) + "].name", "\"" + items[i].name + "\"",
                       "expected a name (sensors, reports and --set refer to it by name)");
    for (std::size_t j = 0; j < i; ++j)
      if (items[i].name == items[j].name)
        throw InputError(field + "[" + std::to_string(i) + "].name", "\"" + items[i].name + "\"", "it is used twice; names must be unique");
  }
}

}  // namespace

Mechanism build_mechanism(const MechanismDescription& d, const std::vector<HingeModel>& models, double object_support) {
  Mechanism m;
  m.bodies.push_back({"ground", Eigen::Vector2d::Zero()});
  unique_names(d.bodies, "mechanism.bodies");
  for (std::size_t i = 0; i < d.bodies.size(); ++i) {
    const auto& b = d.bodies[i];
    if (b.name == "ground") throw InputError("mechanism.bodies", "\"ground\"", "the ground exists already");
    for (const auto& other : m.bodies)
      if (other.name == b.name) throw InputError("mechanism.bodies", "\"" + b.name + "\" is used twice", "body names must be unique");
    m.bodies.push_back({b.name, b.origin});
  }
  const auto body = [&](const std::string& name, const std::string& field) { return resolve(m.bodies, name, field, "bodies"); };
  unique_names(d.hinges, "mechanism.hinges");
  unique_names(d.contacts, "mechanism.contacts");
  unique_names(d.sensors, "mechanism.sensors");
  std::string ids;
  for (const auto& h : models) ids += (ids.empty() ? "" : ", ") + std::to_string(h.id);
  for (std::size_t i = 0; i < d.hinges.size(); ++i) {
    const auto& h = d.hinges[i];
    const std::string at = "mechanism.hinges[" + std::to_string(i) + "]";
    const auto model = std::find_if(models.begin(), models.end(), [&](const HingeModel& x) { return x.id == h.hinge_id; });
    if (model == models.end()) throw InputError(at + ".hinge", std::to_string(h.hinge_id), "expected a hinge id of the study: " + ids);
    Hinge x;
    x.name = h.name;
    x.body_a = body(h.body_a, at + ".body_a");
    x.body_b = body(h.body_b, at + ".body_b");
    x.point = h.point;
    x.bisector = h.bisector;
    x.model = h.mirrored ? mirrored(*model) : *model;
    x.mirrored = h.mirrored;
    x.neutral = h.neutral;
    x.neutral_offset = h.neutral_offset;
    m.hinges.push_back(x);
  }
  for (std::size_t i = 0; i < d.guides.size(); ++i) {
    const auto& g = d.guides[i];
    const std::string at = "mechanism.guides[" + std::to_string(i) + "]";
    m.guides.push_back({g.name, body(g.body_a, at + ".body_a"), body(g.body_b, at + ".body_b"), g.point, g.direction, g.stiffness_along,
                        g.stiffness_across, g.stiffness_rotation, g.rest});
  }
  for (std::size_t i = 0; i < d.contacts.size(); ++i) {
    const auto& c = d.contacts[i];
    Contact x;
    x.name = c.name;
    x.body = body(c.body, "mechanism.contacts[" + std::to_string(i) + "].body");
    x.point = c.point;
    x.normal = c.normal;
    x.circle = c.circle - 1;
    x.radius = c.radius;
    x.stiffness = c.stiffness;
    m.contacts.push_back(x);
  }
  for (std::size_t i = 0; i < d.sensors.size(); ++i) {
    const auto& c = d.sensors[i];
    const std::string at = "mechanism.sensors[" + std::to_string(i) + "]";
    Sensor x;
    x.name = c.name;
    x.direction = c.direction;
    x.other_end = c.other_end;
    x.offset = c.offset;
    if (c.kind == "slider_position") {
      x.kind = SensorKind::slider_position;
      x.index = body(c.of, at + ".of");
    } else if (c.kind == "contact_force") {
      x.kind = SensorKind::contact_force;
      x.index = resolve(m.contacts, c.of, at + ".of", "contacts");
    } else if (c.kind == "strain_gauge") {
      x.kind = SensorKind::strain_gauge;
      x.index = resolve(m.hinges, c.of, at + ".of", "hinges");
      x.gauge = c.gauge;
    } else if (c.kind == "link_force" || c.kind == "hinge_angle") {
      x.kind = c.kind == "link_force" ? SensorKind::link_force : SensorKind::hinge_angle;
      x.index = resolve(m.hinges, c.of, at + ".of", "hinges");
      if (x.kind == SensorKind::link_force) x.link_body = body(c.link, at + ".link");
    } else {
      throw InputError(at + ".kind", "\"" + c.kind + "\"",
                       "expected slider_position, link_force, hinge_angle, contact_force or strain_gauge");
    }
    m.sensors.push_back(x);
  }
  for (std::size_t i = 0; i < d.more_actuators.size(); ++i) {
    const auto& a = d.more_actuators[i];
    m.more_actuators.push_back({a.name, body(a.body, "mechanism.actuators[" + std::to_string(i) + "].body"), a.direction});
  }
  m.circles = d.circles;
  m.reference_point = d.reference_point;
  m.slider = body(d.slider, "mechanism.slider");
  m.object = body(d.object, "mechanism.object");
  m.actuation = d.actuation;
  m.object_rotation_support = d.object_rotation_support;
  m.object_support = object_support;
  try {
    m.validate();
  } catch (const InputError&) {
    rethrow_with_prefix("mechanism: ");
  }
  return m;
}

MechanismDescription describe_mechanism(const Mechanism& m) {
  const auto name = [&](int b) { return m.bodies[static_cast<std::size_t>(b)].name; };
  MechanismDescription d;
  d.slider = name(m.slider);
  d.object = name(m.object);
  d.actuation = m.actuation;
  d.circles = m.circles;
  d.reference_point = m.reference_point;
  for (const auto& a : m.more_actuators) d.more_actuators.push_back({a.name, name(a.body), a.direction});
  d.object_rotation_support = m.object_rotation_support;
  for (std::size_t b = 1; b < m.bodies.size(); ++b) d.bodies.push_back({m.bodies[b].name, m.bodies[b].origin});
  for (const auto& h : m.hinges) {
    d.hinges.push_back({h.name, name(h.body_a), name(h.body_b), h.point, h.bisector, h.model.id, h.mirrored, h.neutral, h.neutral_offset});
  }
  for (const auto& g : m.guides)
    d.guides.push_back({g.name, name(g.body_a), name(g.body_b), g.point, g.direction, g.stiffness_along, g.stiffness_across,
                        g.stiffness_rotation, g.rest});
  for (const auto& c : m.contacts)
    d.contacts.push_back({c.name, name(c.body), c.point, c.normal, c.circle + 1, c.radius, c.stiffness, {}, {}});
  for (const auto& s : m.sensors) {
    MechanismDescription::Sensor x;
    x.name = s.name;
    x.direction = s.direction;
    x.other_end = s.other_end;
    x.offset = s.offset;
    switch (s.kind) {
      case SensorKind::slider_position:
        x.kind = "slider_position";
        x.of = name(s.index);
        break;
      case SensorKind::link_force:
        x.kind = "link_force";
        x.of = m.hinges[static_cast<std::size_t>(s.index)].name;
        x.link = name(s.link_body);
        break;
      case SensorKind::hinge_angle:
        x.kind = "hinge_angle";
        x.of = m.hinges[static_cast<std::size_t>(s.index)].name;
        break;
      case SensorKind::contact_force:
        x.kind = "contact_force";
        x.of = m.contacts[static_cast<std::size_t>(s.index)].name;
        break;
      case SensorKind::strain_gauge:
        x.kind = "strain_gauge";
        x.of = m.hinges[static_cast<std::size_t>(s.index)].name;
        x.gauge = s.gauge;
        break;
    }
    d.sensors.push_back(x);
  }
  return d;
}

}  // namespace flexgrip::reduction
