#pragma once
/// @file A planar flexure mechanism holding an object: the gripper's pseudo-rigid-body model
/// (PRBM, thesis §II-D and Appendix B).
///
/// Rigid bodies (body 0 is the ground) carry flexure hinges (HingeModel elements between two
/// bodies), guides (a prismatic support: stiff across and in rotation, a spring along), and
/// contact surfaces. The object is one rigid body made of n circles (thesis eq. 1, n = 5 there):
/// reference point (x_o, y_o), circle i at (x_o + x_i, y_o + y_i) in its placed pose. Its displacement w and
/// rotation ψ from that pose are unknowns, held by the contacts and a weak support spring.
/// Contacts follow thesis Appendix B: a normal spring from the contact point on a straight surface
/// to the circle centre, active when the distance is below the circle's radius. The actuator
/// force f_a pushes the slider along its guide (further actuators push their bodies with
/// u_4, u_5, ...); the object is loaded by −(f_e,x, f_e,y) (the inertial load of a gripper
/// accelerating with f_e/m: docs/gripper-model.md).
///
/// Equilibrium minimises the total potential energy with a dense Newton method with line search;
/// element derivatives come from nested forward-mode automatic differentiation (Eigen's
/// AutoDiffScalar), to third order for the bi-linear term H_f.

#include "blm/blm_model.hpp"
#include "reduction/hinge_model.hpp"

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace flexgrip::reduction {

/// Index of the controlled actuator force f_a in u = (f_e,x, f_e,y, f_a, u_4, ...).
inline constexpr int actuator_input = 2;

struct Body {
  std::string name;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< pose reference point, world, m (ignored for the object)
};

/// A flexure hinge between bodies a and b at `point`; its y axis (bisector) points along
/// `bisector` (world angle in the reference pose, rad). θ = φ_b − φ_a.
struct Hinge {
  std::string name;
  int body_a = 0, body_b = 0;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double bisector = 0.0;
  HingeModel model;
  double neutral = 0.0;  ///< θ at which the hinge carries no moment (the unloaded gripper), rad
  /// relative displacement d (hinge frame) at which it carries no force, m: with `neutral`, the
  /// unloaded pose, so that the reference pose need not be stress-free
  Eigen::Vector2d neutral_offset = Eigen::Vector2d::Zero();
  bool mirrored = false;  ///< `model` is the mirror image (x ↦ −x, mirrored()) of its design's: the other finger's hinge
};

/// A prismatic support of body b on body a: springs across and in rotation, and along `direction`
/// with rest position `rest` (m along the direction from the reference).
struct Guide {
  std::string name;
  int body_a = 0, body_b = 0;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitY();
  double stiffness_along = 0.0;     ///< N/m
  double stiffness_across = 1e7;    ///< N/m
  double stiffness_rotation = 1e4;  ///< N·m/rad
  double rest = 0.0;
};

/// A straight contact surface on `body` through `point` with unit `normal` toward the object
/// (reference pose, world), touching circle `circle` (0-based) of radius `radius`.
struct Contact {
  std::string name;
  int body = 0;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
  int circle = 0;
  double radius = 0.038;   ///< m
  double stiffness = 1e4;  ///< N/m of penetration
};

enum class SensorKind {
  slider_position,  ///< displacement of `body` along `direction` from the unloaded gripper, m
  link_force,       ///< axial force of the link at hinge `index` (tension > 0), N
  hinge_angle,      ///< deflection θ − neutral of hinge `index`, rad
  contact_force,    ///< −f of contact `index` (a load cell in compression reads < 0), N
  strain_gauge      ///< strain at `gauge` on a leaf of hinge `index`: its model's fit in θ − neutral and N (dimensionless)
};

struct Sensor {
  std::string name;
  SensorKind kind = SensorKind::slider_position;
  int index = 0;           ///< body (slider_position), hinge (link_force, hinge_angle, strain_gauge) or contact
  fem::StrainGauge gauge;  ///< strain_gauge: where on the hinge's leaves (its model's frame)
  Eigen::Vector2d direction = Eigen::Vector2d::UnitY();  ///< slider_position only
  double offset = 0.0;                                   ///< added to the reading (slider position of the unloaded gripper)
  /// link_force: the link's other end (world, reference pose); the link is the hinge's body that
  /// is not `fixed_end_body`.
  Eigen::Vector2d other_end = Eigen::Vector2d::Zero();
  int link_body = 0;
};

/// A further actuator: its force (an input after f_a) pushes `body` along `direction`.
struct Actuator {
  std::string name;
  int body = 1;
  Eigen::Vector2d direction = -Eigen::Vector2d::UnitY();  ///< unit, world
};

struct Mechanism {
  std::vector<Body> bodies;  ///< [0] is the ground
  std::vector<Hinge> hinges;
  std::vector<Guide> guides;
  std::vector<Contact> contacts;  ///< any number; each circle is touched by at least one
  std::vector<Sensor> sensors;
  int circles = 5;  ///< circles of the object (the thesis: 5)
  /// x = (x_o, y_o, x_1, y_1, ...) with the circles relative to the reference point (the thesis's
  /// eq. 1), or, without it, x = (x_1, y_1, ...), each circle's centre itself; the object then
  /// turns about its body's origin.
  bool reference_point = true;
  int slider = 1;                                         ///< body the controlled actuator force f_a acts on
  Eigen::Vector2d actuation = -Eigen::Vector2d::UnitY();  ///< direction of f_a (unit)
  std::vector<Actuator> more_actuators;                   ///< inputs u_4, u_5, ... (held at their nominal by the control law)
  int object = 0;                                         ///< body index of the object
  double object_support = 200.0;                          ///< translational support spring of the object, N/m
  double object_rotation_support = 0.01;                  ///< N·m/rad
  bool load_dependence = true;                            ///< hinge stiffness changes with the axial load (dK/dN)
  /// Coulomb friction coefficient at the finger and palm contacts (0: frictionless, as the
  /// thesis). Friction sticks from the reference (touching) pose with a tangential spring of
  /// the contact stiffness and slides at μN, regularised as μN·tanh(k s/(μN)): the forces are
  /// not a gradient, so the solve uses the residual with an LU-factorised Jacobian.
  double friction = 0.0;
  /// Where a solve without a start state begins (e.g. the nominal grasp of a built-in gripper);
  /// empty: the reference pose.
  Eigen::VectorXd initial_state;

  /// Throws InputError (blm/input_error.hpp) naming the field: body indices out of range,
  /// unknown circles or a circle no contact touches, non-positive stiffnesses or radii, a body
  /// that no chain of hinges and guides ties to the ground.
  void validate() const;
  [[nodiscard]] int unknowns() const { return 3 * (static_cast<int>(bodies.size()) - 1); }
  /// n_x = 2 + 2·circles (2·circles without the reference point) and n_u = 3 + more_actuators.
  [[nodiscard]] int param_count() const { return (reference_point ? 2 : 0) + 2 * circles; }
  [[nodiscard]] int input_count() const { return 3 + static_cast<int>(more_actuators.size()); }
  /// Index of a named body/hinge; throws InputError listing the names when unknown.
  [[nodiscard]] int body_index(const std::string& name) const;
  [[nodiscard]] int hinge_index(const std::string& name) const;
};

struct SolveOptions {
  int max_iterations = 60;
  double tolerance = 1e-9;  ///< ‖gradient‖ relative to the load scale
  int max_load_steps = 64;  ///< continuation steps from a start state before giving up
};

struct Equilibrium {
  bool converged = false;
  Eigen::VectorXd q;                ///< body displacements (u_x, u_y, φ) per body 1.., m, rad
  blm::ForceVector contact_forces;  ///< n_c, N
  Eigen::VectorXd sensor_readings;  ///< SI
  std::vector<bool> in_contact;     ///< per contact
  /// Per contact, stiffness × penetration: the contact force where closed, negative by the
  /// opening (times the stiffness) where open, N. Continuous through a contact's opening.
  Eigen::VectorXd signed_contact_forces;
  int iterations = 0;
  double residual = 0.0;  ///< ‖∂Π/∂q‖ at the end, N
  std::string message;    ///< why it stopped, empty when converged
};

/// Static equilibrium for object parameters x (n_x, m) and inputs u (n_u, N). Starts from `start`
/// (another equilibrium of the same mechanism, or the reference pose when empty) and follows a
/// straight path in (x, u) from `start`'s parameters when a direct Newton solve fails.
[[nodiscard]] Equilibrium solve_equilibrium(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u,
                                            const Equilibrium* start = nullptr, const blm::ParamVector* start_x = nullptr,
                                            const blm::InputVector* start_u = nullptr, const SolveOptions& options = {});

/// Coulomb friction that follows the load path: per contact, the stretch ξ of a tangential spring
/// of the contact's stiffness (its force k ξ, |k ξ| ≤ μN), the tangential coordinate s of the last
/// converged state, and whether the contact was closed there. A contact sticks where it closed.
struct FrictionHistory {
  std::vector<double> stretch;     ///< m
  std::vector<double> tangential;  ///< m
  std::vector<bool> touching;
};

/// Every closed contact of the state `e` stuck where it is, with no tangential force yet.
[[nodiscard]] FrictionHistory stick_where_closed(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u,
                                                 const Equilibrium& e);

/// One quasi-static increment of a loading path: the equilibrium at inputs u from the state
/// `from`, with friction μ_i at contact i mapped from the history (stick while the trial force
/// k (ξ + Δs) stays within μN, slide at ±μN beyond: it reverses where the load does). The
/// mechanism's own friction setting is ignored. On convergence `history` moves to the new state;
/// a contact that closed in the increment starts sticking there. Make the increments small (the
/// path is the answer).
[[nodiscard]] Equilibrium solve_increment(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u, const Equilibrium& from,
                                          const std::vector<double>& mu, FrictionHistory& history, const SolveOptions& options = {});

/// The equations of such an increment at state q: R(q) = ∂Π/∂q (the mechanism's own friction
/// ignored) plus the Coulomb forces μ_i mapped from `history`, and, when J is given, ∂R/∂q (not
/// symmetric). What solve_increment zeroes; a whole-gripper continuum adds its hinges to it.
void increment_residual(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u,
                        const std::vector<double>& mu, const FrictionHistory& history, Eigen::VectorXd& r, Eigen::MatrixXd* J);

/// Moves `history` to the converged state q of an increment (as solve_increment does on
/// convergence): each closed contact keeps its mapped stretch, a contact that closed sticks there.
void accept_increment(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u,
                      const std::vector<double>& mu, FrictionHistory& history);

/// The total potential energy Π at state q, J.
[[nodiscard]] double potential_energy(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u);

/// ∂Π/∂q (and, when H is given, ∂²Π/∂q²) of the total potential energy at state q.
void energy_derivatives(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u,
                        Eigen::VectorXd& gradient, Eigen::MatrixXd* hessian);

/// ∂²Π/∂q∂p at state q, p = (x, u) the parameters and inputs: nq × (n_x + n_u), the rates of the
/// equilibrium equations in the parameters.
[[nodiscard]] Eigen::MatrixXd parameter_hessian(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x,
                                                const blm::InputVector& u);

/// The contact forces then the sensor readings at state q (as evaluate_state) and their gradient
/// over (q, x, u): (n_c + n_s) × (nq + n_x + n_u).
void output_derivatives(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u,
                        Eigen::VectorXd& values, Eigen::MatrixXd& gradient);

/// The equilibrium equations R(q) = ∂Π/∂q, plus the regularised friction forces when the
/// mechanism's friction is on (what solve_equilibrium zeroes), and, when J is given, ∂R/∂q.
void equilibrium_residual(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u,
                          Eigen::VectorXd& r, Eigen::MatrixXd* J);

/// The implicit-function derivative of the equilibrium q of `m` at (x, u): for rates Ṙ of the
/// residual at fixed q (one column per parameter of a family of mechanisms, x and u included),
/// dq = −(∂R/∂q)⁻¹ Ṙ. Throws InputError when ∂R/∂q is singular at q.
[[nodiscard]] Eigen::MatrixXd equilibrium_tangent(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x,
                                                  const blm::InputVector& u, const Eigen::MatrixXd& residual_rates);

/// Hinge `index`'s rotational moment M_e (N·m) at state q and its gradient over q.
double hinge_rotational_moment(const Mechanism& m, const Eigen::VectorXd& q, int index, Eigen::VectorXd* gradient);

/// Contact forces, sensor readings and contact states at state q (need not be an equilibrium).
[[nodiscard]] Equilibrium evaluate_state(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x,
                                         const blm::InputVector& u);

/// Throws InputError ("object.x: ...") when an object with parameters x does not fit the open
/// gripper: a circle reaching more than half its radius through a contact surface in the
/// reference pose, or parameters that are not finite.
void check_object(const Mechanism& m, const blm::ParamVector& x);

/// The BLM at (x̄, ū) from implicit-function derivatives of the converged equilibrium `at`:
/// f̄, J_f, L_f, H_f (third-order energy derivatives), s̄, J_z. Throws std::runtime_error when
/// `at` did not converge, its tangent is singular, or friction is on (the BLM is frictionless).
[[nodiscard]] blm::BlmModel linearise(const Mechanism& m, const blm::ParamVector& x_bar, const blm::InputVector& u_bar,
                                      const Equilibrium& at, const std::string& name = "regenerated");

/// Names a BLM of `m` after it: its contacts, object parameters, inputs and sensors, and the
/// controlled actuator's index (what linearise gives every model it makes).
void label_blm(const Mechanism& m, blm::BlmModel& b);

/// A hinge's relative displacement d (hinge frame, m) and rotation θ = φ_b − φ_a (rad) in state q.
[[nodiscard]] std::pair<Eigen::Vector2d, double> hinge_state(const Mechanism& m, const Eigen::VectorXd& q, int hinge);

/// A hinge deflected beyond the range its model was fitted on (the FEM curve is extrapolated there).
struct HingeBeyondFit {
  std::string name;
  double deflection = 0.0;    ///< θ − neutral, rad
  double fitted_range = 0.0;  ///< the model's |θ| limit, rad
};

/// The hinges of `m` whose deflection in state `q` exceeds their model's fitted range (a table
/// model, fitted_range 0, has none). Empty when every hinge is within its fit.
[[nodiscard]] std::vector<HingeBeyondFit> hinges_beyond_fit(const Mechanism& m, const Eigen::VectorXd& q);

/// What the object's artificial supports (object_support, object_rotation_support: springs that
/// keep an object whose contacts open in place) carry in state q, and its share of the load:
/// |force| against the external force |f_e| (u's first two entries), or with none, against the
/// largest contact force. A support that carries much is holding what the gripper should.
struct SupportLoad {
  Eigen::Vector2d force = Eigen::Vector2d::Zero();  ///< N, on the object
  double moment = 0.0;                              ///< N·m
  double share = 0.0;                               ///< |force| / |f_e| (or the largest contact force)
};
[[nodiscard]] SupportLoad support_load(const Mechanism& m, const Equilibrium& e, const blm::InputVector& u);

/// The mirror image of a hinge model (x ↦ −x in its frame): what the other finger's hinge is.
[[nodiscard]] HingeModel mirrored(const HingeModel& h);

/// World position of a point of body b (given in the reference pose) in state q.
[[nodiscard]] Eigen::Vector2d body_point(const Mechanism& m, const Eigen::VectorXd& q, int body, const Eigen::Vector2d& point);

/// Circle centres of the object in state q, world, m (circles×2).
[[nodiscard]] Eigen::MatrixX2d circle_centres(const Mechanism& m, const blm::ParamVector& x, const Eigen::VectorXd& q);

}  // namespace flexgrip::reduction
