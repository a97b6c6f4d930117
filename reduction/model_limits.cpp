#include "reduction/model_limits.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <optional>

namespace flexgrip::reduction {

namespace {

constexpr double deg = std::numbers::pi / 180.0;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// The other joint point of `body` nearest to `point` (a link's other end), if it has one.
std::optional<Eigen::Vector2d> other_end(const Mechanism& m, int body, const Eigen::Vector2d& point) {
  std::optional<Eigen::Vector2d> best;
  auto consider = [&](const Eigen::Vector2d& p) {
    if ((p - point).norm() < 1e-9) return;
    if (!best || (p - point).norm() < (*best - point).norm()) best = p;
  };
  for (const auto& h : m.hinges)
    if (h.body_a == body || h.body_b == body) consider(h.point);
  for (const auto& g : m.guides)
    if (g.body_a == body || g.body_b == body) consider(g.point);
  return best;
}

}  // namespace

std::vector<ModelLimit> model_limits(const Mechanism& m, const Eigen::VectorXd& q) {
  std::vector<ModelLimit> out;
  if (q.size() != m.unknowns()) return out;
  const Eigen::VectorXd reference = Eigen::VectorXd::Zero(q.size());
  for (std::size_t i = 0; i < m.hinges.size(); ++i) {
    const Hinge& h = m.hinges[i];
    const auto [d, theta] = hinge_state(m, q, static_cast<int>(i));
    const double off = (d - h.neutral_offset - h.model.centre_path(theta - h.neutral)).norm();
    if (off > largest_support_deflection)
      out.push_back({ModelLimit::Kind::hinge_separation, h.name, off, largest_support_deflection,
                     fmt::format("hinge \"{}\" is pulled {:.3g} mm off its centre path (more than {:g} mm: a flexure torn apart or "
                                 "buckled, beyond its model)",
                                 h.name, off * 1e3, largest_support_deflection * 1e3)});
  }
  for (const auto& g : m.guides) {
    // the guide's point on each body; across its line as body a carries it
    const Eigen::Vector2d delta = body_point(m, q, g.body_b, g.point) - body_point(m, q, g.body_a, g.point);
    const double phi = g.body_a == 0 ? 0.0 : q(3 * (g.body_a - 1) + 2);
    const Eigen::Vector2d along(std::cos(phi) * g.direction.x() - std::sin(phi) * g.direction.y(),
                                std::sin(phi) * g.direction.x() + std::cos(phi) * g.direction.y());
    const double across = std::abs(cross(along.normalized(), delta));
    if (across > largest_support_deflection)
      out.push_back({ModelLimit::Kind::guide_separation, g.name, across, largest_support_deflection,
                     fmt::format("guide \"{}\" is pushed {:.3g} mm off its line (more than {:g} mm)", g.name, across * 1e3,
                                 largest_support_deflection * 1e3)});
  }
  // the mechanism's size: the largest distance between two of its joints
  double span = 0.0;
  for (const auto& a : m.hinges)
    for (const auto& b : m.hinges) span = std::max(span, (a.point - b.point).norm());
  if (m.slider > 0 && m.slider < static_cast<int>(m.bodies.size()) && span > 0.0) {
    const double travel = q.segment<2>(3 * (m.slider - 1)).norm();
    if (travel > 0.5 * span)
      out.push_back({ModelLimit::Kind::slider_travel, m.bodies[static_cast<std::size_t>(m.slider)].name, travel, 0.5 * span,
                     fmt::format("the actuated body \"{}\" has moved {:.3g} mm, more than half the mechanism's size ({:.3g} mm): "
                                 "through its own bodies, not a travel the gripper can make",
                                 m.bodies[static_cast<std::size_t>(m.slider)].name, travel * 1e3, span * 1e3)});
  }
  // toggle: at a hinge between two links, the links' angle passing through 180°
  for (std::size_t i = 0; i < m.hinges.size(); ++i) {
    const Hinge& h = m.hinges[i];
    if (h.body_a == 0 || h.body_b == 0 || h.body_a == m.object || h.body_b == m.object) continue;
    const auto pa = other_end(m, h.body_a, h.point), pb = other_end(m, h.body_b, h.point);
    if (!pa || !pb) continue;
    auto turn = [&](const Eigen::VectorXd& state) {
      const Eigen::Vector2d c = body_point(m, state, h.body_a, h.point);
      const Eigen::Vector2d u = c - body_point(m, state, h.body_a, *pa), v = body_point(m, state, h.body_b, *pb) - c;
      return std::atan2(cross(u, v), u.dot(v));  // 0: the links in line
    };
    const double before = turn(reference), now = turn(q);
    // the turn's sign changed by more than a degree each side (on the line itself is no toggle yet),
    // away from ±180° (links folding back on each other are no toggle)
    if (std::abs(before) > 1.0 * deg && std::abs(now) > 1.0 * deg && before * now < 0.0 && std::abs(now) < 90.0 * deg &&
        std::abs(before) < 90.0 * deg)
      out.push_back({ModelLimit::Kind::toggle, h.name, now, 0.0,
                     fmt::format("the links at hinge \"{}\" have passed through their straight line (toggle): they turned {:.1f}° "
                                 "in the unloaded pose and {:.1f}° now",
                                 h.name, before / deg, now / deg)});
  }
  return out;
}

}  // namespace flexgrip::reduction
