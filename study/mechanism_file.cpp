#include "study/mechanism_file.hpp"

#include "reduction/mechanism_description.hpp"

#include <fmt/format.h>

#include <numbers>
#include <sstream>

namespace flexgrip::study {

std::string mechanism_toml(const reduction::Mechanism& m, const Gripper& gripper) {
  std::ostringstream o;
  auto mm = [](const Eigen::Vector2d& p) {
    return fmt::format("{{ unit = \"mm\", values = [{:.17g}, {:.17g}] }}", 1e3 * p.x(), 1e3 * p.y());
  };
  auto dir = [](const Eigen::Vector2d& d) { return fmt::format("[{:.17g}, {:.17g}]", d.x(), d.y()); };
  auto deg = [](double a) { return fmt::format("\"{:.17g} deg\"", a * 180.0 / std::numbers::pi); };
  o << "# flexgrip's reconstruction of the thesis gripper as a [mechanism] table (docs/gripper-model.md).\n"
       "# Paste it into a study to edit the linkage; hinges refer to the study's [[hinges]] by id.\n[mechanism]\n";
  o << fmt::format("slider = \"{}\"\nobject = \"{}\"\nactuation = {}\nobject_rotation_support = \"{:.17g} N*m\"\n",
                   m.bodies[static_cast<std::size_t>(m.slider)].name, m.bodies[static_cast<std::size_t>(m.object)].name, dir(m.actuation),
                   m.object_rotation_support);
  for (std::size_t b = 1; b < m.bodies.size(); ++b)
    o << fmt::format("\n[[mechanism.bodies]]\nname = \"{}\"\norigin = {}\n", m.bodies[b].name, mm(m.bodies[b].origin));
  const auto described = reduction::describe_mechanism(m);
  for (std::size_t i = 0; i < m.hinges.size(); ++i) {
    const auto& h = m.hinges[i];
    const bool mirrored = described.hinges[i].mirrored;
    o << fmt::format(
        "\n[[mechanism.hinges]]\nname = \"{}\"\nbody_a = \"{}\"\nbody_b = \"{}\"\npoint = {}\nbisector = {}\nhinge = {}\n"
        "mirrored = {}\nneutral = {}\nneutral_offset = {}\n",
        h.name, m.bodies[static_cast<std::size_t>(h.body_a)].name, m.bodies[static_cast<std::size_t>(h.body_b)].name, mm(h.point),
        deg(h.bisector), h.model.id, mirrored ? "true" : "false", deg(h.neutral), mm(h.neutral_offset));
  }
  for (const auto& g : m.guides)
    o << fmt::format(
        "\n[[mechanism.guides]]\nname = \"{}\"\nbody_a = \"{}\"\nbody_b = \"{}\"\npoint = {}\ndirection = {}\n"
        "stiffness_along = \"{:.17g} N/m\"\nstiffness_across = \"{:.17g} N/m\"\nstiffness_rotation = \"{:.17g} N*m\"\n",
        g.name, m.bodies[static_cast<std::size_t>(g.body_a)].name, m.bodies[static_cast<std::size_t>(g.body_b)].name, mm(g.point),
        dir(g.direction), g.stiffness_along, g.stiffness_across, g.stiffness_rotation);
  for (const auto& c : m.contacts) {
    // a contact with [gripper]'s radius and stiffness leaves them out: it takes them from there
    o << fmt::format("\n[[mechanism.contacts]]\nname = \"{}\"\nbody = \"{}\"\npoint = {}\nnormal = {}\ncircle = {}\n", c.name,
                     m.bodies[static_cast<std::size_t>(c.body)].name, mm(c.point), dir(c.normal), c.circle + 1);
    if (c.radius != gripper.contact_radius) o << fmt::format("radius = \"{:.17g} mm\"\n", 1e3 * c.radius);
    if (c.stiffness != gripper.contact_stiffness) o << fmt::format("stiffness = \"{:.17g} N/m\"\n", c.stiffness);
  }
  for (const auto& s : m.sensors) {
    std::string kind, of;
    switch (s.kind) {
      case reduction::SensorKind::slider_position:
        kind = "slider_position";
        of = m.bodies[static_cast<std::size_t>(s.index)].name;
        break;
      case reduction::SensorKind::link_force:
        kind = "link_force";
        of = m.hinges[static_cast<std::size_t>(s.index)].name;
        break;
      case reduction::SensorKind::hinge_angle:
        kind = "hinge_angle";
        of = m.hinges[static_cast<std::size_t>(s.index)].name;
        break;
      case reduction::SensorKind::contact_force:
        kind = "contact_force";
        of = m.contacts[static_cast<std::size_t>(s.index)].name;
        break;
      case reduction::SensorKind::strain_gauge:
        kind = "strain_gauge";
        of = m.hinges[static_cast<std::size_t>(s.index)].name;
        break;
    }
    o << fmt::format("\n[[mechanism.sensors]]\nname = \"{}\"\nkind = \"{}\"\nof = \"{}\"\n", s.name, kind, of);
    if (s.kind == reduction::SensorKind::link_force)
      o << fmt::format("link = \"{}\"\nother_end = {}\n", m.bodies[static_cast<std::size_t>(s.link_body)].name, mm(s.other_end));
    if (s.kind == reduction::SensorKind::slider_position)
      o << fmt::format("direction = {}\noffset = {:.17g}\n", dir(s.direction), s.offset);
    if (s.kind == reduction::SensorKind::strain_gauge)
      o << fmt::format("leaf = {}\nposition = {:.17g}\nside = {}\n", s.gauge.leaf, s.gauge.position, s.gauge.side);
  }
  return o.str();
}

}  // namespace flexgrip::study
