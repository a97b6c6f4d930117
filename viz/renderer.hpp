#pragma once
/// @file Off-screen rendering of a shaded surface with a colour-mapped field (OSMesa, OpenGL 3.3
/// core profile, software rasteriser): no window, no display server.

#include "viz/colormap.hpp"
#include "viz/png_image.hpp"

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace flexgrip::viz {

/// A triangulated surface with one scalar per vertex. SI (m) or any consistent length.
struct SurfaceMesh {
  std::vector<std::array<float, 3>> positions;
  std::vector<std::array<int, 3>> triangles;
  std::vector<float> field;               ///< per vertex; empty = uniform grey
  std::vector<std::array<int, 2>> edges;  ///< lines drawn over the surface (element edges)
};

enum class CameraPreset {
  axis,      ///< along −z (the hinge axis): the profile seen end on
  isometric  ///< from (1, −1, 1)
};

struct RenderOptions {
  int width = 1600, height = 1200;
  Colormap colormap = Colormap::viridis;
  double field_min = std::numeric_limits<double>::quiet_NaN();  ///< NaN: the field's minimum
  double field_max = std::numeric_limits<double>::quiet_NaN();
  std::string field_label = "";  ///< shown by the colour bar, e.g. "von Mises stress"
  std::string field_unit = "";   ///< e.g. "MPa" (the field is shown as given)
  std::string title = "";
  bool edges = true;
  bool colour_bar = true;
  bool lighting = true;  ///< false: the surface shows the colour map's exact colours
  CameraPreset camera = CameraPreset::isometric;
  int supersampling = 2;  ///< anti-aliasing: render at this factor and average down
};

/// Renders `mesh` (and, when given, `ghost` — e.g. the undeformed shape — as a translucent grey
/// surface) framed to fit both. Throws std::runtime_error when OSMesa cannot create a core
/// context, std::invalid_argument for inconsistent sizes or an image outside 16..8192 pixels.
[[nodiscard]] Image render_surface(const SurfaceMesh& mesh, const RenderOptions& options, const SurfaceMesh* ghost = nullptr);

/// The colour-bar range render_surface uses for `mesh` and `options`.
[[nodiscard]] std::array<double, 2> field_range(const SurfaceMesh& mesh, const RenderOptions& options);

}  // namespace flexgrip::viz
