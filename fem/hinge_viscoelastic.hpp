#pragma once
/// @file A viscoelastic hinge over time with the continuum model: relaxation (the moving
/// block's rotation held, its moment over time) and creep (a moment held, the rotation over
/// time), from t = 0⁺ to 10⁵ s and beyond.
///
/// Method (docs/solver.md): the load is applied instantaneously at t = 0 (the glassy,
/// elastic response), then time advances in adaptive steps; each step is one incremental
/// potential (fem/material/viscoelastic.hpp) minimised by the Newton solver from a linear
/// predictor, and the quadrature points' Prony variables are updated once it has converged.
/// The step grows while the corrector stays within `rotation_tolerance` of the predictor.

#include "fem/hinge_analysis.hpp"
#include "fem/material/prony.hpp"

#include <memory>
#include <string>
#include <vector>

namespace flexgrip::fem {

enum class HeldQuantity {
  angle,   ///< relaxation: the rotation is held, the moment relaxes
  moment,  ///< creep: the moment is held, the rotation grows
};

struct ViscoelasticHingeOptions {
  HingeAnalysisOptions analysis;     ///< model (mode, mesh, support, Newton, load steps)
  double first_step = 1e-3;          ///< s: the first time step after the instantaneous load
  double growth = 2.0;               ///< largest factor between successive steps
  double rotation_tolerance = 1e-4;  ///< creep: largest local error estimate |θ − θ_predicted|/|θ| per step
  double min_step = 1e-9;            ///< s: below this the integration stops and reports
};

struct HingeTimeResponse {
  int id = 0;
  HeldQuantity held = HeldQuantity::angle;
  double instantaneous_angle = 0.0;            ///< θ(0⁺), rad
  double instantaneous_moment = 0.0;           ///< M(0⁺), N·m
  std::vector<double> times;                   ///< s, as asked
  std::vector<double> angles;                  ///< rad, at times
  std::vector<double> moments;                 ///< N·m, at times
  Eigen::VectorXd instantaneous_displacement;  ///< nodal displacements at 0⁺ on hinge_mesh<Dim>(hinge, options.analysis), m
  std::vector<Eigen::VectorXd> displacements;  ///< the same at times (the deformed shape over time), m
  int dofs = 0;
  int time_steps = 0;  ///< accepted
  int rejected_steps = 0;
  int newton_iterations = 0;  ///< in all, the instantaneous load included
  bool converged = true;
  double time_reached = 0.0;  ///< s, last converged time when it stopped short
  std::string message;
};

/// Holds `value` (rad for HeldQuantity::angle, N·m for moment) on the moving block of `hinge`
/// from t = 0⁺ and reports the other quantity at `times` (s, > 0, increasing). The model of
/// dimension Dim (2: T6 profile, 3: T10 solid) with the hyperelastic `law` relaxing by `series`.
/// Throws std::invalid_argument for invalid times, series or geometry; a solve that stops short
/// is reported in the status, with the points reached.
template <int Dim>
[[nodiscard]] HingeTimeResponse hinge_time_response(const mesh::HingeGeometry& hinge, std::shared_ptr<const MaterialLaw> law,
                                                    const PronySeries& series, HeldQuantity held, double value,
                                                    const std::vector<double>& times, const ViscoelasticHingeOptions& options = {});

extern template HingeTimeResponse hinge_time_response<2>(const mesh::HingeGeometry&, std::shared_ptr<const MaterialLaw>, const PronySeries&,
                                                         HeldQuantity, double, const std::vector<double>&, const ViscoelasticHingeOptions&);
extern template HingeTimeResponse hinge_time_response<3>(const mesh::HingeGeometry&, std::shared_ptr<const MaterialLaw>, const PronySeries&,
                                                         HeldQuantity, double, const std::vector<double>&, const ViscoelasticHingeOptions&);

}  // namespace flexgrip::fem
