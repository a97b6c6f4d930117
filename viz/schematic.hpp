#pragma once
/// @file A planar mechanism drawn to scale (PLplot): polylines, pins, an object's outline and
/// labelled force arrows, in one length unit on both axes. What `flexgrip render gripper --style
/// schematic` draws; the geometry comes from the caller (study::gripper_schematic).

#include "viz/png_image.hpp"

#include <array>
#include <string>
#include <vector>

namespace flexgrip::viz {

using Point2 = std::array<double, 2>;

struct Schematic {
  enum class Ink { black, grey, blue, vermillion, green };
  struct Line {
    std::vector<Point2> points;  ///< a polyline
    Ink ink = Ink::black;
    bool dashed = false;
    double width = 1.0;
  };
  struct Arrow {
    Point2 tail, head;
    std::string label;  ///< written beyond the tail, clear of the other labels
  };
  std::string title, x_label = "x [mm]", y_label = "y [mm]";
  std::vector<Line> lines;
  std::vector<Point2> pins;  ///< small blue circles (hinges)
  double pin_radius = 1.6;
  std::vector<Arrow> arrows;  ///< vermillion
  /// a box the window always holds (e.g. a built-in gripper's frame), grown to hold every line,
  /// pin and arrow with a margin
  Point2 window_min{0.0, 0.0}, window_max{0.0, 0.0};
  double margin = 10.0;
  int width = 1600, height = 1200;
};

/// The schematic as an image, x and y at one scale. Throws std::invalid_argument for a size
/// outside 64..8192 pixels.
[[nodiscard]] Image draw_schematic(const Schematic& s);

/// Where each label goes: beyond its arrow's tail, moved further out along the arrow while it
/// would sit within `clearance` (in the schematic's unit) of a label already placed. Returned in
/// the arrows' order.
[[nodiscard]] std::vector<Point2> label_positions(const std::vector<Schematic::Arrow>& arrows, double clearance);

}  // namespace flexgrip::viz
