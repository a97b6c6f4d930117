#pragma once
/// @file The estimator and control law closed around the nonlinear PRBM: for sampled objects and
/// noisy sensor readings, estimate x with the Kalman filter, choose f_e and f_a with the control
/// law, apply them to the PRBM and see whether the grasp holds. In study/: it composes the
/// reduction (the PRBM) with blm (the Kalman filter and the control law), which the reduction
/// does not use.

#include "blm/blm_model.hpp"
#include "blm/control_law.hpp"
#include "blm/kalman.hpp"
#include "blm/sensor_selection.hpp"
#include "reduction/model_limits.hpp"
#include "reduction/planar_mechanism.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace flexgrip::study {

struct GraspCheckOptions {
  int samples = 200;
  std::vector<int> sensors{2, 8, 10};  ///< ids of the sensors read
  blm::Direction direction = blm::Direction::y;
  blm::ControlOptions control;
  std::uint64_t seed = 7;
};

struct GraspCheck {
  int samples = 0;
  int held = 0;                      ///< every contact closed and below f_bound under the chosen inputs
  int crushed = 0;                   ///< some contact above f_bound
  int dropped = 0;                   ///< some contact opened
  int infeasible = 0;                ///< the control law found no admissible input for the estimate
  int failed = 0;                    ///< the PRBM found no equilibrium (object or inputs)
  double max_force = 0.0;            ///< largest contact force seen under the chosen inputs, N
  double min_force = 0.0;            ///< smallest, N
  double mean_external_force = 0.0;  ///< mean f_e the control law allowed, N
  /// Per sample, how far it is from failing, N: under the chosen inputs the least over contacts
  /// of the signed contact force (negative where it opened) and of f_bound − force; an
  /// infeasible control law's −least violation; −f_bound where the PRBM failed. A sample is held
  /// exactly when its margin is > 0, and the margin is continuous in the design where the
  /// status does not change: held fractions as a quantile of margins (study/optimize.hpp).
  std::vector<double> margins;
  /// Under the chosen inputs, the hinges some sample deflected beyond the range their models were
  /// fitted on, each with its largest deflection over the samples; and how many samples did.
  std::vector<reduction::HingeBeyondFit> beyond_fit;
  int beyond_fit_samples = 0;
  /// Under the chosen inputs, where some sample left what the PRBM describes (a hinge pulled off
  /// its centre path, links through toggle, ...), the worst of each kind and place over the
  /// samples; and how many samples did.
  std::vector<reduction::ModelLimit> model_limits;
  int model_limit_samples = 0;
  /// The hinge deflected most over the samples under the chosen inputs, with its deflection and
  /// its model's fitted range (0: a table model): the range of angles the gripper works in.
  reduction::HingeBeyondFit most_deflected;
  /// Per hinge of the mechanism, its largest |θ − neutral| over the samples under their chosen
  /// inputs, rad: the rotation each hinge works to.
  std::vector<double> hinge_deflection;
  /// The largest share of the load the object's artificial supports carried over the samples
  /// under their chosen inputs (reduction::support_load), and that sample's support force.
  double support_share = 0.0;
  reduction::SupportLoad support;
  std::vector<blm::ParamVector> objects;    ///< per sample, the object x, m
  std::vector<std::vector<double>> noises;  ///< per sample, the noise added to each sensor read (none where the object was not held)
};

/// Sensor readings come from the PRBM at (x, ū) plus Gaussian noise of each candidate's σ; the
/// estimate uses `model` (the BLM of the same PRBM). Throws blm::InputError for unknown sensors.
[[nodiscard]] GraspCheck check_grasps(const reduction::Mechanism& m, const blm::BlmModel& model, const reduction::Equilibrium& nominal,
                                      const blm::Gaussian& prior, const std::vector<blm::SensorCandidate>& candidates,
                                      const GraspCheckOptions& options = {});

/// The margins (GraspCheck::margins) of the samples `samples` of `drawn` (a check_grasps result,
/// whose objects and noise are taken again) on this mechanism and model: the grasp check's
/// common random numbers on a nearby design.
[[nodiscard]] std::vector<double> grasp_margins(const reduction::Mechanism& m, const blm::BlmModel& model,
                                                const reduction::Equilibrium& nominal, const blm::Gaussian& prior,
                                                const std::vector<blm::SensorCandidate>& candidates, const GraspCheckOptions& options,
                                                const GraspCheck& drawn, const std::vector<int>& samples);

/// One grasp under the control law: the object x held at the BLM's nominal inputs, the sensors of
/// `ids` read there with `noise(k)` added to the k-th (SI; called once per sensor, in order, after
/// that equilibrium converged), the Kalman estimate, the control law's inputs, and the PRBM at them.
struct ControlledGrasp {
  enum class Status { held_nominal_failed, infeasible, applied_failed, applied } status = Status::held_nominal_failed;
  reduction::Equilibrium nominal;  ///< the object at the nominal inputs
  blm::ControlResult control;      ///< the control law's choice
  blm::InputVector u;              ///< the inputs applied
  reduction::Equilibrium applied;  ///< the object under them
};
[[nodiscard]] ControlledGrasp grasp_under_control(const reduction::Mechanism& m, const blm::BlmModel& model,
                                                  const reduction::Equilibrium& nominal, const blm::Gaussian& prior,
                                                  const blm::SensorModel& sensors, const std::vector<int>& ids, const blm::ParamVector& x,
                                                  const std::function<double(int)>& noise, blm::Direction direction,
                                                  const blm::ControlOptions& control);

}  // namespace flexgrip::study
