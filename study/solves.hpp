#pragma once
/// @file The single solves behind the commands that look at one thing: a leaf spring, one hinge
/// deformed for a figure, the gripper at one load, and the closed-form verification cases. The
/// command line parses the inputs and formats what these return.

#include "fem/hinge_analysis.hpp"
#include "fem/leaf_spring.hpp"
#include "reduction/planar_mechanism.hpp"
#include "study/models.hpp"
#include "study/study.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace flexgrip::study {

// ---------------------------------------------------------------- a leaf spring

struct LeafLoad {
  Eigen::Vector2d force = Eigen::Vector2d::Zero();  ///< tip force (x along the leaf, y across), N
  double moment = 0.0;                              ///< tip moment about z, N·m
};

struct LeafSolve {
  fem::LeafSpringResult result;
  double bending_stiffness = 0.0;  ///< EI = E w t³/12, N·m²
  double alpha = 0.0;              ///< |F| L²/EI, the elastica's load parameter
};

/// One leaf of the study's material under a tip load (`flexgrip leaf`), 2-D or 3-D. Throws
/// InputError for a leaf that is not positive or not slender (thickness ≥ L/4).
[[nodiscard]] LeafSolve solve_leaf(const Material& material, LawKind law, const fem::LeafSpring& leaf, const LeafLoad& load,
                                   const fem::LeafSpringOptions& options, bool solid);

// ---------------------------------------------------------------- one hinge, deformed

/// The 3-D FEM of one hinge turned to `angle` (rad, 0 < |θ| < 80°) in ≈ 4° steps, with the
/// fields at the end (`flexgrip render hinge`). Throws InputError for the angle.
[[nodiscard]] fem::HingeResponse deformed_hinge(const Study& study, const mesh::HingeGeometry& hinge, double angle);

/// The analysis options deformed_hinge uses (the mesh the fields live on).
[[nodiscard]] fem::HingeAnalysisOptions deformed_hinge_options(double angle);

// ---------------------------------------------------------------- the gripper at one load

/// The gripper's equilibrium for object x (m) and inputs u (N), followed from the nominal grasp
/// when that converges (`flexgrip prbm`, `flexgrip render gripper`). Throws InputError when the
/// object does not fit the gripper; a failed solve is returned with its message.
[[nodiscard]] reduction::Equilibrium grasp_at(const Study& study, const reduction::Mechanism& m, const blm::ParamVector& x,
                                              const blm::InputVector& u);

/// The gripper with no object and no load: the hinges at their neutral angles.
[[nodiscard]] reduction::Equilibrium unloaded_pose(const Study& study, const reduction::Mechanism& m);

/// The object x placed in the open gripper (unloaded_pose) and the gripper closed on it to the
/// inputs u (continuation in f_a from 0): the equilibrium an experiment reaches, which need not be
/// the one followed from the nominal grasp where a contact can be open or closed.
[[nodiscard]] reduction::Equilibrium closing_from_open(const Study& study, const reduction::Mechanism& m, const blm::ParamVector& x,
                                                       const blm::InputVector& u);

// ---------------------------------------------------------------- pull-out with friction

/// The vertical pull-out force at which the palm lets go of the nominal object (thesis Fig. 15),
/// per actuator force, three ways: frictionless; with friction that follows the load path (the
/// object held frictionless at f_a = `start_actuator`, followed there from the nominal grasp; the
/// gripper closes on from there with friction: contacts stick where they closed,
/// then the object is pulled: reduction::palm_release_along_path); and with the stick spring
/// anchored at the reference pose (the PRBM's `[gripper] friction`).
struct PullOutPoint {
  double actuator = 0.0;              ///< f_a, N
  double frictionless = -1.0;         ///< N (−1: no equilibrium on the way)
  double path = -1.0, spring = -1.0;  ///< with μ, N (−1: no equilibrium on the way)
  std::string message;                ///< where the path stopped, when it did
};
struct PullOutCurve {
  double friction = 0.0;  ///< μ at every contact
  std::vector<PullOutPoint> points;
  int palm = 4;  ///< the contact whose opening is the release
};
/// Throws InputError for a gripper without a contact named "palm" or an actuator force outside
/// the study's actuator range.
[[nodiscard]] PullOutCurve pull_out_curve(const Study& study, const reduction::Mechanism& m, const std::vector<double>& actuator_forces,
                                          double friction, double start_actuator = 2.0);

/// The path model's pull-out force (N) at each actuator force, friction μ at every contact; −1
/// where the path finds no equilibrium. What a calibration to measured pull-out forces fits.
[[nodiscard]] std::vector<double> path_pull_outs(const Study& study, const reduction::Mechanism& m,
                                                 const std::vector<double>& actuator_forces, double friction, double start_actuator = 2.0);

/// The least μ at which the path model's pull-out exceeds the frictionless one by `gap` N at
/// actuator force `actuator` (a rising scan to 1.6, then bisection). Throws InputError when no μ
/// of the scan gives the gap, naming the largest gap it found.
[[nodiscard]] double fit_path_friction(const Study& study, const reduction::Mechanism& m, double actuator, double gap,
                                       double start_actuator = 2.0);

/// The contact named "palm", whose opening is the pull-out. Throws InputError when there is none.
[[nodiscard]] int palm_contact(const reduction::Mechanism& m);

/// The frictionless start of a pull-out's path: the nominal object held at f_a = `start_actuator`
/// (the inputs `u0`), followed there from the nominal grasp (closing the gripper on it from the
/// open pose converges for fewer designs: docs/validation.md). Throws NoConvergence.
[[nodiscard]] reduction::Equilibrium path_start(const Study& study, const reduction::Mechanism& m, double start_actuator,
                                                blm::InputVector& u0);

// ---------------------------------------------------------------- verification

struct VerificationCase {
  std::string name;
  double value = 0.0;
  double reference = 0.0;  ///< the closed form or published table
  double tolerance = 0.0;  ///< relative (absolute when reference is 0)
  /// A case checked against bounds instead of a value (reference and tolerance unused).
  std::optional<std::pair<double, double>> bracket;
  /// Relative distance from the reference (absolute when it is 0), or outside the bracket (0 inside).
  [[nodiscard]] double error() const;
  [[nodiscard]] bool passed() const { return error() <= tolerance; }
};

struct Verification {
  std::vector<VerificationCase> cases;
  bool converged = true;  ///< every solve behind the cases converged
};

/// The FEM against closed forms (thesis-notes §4–5, `flexgrip verify`): the elastica table
/// (Mattiasson 1981) in 2-D and 3-D, the roll-up of a leaf under M = 2πEI/L, and cross hinge 1's
/// K0 and axial-load slope against ΣEI/L and −L/6.
[[nodiscard]] Verification verify_closed_forms();

}  // namespace flexgrip::study
