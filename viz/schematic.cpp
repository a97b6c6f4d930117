#include "viz/schematic.hpp"

#include "viz/plot.hpp"

#include <fmt/format.h>
#include <plplot.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flexgrip::viz {

namespace {

double norm(const Point2& a) { return std::hypot(a[0], a[1]); }

}  // namespace

std::vector<Point2> label_positions(const std::vector<Schematic::Arrow>& arrows, double clearance) {
  std::vector<Point2> placed;
  for (const auto& a : arrows) {
    Point2 d{a.tail[0] - a.head[0], a.tail[1] - a.head[1]};  // from the head out past the tail
    const double n = norm(d);
    if (n > 0.0) d = {d[0] / n, d[1] / n};
    Point2 at{a.tail[0] + 0.5 * clearance * d[0], a.tail[1] + 0.5 * clearance * d[1]};
    for (int step = 0; step < 20; ++step) {
      const bool crowded = std::any_of(placed.begin(), placed.end(), [&](const Point2& p) {
        return std::abs(p[0] - at[0]) < 2.0 * clearance && std::abs(p[1] - at[1]) < clearance;  // a label is wider than tall
      });
      if (!crowded) break;
      at = {at[0] + 0.6 * clearance * d[0], at[1] + 0.6 * clearance * d[1] - (std::abs(d[1]) < 0.3 ? 0.8 * clearance : 0.0)};
    }
    placed.push_back(at);
  }
  return placed;
}

Image draw_schematic(const Schematic& s) {
  if (s.width < 64 || s.height < 64 || s.width > 8192 || s.height > 8192)
    throw std::invalid_argument(fmt::format("schematic: {}x{} is not valid; expected 64..8192 pixels each way", s.width, s.height));
  // the window: the given box grown to every point drawn, x and y at one scale
  double x0 = s.window_min[0], x1 = s.window_max[0], y0 = s.window_min[1], y1 = s.window_max[1];
  auto hold = [&](const Point2& p, double r) {
    x0 = std::min(x0, p[0] - r), x1 = std::max(x1, p[0] + r);
    y0 = std::min(y0, p[1] - r), y1 = std::max(y1, p[1] + r);
  };
  for (const auto& l : s.lines)
    for (const auto& p : l.points) hold(p, s.margin);
  for (const auto& p : s.pins) hold(p, s.margin);
  for (const auto& a : s.arrows) hold(a.tail, s.margin), hold(a.head, s.margin);
  const double clearance = 0.045 * std::max(x1 - x0, y1 - y0);
  const auto labels = label_positions(s.arrows, clearance);
  for (const auto& p : labels) hold(p, 0.5 * clearance);
  Image image(s.width, s.height);
  plplot_draw(image, [&] {
    pladv(0);
    plschr(0.0, 0.9);
    plvpor(0.10, 0.95, 0.09, 0.92);
    // one scale: the window widened (about its centre) or heightened to the viewport's aspect
    const double aspect = static_cast<double>(s.width) / s.height * (0.85 / 0.83);
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    double half_x = 0.5 * (x1 - x0), half_y = 0.5 * (y1 - y0);
    if (half_x < half_y * aspect)
      half_x = half_y * aspect;
    else
      half_y = half_x / aspect;
    plwind(cx - half_x, cx + half_x, cy - half_y, cy + half_y);
    plscol0(15, 0, 0, 0);
    plscol0(1, 160, 160, 160);
    plscol0(2, 0, 114, 178);
    plscol0(3, 213, 94, 0);
    plscol0(4, 0, 158, 115);
    plcol0(15);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    pllab(s.x_label.c_str(), s.y_label.c_str(), s.title.c_str());
    auto ink = [](Schematic::Ink i) {
      switch (i) {
        case Schematic::Ink::grey:
          return 1;
        case Schematic::Ink::blue:
          return 2;
        case Schematic::Ink::vermillion:
          return 3;
        case Schematic::Ink::green:
          return 4;
        case Schematic::Ink::black:
          break;
      }
      return 15;
    };
    for (const auto& l : s.lines) {
      plcol0(ink(l.ink));
      pllsty(l.dashed ? 2 : 1);
      plwidth(l.width);
      for (std::size_t i = 0; i + 1 < l.points.size(); ++i) pljoin(l.points[i][0], l.points[i][1], l.points[i + 1][0], l.points[i + 1][1]);
    }
    pllsty(1);
    plwidth(1.0);
    plcol0(2);
    for (const auto& p : s.pins) plarc(p[0], p[1], s.pin_radius, s.pin_radius, 0.0, 360.0, 0.0, 0);
    plcol0(3);
    plwidth(2.0);
    const double head = 0.012 * std::max(x1 - x0, y1 - y0);
    for (std::size_t i = 0; i < s.arrows.size(); ++i) {
      const auto& a = s.arrows[i];
      pljoin(a.tail[0], a.tail[1], a.head[0], a.head[1]);
      const Point2 d{a.head[0] - a.tail[0], a.head[1] - a.tail[1]};
      const double n = norm(d);
      if (n > 0.0) {
        const Point2 u{d[0] / n, d[1] / n}, side{-u[1], u[0]};
        for (const double k : {1.0, -1.0})
          pljoin(a.head[0], a.head[1], a.head[0] - 2.0 * head * u[0] + k * head * side[0],
                 a.head[1] - 2.0 * head * u[1] + k * head * side[1]);
      }
      // a label beside a sideways arrow ends (or starts) at its point, clear of the arrow's line
      const double out_x = n > 0.0 ? -d[0] / n : 0.0;
      const double just = out_x < -0.5 ? 1.0 : out_x > 0.5 ? 0.0 : 0.5;
      if (!a.label.empty()) plptex(labels[i][0], labels[i][1] - 0.25 * clearance, 1.0, 0.0, just, a.label.c_str());
    }
    plwidth(1.0);
  });
  return image;
}

}  // namespace flexgrip::viz
