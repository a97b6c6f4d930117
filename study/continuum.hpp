#pragma once
/// @file The reduction error of a study's PRBM: its contact forces, sensors, BLM and control law
/// against the whole gripper as a continuum (reduction::ContinuumGripper, every TFCH hinge its own
/// FEM), at the nominal grasp and over a sample of objects (`flexgrip reduction-error`).

#include "blm/blm_model.hpp"
#include "blm/control_law.hpp"
#include "mesh/tet_mesh.hpp"
#include "reduction/planar_mechanism.hpp"
#include "study/scene.hpp"
#include "study/stages.hpp"
#include "study/study.hpp"

#include <string>
#include <vector>

namespace flexgrip::study {

struct ReductionErrorOptions {
  HingeModelKind model = HingeModelKind::plane;  ///< the continuum's hinges: 2-D T6 profiles or 3-D T10
  int samples = 200;  ///< objects (and f_a) of the Fig. 11 comparison solved both ways (0: the nominal grasp only)
  bool blm = true;    ///< the continuum BLM and the control law on it
  int threads = 0;    ///< hinges linearised at once (0: the machine's cores)
  /// objects of the grasp check closed around the continuum (needs `blm`; 0: none): the sensors
  /// read from the continuum, the control law on the PRBM's BLM, its inputs applied to the continuum
  int grasp_check = 0;
  /// the pull-out along a loading path (thesis Fig. 15, study::pull_out_curve's path) at this
  /// actuator force, both ways: frictionless and, with gripper.friction > 0, with the path
  /// friction model at that μ (N; 0: none)
  double pull_out = 0.0;
};

/// One output at the nominal grasp, both ways.
struct OutputError {
  std::string name;
  std::string unit;  ///< "N", "m", "rad"
  double prbm = 0.0, continuum = 0.0;
  /// (PRBM − continuum) / |continuum|, or 0 when the continuum reads 0
  [[nodiscard]] double relative() const { return continuum != 0.0 ? (prbm - continuum) / std::abs(continuum) : 0.0; }
};

/// A BLM matrix's relative Frobenius error ‖PRBM − continuum‖ / ‖continuum‖.
struct MatrixError {
  std::string name;
  double relative = 0.0;
};

/// Per contact over the sample: the largest and the RMS |PRBM − continuum|, N.
struct SampleError {
  std::string contact;
  double max = 0.0, rms = 0.0;
  double max_relative = 0.0;  ///< the largest |Δf| / f̄ (the continuum's nominal force: a contact that nearly opens has f ≈ 0)
};

/// The grasp check (study/grasp_check.hpp: the same objects and sensor noise) with the continuum as
/// the gripper the robot holds, beside the PRBM's own check.
struct ContinuumGraspCheck {
  int samples = 0;
  int held = 0, crushed = 0, dropped = 0, infeasible = 0;  ///< on the continuum
  int failed = 0;                                          ///< objects where the PRBM or the continuum found no equilibrium
  /// of those, where the continuum found none under the chosen inputs, followed from ū
  int short_of_inputs = 0;
  std::string first_failure;  ///< the first such object, how far it got and why
  int prbm_held = 0, prbm_crushed = 0, prbm_dropped = 0, prbm_infeasible = 0, prbm_failed = 0;  ///< the PRBM's check
  int changed = 0;                          ///< objects held on one and not on the other
  double max_force = 0.0, min_force = 0.0;  ///< the continuum's contact forces under the chosen inputs, N
  /// per object, how far from failing (GraspCheck::margins, N): on the continuum and on the PRBM
  std::vector<double> margins, prbm_margins;
  /// per object, the share of its chosen inputs (from ū) the continuum carries: 1 where it solved,
  /// < 1 where a hinge became unstable on the way, 0 where it was not tried
  std::vector<double> reached;
  double seconds = 0.0;
};

/// The path pull-out force at which the palm lets go (reduction::palm_release_along_path), both ways.
struct PullOutError {
  double actuator = 0.0;  ///< f_a, N
  double friction = 0.0;  ///< μ of the path with friction (0: only the frictionless path)
  OutputError frictionless{"pull-out, frictionless", "N"}, path{"pull-out, path friction", "N"};
  int increments = 0;    ///< the continuum's increments over both paths
  double seconds = 0.0;  ///< the continuum's paths, s
};

struct ReductionError {
  std::string model;  ///< "2-D (T6)" or "3-D (T10)"
  std::vector<OutputError> contacts, sensors, hinge_angles;
  int hinges = 0;        ///< FEM hinges in the continuum
  int hinge_dofs = 0;    ///< their FEM unknowns
  int iterations = 0;    ///< Newton iterations of the nominal grasp
  double seconds = 0.0;  ///< the nominal grasp's continuum solve, s

  std::vector<MatrixError> matrices;  ///< f̄, J_f, H_f, L_f, s̄, J_z (with `blm`)
  blm::BlmModel prbm_blm, continuum_blm;
  blm::ControlResult prbm_control, continuum_control;  ///< the study's control law on each (its sensors, prior, direction)
  double blm_seconds = 0.0;

  std::vector<SampleError> sample;  ///< per contact (with samples)
  int sampled = 0;                  ///< objects solved both ways with every contact closed
  int skipped = 0;                  ///< objects where the PRBM found no equilibrium or opened a contact
  int failed = 0;                   ///< objects where the continuum did not converge
  double sample_seconds = 0.0;

  ContinuumGraspCheck grasp_check;  ///< with options.grasp_check > 0

  /// With gripper.friction > 0: the nominal grasp's contact forces with friction on both sides
  /// (the study's own PRBM, its friction model in the continuum too); everything above is the
  /// frictionless gripper's, as the BLM is. Empty without friction.
  std::vector<OutputError> friction_contacts;
  double friction = 0.0;
  int friction_iterations = 0;

  PullOutError pull_out;  ///< with options.pull_out > 0 (actuator 0: not asked)
};

/// Solves the study's gripper both ways. Throws InputError when the study has no TFCH hinge in
/// its mechanism (nothing to mesh) or uses Table VI's hinge models, NoConvergence when the
/// continuum finds no nominal grasp (saying how far it got).
/// With `mechanism` and `nominal` (the study's frictionless gripper and its nominal grasp, e.g.
/// a StudyRun's), the PRBM is not built again.
[[nodiscard]] ReductionError reduction_error(const Study& study, const ReductionErrorOptions& options = {},
                                             const reduction::Mechanism* mechanism = nullptr,
                                             const reduction::Equilibrium* nominal = nullptr);

/// The 2-D continuum's equilibrium at (x, u) and every FEM hinge's field there (for a figure).
struct ContinuumGrasp {
  reduction::Equilibrium equilibrium;     ///< frictionless, as the continuum is
  std::vector<HingeProfileField> fields;  ///< per FEM hinge: nodal displacements (design frame), element strain
};

/// Solves the study's gripper `m` as a 2-D continuum at (x, u) from the PRBM's equilibrium
/// `start` there. Throws NoConvergence saying how far it got.
[[nodiscard]] ContinuumGrasp continuum_grasp(const Study& study, const reduction::Mechanism& m, const blm::ParamVector& x,
                                             const blm::InputVector& u, const reduction::Equilibrium& start);

/// The whole gripper as a CalculiX deck (reduction::to_ccx_deck) and what flexgrip's 3-D
/// continuum gives on the same mesh and law, St Venant–Kirchhoff (ccx's *ELASTIC under NLGEOM).
struct CalculixGripperOptions {
  mesh::PlateMeshOptions mesh{3, 2, 1,
                              2.0};  ///< every hinge's T10 mesh (per leaf: along, across, layers, grading); finer ones stall in ccx 2.20
  int increments = 20;               ///< the ccx step's initial increment: 1/increments of the load
  double anchor_distance = 10.0;     ///< m, the contact springs' anchors behind the surfaces
  int threads = 0;
};
struct CalculixGripper {
  std::string deck;                   ///< the .inp text
  std::vector<OutputError> contacts;  ///< per contact: the PRBM's force (prbm) and the continuum's on the deck's mesh (continuum), N
  int hinges = 0, nodes = 0, elements = 0, hinge_dofs = 0;
  int iterations = 0;  ///< the continuum's Newton iterations
  double seconds = 0.0;
};
/// At the study's nominal grasp (x̄, ū), the deck anchored at the PRBM's contact points. Throws
/// InputError as reduction_error does and for what the deck cannot hold (reduction::to_ccx_deck),
/// NoConvergence when the continuum finds no grasp.
[[nodiscard]] CalculixGripper calculix_gripper(const Study& study, const CalculixGripperOptions& options = {});

}  // namespace flexgrip::study
