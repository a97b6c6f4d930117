#pragma once
/// @file The whole gripper as a continuum: the PRBM's mechanism with each TFCH hinge its own FEM.
///
/// Every hinge of the mechanism whose design is given is replaced by its FEM
/// (fem::CondensedHinge: the hinge table's mesh and law), its fixed block tied to the hinge's
/// body a and its moving block to body b; everything else — guides, contacts, the object and its
/// supports, the actuators — is the PRBM's. The unknowns are the bodies' poses and every hinge's
/// nodal displacements; Newton's method on the total potential energy solves for all of them at
/// once, each hinge's interior condensed onto its block's pose in every iteration (in parallel
/// over the hinges), with an energy line search. See docs/continuum-gripper.md.
///
/// Frames: a mechanism hinge's pose w = (d_x, d_y, t) (reduction::HingePose: d in the hinge frame
/// of body a, t = φ_b − φ_a − neutral) is its FEM block's pose p = S (d − neutral_offset, t),
/// with the master at S·neutral_offset: the unloaded gripper's hinge state is the FEM's
/// stress-free one. S = diag(−1, 1, −1) for a mirrored hinge (its design's mirror image), else I.

#include "fem/condensed_hinge.hpp"
#include "reduction/planar_mechanism.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace flexgrip::reduction {

/// An increment of a loading path's friction (solve_increment): μ per contact and the history.
struct PathFriction {
  const std::vector<double>* mu = nullptr;
  const FrictionHistory* history = nullptr;
};

/// The design of a hinge the continuum model meshes: the mechanism's hinges whose model has this
/// id become FEM hinges.
struct ContinuumHingeDesign {
  mesh::HingeGeometry geometry;  ///< its id is the hinge models' id
  double modulus_scale = 1.0;    ///< every modulus × this (the PRBM model's 3-D width correction; 1: none)
};

struct ContinuumOptions {
  /// The hinge table's analysis options: the meshes (mesh, mesh_3d), the plane mode and the
  /// Newton options of each hinge's placement solve.
  fem::HingeAnalysisOptions analysis;
  int threads = 0;                   ///< hinges linearised at once (0: the machine's cores)
  int max_iterations = 40;           ///< Newton iterations of the whole
  double tolerance = 1e-9;           ///< ‖∂Π/∂q‖ (the bodies' equations) relative to the load scale, as SolveOptions
  double interior_tolerance = 1e-8;  ///< every hinge's ‖∂W/∂u‖ relative to its force scale
  /// After a converged solve, the next starts each hinge from its last state moved by its
  /// linearised response to the new pose (not from the unloaded hinge); placed anew when that
  /// fails. Off: every solve places the hinges from the unloaded state.
  bool warm_start = true;
};

/// A dead load on a body: a force at its origin and a moment (world), N and N·m.
struct BodyLoad {
  int body = 1;
  Eigen::Vector2d force = Eigen::Vector2d::Zero();
  double moment = 0.0;
};

/// What the continuum gives at an equilibrium.
struct ContinuumEquilibrium {
  /// Bodies' poses, contact forces and sensor readings as the PRBM reports them; a link force
  /// reads its FEM hinge's block force. `converged` false with `message` saying how far it got.
  Equilibrium equilibrium;
  std::vector<std::string> hinges;      ///< the FEM hinges, by mechanism hinge name
  std::vector<Eigen::Vector3d> poses;   ///< their block poses p (design frame), m, m, rad
  std::vector<Eigen::Vector3d> forces;  ///< their block forces ∂W/∂p (design frame), N, N, N·m
  std::vector<double> energies;         ///< their strain energies, J
  int hinge_dofs = 0;                   ///< FEM unknowns of all hinges
  int placement_failures = 0;
  double seconds = 0.0;
};

/// With the mechanism's friction on (Mechanism::friction, the regularised Coulomb forces from the
/// touching pose) the Newton step is an LU solve and the line search is on the residual, the
/// hinges linearised at each trial; the BLM stays frictionless (linearise refuses friction).
/// Explicitly instantiated for Dim = 2 (T6 plane model) and 3 (T10).
template <int Dim>
class ContinuumGripper {
 public:
  /// Meshes each hinge of `m` whose model id is a design's; the others (springs, table models)
  /// keep their PRBM model. Throws InputError for impossible geometry.
  ContinuumGripper(const Mechanism& m, const std::vector<ContinuumHingeDesign>& designs, std::shared_ptr<const fem::MaterialLaw> law,
                   ContinuumOptions options = {});
  ContinuumGripper(ContinuumGripper&&) noexcept;
  ~ContinuumGripper();

  /// The equilibrium at object parameters x (n_x, m) and inputs u (n_u, N), with the extra body
  /// loads, from the state `start` (a PRBM equilibrium: its poses, each hinge's FEM placed at
  /// them). Never throws on a failed solve: `converged` is false and `message` says where it stopped.
  /// A warm solve that fails is tried again from the unloaded hinges unless `cold_retry` is false
  /// (a continuation's trial step, halved instead).
  [[nodiscard]] ContinuumEquilibrium solve(const blm::ParamVector& x, const blm::InputVector& u, const Eigen::VectorXd& start,
                                           const std::vector<BodyLoad>& loads = {}, bool cold_retry = true);

  /// One increment of a loading path with Coulomb friction that follows it (solve_increment's
  /// model: μ_i at contact i mapped from `history`, the mechanism's own friction ignored), from
  /// the converged state `from` (the bodies' poses; the hinges move on from their last state). On
  /// convergence `history` moves to the new state; it is left as it was when the solve fails.
  [[nodiscard]] ContinuumEquilibrium solve_increment(const blm::ParamVector& x, const blm::InputVector& u, const Eigen::VectorXd& from,
                                                     const std::vector<double>& mu, FrictionHistory& history);

  /// The BLM at (x̄, ū) of the continuum, from its converged equilibrium `at` (the last solve's,
  /// so the hinges hold its state): f̄, s̄; J_f, L_f, J_z by the implicit function theorem on the
  /// whole gripper's condensed tangent (one factorisation); H_f = ∂J_f/∂f_a by central
  /// differences of that over two re-solves at f_a ± `actuator_step` (N). The hinges are left at
  /// `at`'s state. Throws NoConvergence when `at` did not converge or a re-solve fails,
  /// InputError when the tangent is singular.
  [[nodiscard]] blm::BlmModel linearise(const blm::ParamVector& x_bar, const blm::InputVector& u_bar, const ContinuumEquilibrium& at,
                                        const std::string& name = "continuum", double actuator_step = 0.05);

  /// The unloaded gripper: the bodies' poses at which every FEM hinge's block pose is zero (its
  /// FEM stress-free), by Gauss–Newton from `start` (the object's poses kept). Throws InputError
  /// when the hinges' neutral angles and offsets admit no such pose (to 1e-10 m, rad).
  [[nodiscard]] Eigen::VectorXd unloaded_state(const Eigen::VectorXd& start) const;

  /// Which mechanism hinges are FEM hinges (indices into m.hinges).
  [[nodiscard]] const std::vector<int>& fem_hinges() const { return indices_; }
  [[nodiscard]] fem::CondensedHinge<Dim>& hinge(int k) { return hinges_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] const fem::CondensedHinge<Dim>& hinge(int k) const { return hinges_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] const Mechanism& mechanism() const { return m_; }

 private:
  Mechanism m_;        // the mechanism as given (its outputs)
  Mechanism springs_;  // the same without its FEM hinges (the rest of the energy)
  std::vector<int> indices_;
  std::vector<fem::CondensedHinge<Dim>> hinges_;
  ContinuumOptions options_;
  bool warm_ = false;                 // the hinges hold a converged solve's states
  std::optional<PathFriction> path_;  // during solve_increment
  [[nodiscard]] ContinuumEquilibrium solve_once(const blm::ParamVector& x, const blm::InputVector& u, const Eigen::VectorXd& start,
                                                const std::vector<BodyLoad>& loads, bool warm);
};

extern template class ContinuumGripper<2>;
extern template class ContinuumGripper<3>;

}  // namespace flexgrip::reduction
