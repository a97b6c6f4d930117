#pragma once
/// @file A mechanism written back as the study's [mechanism] table (`flexgrip prbm
/// --print-mechanism`): every body, hinge, guide, contact and sensor by name, points in mm, angles
/// in degrees, at full precision, so that it reads back as the same mechanism.

#include "reduction/planar_mechanism.hpp"
#include "study/study.hpp"

#include <string>

namespace flexgrip::study {

/// The [mechanism] TOML of `m`; a contact with `gripper`'s radius and stiffness leaves them out
/// (it takes them from [gripper]).
[[nodiscard]] std::string mechanism_toml(const reduction::Mechanism& m, const Gripper& gripper);

}  // namespace flexgrip::study
