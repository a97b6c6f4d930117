#pragma once
/// @file `flexgrip render` and `flexgrip plot`: figures without a display (docs/figures.md).

#include "app/commands.hpp"
#include "viz/png_image.hpp"

#include <string>

namespace flexgrip::app {

struct RenderArgs {
  std::string what = "hinge";     ///< hinge | gripper
  int id = 1;                     ///< hinge id
  std::string angle = "20deg";    ///< hinge rotation
  std::string field = "von_mises";  ///< von_mises | strain | displacement
  std::string fa = "20N";         ///< gripper: actuator force
  std::string fe = "0N";          ///< gripper: vertical pull-out force
  std::string x;                  ///< gripper: object parameters (prbm's --x format); empty = x̄
  std::string out;                ///< PNG file (required)
  int width = 1600, height = 1200;
  std::string camera = "isometric";  ///< isometric | axis
  std::string colormap = "viridis";
  bool no_edges = false, no_ghost = false;
};

struct PlotArgs {
  std::string what;  ///< stiffness | moment | strain | blm | sensors | control
  std::string out;   ///< .png or .svg (required)
  int width = 1600, height = 1200;
};

[[nodiscard]] ExitCode run_render(Context& ctx, const RenderArgs& args);
[[nodiscard]] ExitCode run_plot(Context& ctx, const PlotArgs& args);

}  // namespace flexgrip::app
