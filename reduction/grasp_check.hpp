#pragma once
/// @file The estimator and control law closed around the nonlinear PRBM: for sampled objects and
/// noisy sensor readings, estimate x with the Kalman filter, choose f_e and f_a with the control
/// law, apply them to the PRBM and see whether the grasp holds.

#include "blm/blm_model.hpp"
#include "blm/control_law.hpp"
#include "blm/kalman.hpp"
#include "blm/sensor_selection.hpp"
#include "reduction/planar_mechanism.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace flexgrip::reduction {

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
  std::vector<HingeBeyondFit> beyond_fit;
  int beyond_fit_samples = 0;
  /// The hinge deflected most over the samples under the chosen inputs, with its deflection and
  /// its model's fitted range (0: a table model): the range of angles the gripper works in.
  HingeBeyondFit most_deflected;
  /// The largest share of the load the object's artificial supports carried over the samples
  /// under their chosen inputs (reduction::support_load), and that sample's support force.
  double support_share = 0.0;
  SupportLoad support;
  std::vector<blm::ParamVector> objects;    ///< per sample, the object x, m
  std::vector<std::vector<double>> noises;  ///< per sample, the noise added to each sensor read (none where the object was not held)
};

/// Sensor readings come from the PRBM at (x, ū) plus Gaussian noise of each candidate's σ; the
/// estimate uses `model` (the BLM of the same PRBM). Throws blm::InputError for unknown sensors.
[[nodiscard]] GraspCheck check_grasps(const Mechanism& m, const blm::BlmModel& model, const Equilibrium& nominal,
                                      const blm::Gaussian& prior, const std::vector<blm::SensorCandidate>& candidates,
                                      const GraspCheckOptions& options = {});

/// The margins (GraspCheck::margins) of the samples `samples` of `drawn` (a check_grasps result,
/// whose objects and noise are taken again) on this mechanism and model: the grasp check's
/// common random numbers on a nearby design.
[[nodiscard]] std::vector<double> grasp_margins(const Mechanism& m, const blm::BlmModel& model, const Equilibrium& nominal,
                                                const blm::Gaussian& prior, const std::vector<blm::SensorCandidate>& candidates,
                                                const GraspCheckOptions& options, const GraspCheck& drawn, const std::vector<int>& samples);

/// One grasp under the control law: the object x held at the BLM's nominal inputs, the sensors of
/// `ids` read there with `noise(k)` added to the k-th (SI; called once per sensor, in order, after
/// that equilibrium converged), the Kalman estimate, the control law's inputs, and the PRBM at them.
struct ControlledGrasp {
  enum class Status { held_nominal_failed, infeasible, applied_failed, applied } status = Status::held_nominal_failed;
  Equilibrium nominal;         ///< the object at the nominal inputs
  blm::ControlResult control;  ///< the control law's choice
  blm::InputVector u;          ///< the inputs applied
  Equilibrium applied;         ///< the object under them
};
[[nodiscard]] ControlledGrasp grasp_under_control(const Mechanism& m, const blm::BlmModel& model, const Equilibrium& nominal,
                                                  const blm::Gaussian& prior, const blm::SensorModel& sensors, const std::vector<int>& ids,
                                                  const blm::ParamVector& x, const std::function<double(int)>& noise,
                                                  blm::Direction direction, const blm::ControlOptions& control);

/// The vertical pull-out force f_e,y at which the palm contact opens (the object leaves the
/// palm), found by bisection to `tolerance` N between 0 and `limit`; the other inputs as `u`.
/// Returns `limit` when the palm still holds there, and −1 when the PRBM fails on the way.
[[nodiscard]] double palm_release_force(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u, const Equilibrium& start,
                                        double limit = 20.0, double tolerance = 1e-3);

/// A pull-out along a loading path with friction that follows it (thesis Fig. 15's experiment):
/// the gripper closes on the object from `start` (a frictionless equilibrium at the inputs
/// `start_u`, every closed contact stuck there) to the actuator force u(2) in steps of
/// `actuator_step`, then the vertical pull-out force f_e,y rises in steps of `pull_step` until the
/// contact `palm` opens; the opening increment is bisected to `tolerance`.
struct PathPullOut {
  double release = -1.0;   ///< f_e,y at which the palm opens, N; `limit` when it still holds there
  bool converged = false;  ///< every increment converged (else `message` says where it stopped)
  int increments = 0;
  std::string message;
};
struct PathPullOutOptions {
  double actuator_step = 0.5;  ///< N
  double pull_step = 0.05;     ///< N
  double limit = 30.0;         ///< N
  double tolerance = 1e-8;     ///< N: fine enough that the release is smooth in the model's parameters (a calibration differences it)
  int palm = 4;                ///< the contact whose opening is the release
};
[[nodiscard]] PathPullOut palm_release_along_path(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u,
                                                  const std::vector<double>& mu, const Equilibrium& start, const blm::InputVector& start_u,
                                                  const PathPullOutOptions& options = {});

}  // namespace flexgrip::reduction
