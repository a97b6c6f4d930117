#pragma once
/// @file `flexgrip render` and `flexgrip plot`: figures without a display (docs/figures.md).

#include "app/commands.hpp"
#include "study/solves.hpp"
#include "study/stages.hpp"
#include "viz/plot.hpp"
#include "viz/png_image.hpp"

#include <string>

namespace flexgrip::app {

struct RenderArgs {
  std::string what = "hinge";       ///< hinge | gripper
  int id = 1;                       ///< hinge id
  std::string angle = "20deg";      ///< hinge rotation
  std::string field = "von_mises";  ///< von_mises | strain | displacement
  std::string fa = "20N";           ///< gripper: actuator force
  std::string fe = "0N";            ///< gripper: vertical pull-out force
  std::string x;                    ///< gripper: object parameters (prbm's --x format); empty = x̄
  std::string out;                  ///< PNG file (required)
  int width = 1600, height = 1200;
  std::string camera;  ///< isometric | axis | oblique; empty: isometric for a hinge, oblique for the gripper
  std::string colormap = "viridis";
  bool no_edges = false, no_ghost = false;
  std::string style = "3d";  ///< gripper: 3d (OSMesa: bodies, FEM-deformed hinges, forces) or schematic (PLplot lines)
  std::string model =
      "prbm";  ///< gripper: prbm (the PRBM's pose, each hinge its FEM at the PRBM's angle) or continuum (the whole-gripper FEM)
};

struct PlotArgs {
  std::string what;  ///< stiffness | moment | strain | blm | sensors | control
  std::string out;   ///< .png or .svg (required)
  int width = 1600, height = 1200;
};

[[nodiscard]] ExitCode run_render(Context& ctx, const RenderArgs& args);
/// `render gripper` with a mechanism already built (the run's blm stage).
void render_gripper(const Context& ctx, const reduction::Mechanism& mechanism, const RenderArgs& args);
[[nodiscard]] ExitCode run_plot(Context& ctx, const PlotArgs& args);

/// The plots, each from the result it shows (nothing is solved here).
[[nodiscard]] viz::Plot hinge_plot(const study::HingeTable& table, const std::string& what);  ///< stiffness | moment | strain
[[nodiscard]] viz::Plot creep_plot(const study::Study& study, const std::vector<study::HingeRelaxation>& relaxations);
[[nodiscard]] std::vector<double> creep_plot_times();  ///< the times creep_plot's relaxations need, s
[[nodiscard]] viz::Plot blm_plot(const study::BlmStage& stage);
[[nodiscard]] viz::Plot sensors_plot(const std::vector<blm::SubsetEvaluation>& all);
[[nodiscard]] viz::Plot control_plot(const Context& ctx);
/// The pull-out force at which the palm lets go over f_a (frictionless, path friction, stick
/// spring), with thesis Fig. 15's gap added to the frictionless curve when `thesis`.
[[nodiscard]] viz::Plot pull_out_plot(const study::PullOutCurve& curve, bool thesis);
/// Writes a plot (PNG or SVG by a.out's extension, a.width × a.height) and says so on `out`.
void write_plot_file(viz::Plot p, const PlotArgs& a, std::ostream& out, bool json = false);

}  // namespace flexgrip::app
