#pragma once
/// @file The thesis's published BLM matrices (Appendix C), corrected as thesis-notes §1–2
/// describe.

#include "blm/blm_model.hpp"

namespace flexgrip::blm {

/// Appendix C of the thesis in flexgrip's conventions: every printed matrix transposed
/// (J_f, H_f 5×12; L_f 5×3; J_s → J_z 10×12), x̄ converted from mm to m, the vertical
/// pull-out entry of L_f negated (f_e,y lowers the palm force under Δu = u − ū) and the
/// horizontal column made antisymmetric (0.41, 0.25, −0.41, −0.25, 0).
/// Sensor rows: 1 slider position [m], 2–3 link forces [N], 4–7 hinge angles [rad],
/// 8–9 link forces [N], 10 palm force [N].
[[nodiscard]] BlmModel thesis_dataset();

/// The thesis's two test objects (Appendix C), m.
[[nodiscard]] ParamVector thesis_variation_1();
[[nodiscard]] ParamVector thesis_variation_2();

}  // namespace flexgrip::blm

#include "blm/sensor_selection.hpp"

namespace flexgrip::blm {

/// The ten sensor candidates of thesis Fig. 2 with the noise that reproduces its uncertainty
/// tables (thesis-notes §1): slider σ = 0.01 m; encoders σ = 0.01 rad; link and palm force
/// sensors variance 1e-3 N².
[[nodiscard]] std::vector<SensorCandidate> thesis_sensor_candidates();

/// The thesis's contacts in its order: left proximal, left distal, right proximal, right distal, palm.
[[nodiscard]] std::vector<std::string> thesis_contact_names();

/// Prior standard deviation of every object parameter, 1 mm (thesis §II-C).
inline constexpr double thesis_parameter_sigma = 1e-3;

}  // namespace flexgrip::blm
