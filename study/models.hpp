#pragma once
/// @file The models a study describes, each built in one place: the material law, the hinge
/// models, the gripper's mechanism, the regenerated BLM and the hinges' relaxed stiffness K(t).

#include "blm/blm_model.hpp"
#include "fem/material/material_response.hpp"
#include "reduction/hinge_model.hpp"
#include "reduction/planar_mechanism.hpp"
#include "reduction/viscoelastic_hinge.hpp"
#include "study/study.hpp"

#include <memory>
#include <string>
#include <vector>

namespace flexgrip::study {

enum class LawKind {
  neo_hookean,  ///< compressible neo-Hookean (the default of every hinge analysis)
  st_venant_kirchhoff
};

/// The hyperelastic law of the study's material (Lamé parameters from E and ν).
[[nodiscard]] std::shared_ptr<const fem::MaterialLaw> material_law(const Material& material, LawKind kind = LawKind::neo_hookean);

/// The hinge models of hinges 1..7 of the study: from its 2-D FEM (`gripper.hinge_model = "fem"`)
/// or thesis Table VI ("table"). Throws InputError when a hinge 1..7 is missing.
[[nodiscard]] std::vector<reduction::HingeModel> hinge_models(const Study& study);

/// With gripper.hinge_width_correction: each FEM model of `hinges` (matched by id; springs and
/// table models are left) scaled by its hinge's 3-D/2-D small-angle stiffness ratio, the 3-D K0
/// solved (T10, linear) for the purpose. Otherwise `models` unchanged.
[[nodiscard]] std::vector<reduction::HingeModel> width_corrected(const Study& study, std::vector<reduction::HingeModel> models,
                                                                 const std::vector<mesh::HingeGeometry>& hinges);

/// Where the FEM reads strain: every strain gauge of the study's [mechanism], in the frame of the
/// hinge model it uses (a gauge on a mirrored hinge is the mirror image of the model's).
[[nodiscard]] std::vector<fem::StrainGauge> gauge_locations(const Study& study);

/// The study's [[springs]] as hinge models.
[[nodiscard]] std::vector<reduction::HingeModel> spring_models(const Study& study);

/// The gripper's mechanism: the study's [mechanism] with every name resolved, or flexgrip's
/// reconstruction of the thesis gripper; the study's friction and load dependence set.
[[nodiscard]] reduction::Mechanism gripper_mechanism(const Study& study);
/// The same from hinge models already built (`hinge_models(study)`); `states` (the thesis
/// gripper's construction, reduction::GripperStates) start its solves from a previous build.
[[nodiscard]] reduction::Mechanism gripper_mechanism(const Study& study, const std::vector<reduction::HingeModel>& models,
                                                     reduction::GripperStates* states = nullptr);

/// The same mechanism without friction: what the BLM is linearised from.
[[nodiscard]] reduction::Mechanism frictionless(reduction::Mechanism m);

/// The nominal grasp (x̄, ū) of a mechanism. Throws NoConvergence with how far Newton got.
[[nodiscard]] reduction::Equilibrium nominal_grasp(const Study& study, const reduction::Mechanism& m);

/// f̄, J_f, H_f, L_f, s̄, J_s of the frictionless mechanism at x̄, ū from its converged nominal
/// grasp. Throws InputError when a contact is open at the nominal grasp.
[[nodiscard]] blm::BlmModel linearise_nominal(const Study& study, const reduction::Mechanism& m, const reduction::Equilibrium& nominal);

/// The BLM regenerated from the study's PRBM (dataset "regenerated"). Throws NoConvergence when
/// the nominal grasp has no equilibrium, InputError when a contact is open there.
[[nodiscard]] blm::BlmModel regenerate_blm(const Study& study);

/// Per hinge: the viscoelastic spring fitted to its 2-D FEM relaxation, and its stiffness at
/// t = 0⁺ (first entry) and at `times` (IDA on the spring). SI.
struct HingeRelaxation {
  int id = 0;
  std::vector<double> times, stiffness;  ///< s, N·m/rad; times[0] = 0 (0⁺)
  reduction::ViscoelasticSpring spring;
  /// K(t) at one of `times`; throws InputError for a time that was not computed.
  [[nodiscard]] double at(double time) const;
};
/// The relaxed stiffness of every hinge of the study: the one place K(t) is computed.
[[nodiscard]] std::vector<HingeRelaxation> hinge_relaxations(const Study& study, const std::vector<double>& times);

/// The same hinge's spring at other times (IDA on the fitted spring; the FEM is not solved again).
[[nodiscard]] HingeRelaxation relaxation_curve(const HingeRelaxation& fitted, const std::vector<double>& times);

/// The gripper's mechanism with stand-in hinges (Table VI springs for the thesis gripper, unit
/// springs for a [mechanism]): its bodies, contacts and sensors by name and kind without a hinge FEM.
[[nodiscard]] reduction::Mechanism layout_mechanism(const Study& study);

/// Refuses a [[sensors]] entry that is not a row of `model` (its id beyond the BLM's sensor rows)
/// or whose kind is not the kind of the gripper's sensor with its id (a palm_force is the
/// gripper's contact_force on the palm). The kinds come from the mechanism's layout, which needs
/// no hinge FEM. Throws InputError naming the sensor, its kind and the row's.
void check_sensors(const Study& study, const blm::BlmModel& model);

/// The name of contact i of the thesis gripper ("1 left proximal", …), or of the study's mechanism.
[[nodiscard]] std::string contact_name(const reduction::Mechanism& m, int i);

}  // namespace flexgrip::study
