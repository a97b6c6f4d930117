#pragma once
/// @file The whole gripper as a CalculiX (ccx 2.20) deck: the 3-D continuum of
/// reduction::ContinuumGripper<3> written so that ccx solves the same problem.
///
/// What ccx needed (docs/continuum-gripper.md, "CalculiX peer"):
/// - every hinge's T10 mesh as C3D10 elements, placed at the unloaded gripper (every hinge's FEM
///   stress-free: ContinuumGripper::unloaded_state) in world coordinates, a mirrored hinge's
///   elements reordered so that they keep a positive volume;
/// - each body a stiff truss tetrahedron (SPRINGA edges of `frame_stiffness`) held in its plane,
///   every node that moves with the body (its hinges' block nodes: a hinge's fixed block on its
///   body a, its moving block on body b) tied to the four corners by such springs; the ground's
///   block nodes clamped. ccx's *RIGID BODY converges poorly under loads (its nonlinear MPC: a
///   single hinge's block under a moment needs 4–6 iterations an increment and a cutback; the
///   gripper stalled at 27 % of the load), trusses rotate exactly. The FEM's free out-of-plane
///   block DOFs are zero by the hinges' z-symmetry;
/// - each contact a unilateral axial spring (SPRINGA, *SPRING, NONLINEAR) from the circle's centre
///   to an anchor node on the body `anchor_distance` behind the surface: its length is the
///   anchor distance plus the centre's distance from the surface, so the penetration r − d and
///   the penalty force k·max(r − d, 0) are the continuum's, and its line of action turns with the
///   body and lets the circle slide. The anchor sits on the normal through the contact point of
///   the state the deck is written for (the PRBM's grasp); a slide s from there shortens the
///   spring by s²/(2L) and tilts it by s/L;
/// - the object a frame like the bodies, its circles' centres on it, its support springs
///   (SPRING1) at its reference point, the rotation support a couple of two of them; each guide (on
///   the ground, along x or y) SPRING1 elements at its point, the rotation stiffness a couple of
///   its across springs at ±√(k_rot/k_across), any stress of the guide at the unloaded pose a load;
/// - the material *ELASTIC, which ccx's NLGEOM makes St Venant–Kirchhoff: compare with the
///   continuum on fem::StVenantKirchhoff;
/// - one NLGEOM *STATIC step, the actuator forces ramped from the unloaded gripper.

#include "blm/blm_model.hpp"
#include "reduction/continuum_gripper.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace flexgrip::reduction {

struct GripperDeckOptions {
  double youngs_modulus = 0.0;  ///< Pa (× each hinge's modulus_scale)
  double poisson_ratio = 0.0;
  double anchor_distance = 10.0;  ///< m: the contact springs' anchors behind the surfaces
  int increments = 20;            ///< the step's initial increment is 1/increments of the load
  double frame_size = 1.0;  ///< m: each body's truss frame (edges, and its offset from the mid-plane): wide against the anchor distance, so
                            ///< that an anchor's four ties are far from parallel
  double frame_stiffness = 1e10;  ///< N/m of every frame edge and tie
  std::string title;
  std::vector<std::string> notes;  ///< written as comment lines after the heading
};

/// The deck of `g`'s gripper at object parameters x and inputs u, its contact anchors placed at
/// `anchor_state` (bodies' poses; e.g. the PRBM's equilibrium at x, u). Throws InputError for
/// what the deck cannot hold: a hinge without FEM (a spring model), friction, a guide not on the
/// ground or not along x or y, neutral angles with no stress-free pose.
[[nodiscard]] std::string to_ccx_deck(const ContinuumGripper<3>& g, const blm::ParamVector& x, const blm::InputVector& u,
                                      const Eigen::VectorXd& anchor_state, const GripperDeckOptions& options);

/// What ccx computed, read back from its .dat at the step's end: each contact's force
/// k·max(r − d, 0) (N, the mechanism's order) from its spring's end nodes, its penetration
/// r − d and the contact point's slide from its anchor's normal (m). Throws std::invalid_argument when the .dat does
/// not reach the step's end or the deck is not a gripper deck.
struct DeckContacts {
  std::vector<double> forces;
  std::vector<double> penetrations;
  std::vector<double> slides;
};
[[nodiscard]] DeckContacts read_ccx_contacts(const std::string& deck, const std::string& dat);

}  // namespace flexgrip::reduction
