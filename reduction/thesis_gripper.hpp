#pragma once
/// @file flexgrip's reconstruction of the thesis gripper (docs/gripper-model.md): two mirrored
/// underactuated fingers on a fixed middle body with the palm, driven by a vertical actuator
/// force on a slider, and the ten sensors of thesis Fig. 2.

#include "reduction/hinge_model.hpp"
#include "reduction/planar_mechanism.hpp"

#include <numbers>
#include <vector>

namespace flexgrip::reduction {

/// The reconstruction's geometric choices that thesis Table V does not fix (docs/gripper-model.md),
/// SI: what a calibration to Appendix C may move ([gripper] keys of the same names).
struct LinkageChoices {
  double proximal_contact_angle = 16.0 * (std::numbers::pi / 180.0);  ///< rad below the horizontal of the proximal contact normal
  double distal_contact_angle = 45.0 * (std::numbers::pi / 180.0);    ///< rad above the horizontal of the distal contact normal
  double pivot_above_contact = 0.032;                                 ///< m: base pivot along the proximal surface above its contact point
  double surface_offset = 0.005;                                      ///< m: hinge axes behind the contact surfaces
  double distal_lever = 0.005;                                        ///< m: distal joint to the coupler's pin on the distal phalanx
  double opening_stroke = 0.011;                                      ///< m: slider travel from the unloaded gripper to the nominal grasp
  double palm_offset = 0.0;  ///< m: palm surface below its touching position at the nominal object (> 0: pressed in)
  friend bool operator==(const LinkageChoices&, const LinkageChoices&) = default;
};

/// The geometry of the reconstruction, lengths in m (defaults: docs/gripper-model.md).
struct GripperGeometry {
  double contact_radius = 0.038;     ///< every circle of the object
  double contact_stiffness = 2.6e3;  ///< N/m (chosen: docs/gripper-model.md)
  double proximal_length = 0.0683;   ///< L1: base pivot to distal joint
  double crank_link_arm = 0.0482;    ///< L9: base pivot to the actuation link's pin
  double actuation_link = 0.0542;    ///< L8: slider pin to crank pin
  double crank_coupler_arm = 0.042;  ///< L3: base pivot to the coupler's pin
  LinkageChoices linkage;
  double object_support = 200.0;  ///< N/m
  /// N·m/rad: the object's rotation is held, as the zero x_5 row of the thesis's J_f implies
  /// (with a free rotation the palm's contact point would shift the other forces)
  double object_rotation_support = 1.0e3;
};

/// Which Table VI hinge (1..7) sits at each joint of a finger: base–proximal, proximal–distal,
/// base–crank, slider–link, link–crank, crank–coupler, coupler–distal.
[[nodiscard]] std::vector<int> thesis_joint_hinges();

/// The two equilibria the construction solves (the open gripper, the nominal grasp), kept to
/// start the next construction from: a calibration builds the gripper for many nearby geometries,
/// and from the reference pose a long opening stroke takes a hundred milliseconds of continuation.
struct GripperStates {
  Eigen::VectorXd open, grasp;  ///< body displacements; empty: from the reference pose
};

/// Builds the gripper with `hinges[i]` the model of Table VI hinge i+1 (seven models).
/// With `states`, its solves start from them (falling back to the reference pose when that
/// fails) and leave their solutions there. Throws std::invalid_argument when the count is wrong,
/// and NoConvergence when the unloaded (opened) pose cannot be found.
[[nodiscard]] Mechanism thesis_gripper(const std::vector<HingeModel>& hinges, const GripperGeometry& g = {},
                                       GripperStates* states = nullptr);

/// Table VI models (thesis k as N·m/rad) with a support stiffness E·h·t/(2L) in both directions.
[[nodiscard]] std::vector<HingeModel> thesis_table_hinge_models(double youngs_modulus = 1.42e9);

}  // namespace flexgrip::reduction
