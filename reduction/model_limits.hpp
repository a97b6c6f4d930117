#pragma once
/// @file Where a solved state of a mechanism leaves what its pseudo-rigid-body model can describe:
/// a hinge whose support is pulled apart, a guide pushed off its line, a slider travelling
/// further than the mechanism is large, links through their straight (toggle) position. A
/// result computed there is a number, not a gripper's behaviour: callers warn or refuse.

#include "reduction/planar_mechanism.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace flexgrip::reduction {

struct ModelLimit {
  enum class Kind {
    hinge_separation,  ///< a hinge's support deflected beyond `limit` (m) off its centre path
    guide_separation,  ///< a guide's bodies moved apart across its line beyond `limit` (m)
    slider_travel,     ///< the actuated body moved further than `limit` (m), half the mechanism's size
    toggle             ///< two links met at a hinge passed through their straight line (value: the angle, rad)
  };
  Kind kind = Kind::hinge_separation;
  std::string where;  ///< the hinge, guide or body
  double value = 0.0, limit = 0.0;
  std::string message;  ///< one line, lengths in mm and angles in degrees
};

/// The largest support deflection a hinge or guide may show before the model stops meaning
/// anything, m: a TFCH's leaves are about 1 mm thick and its support deflects by micrometres
/// under the thesis's loads, so 1 mm is a hinge torn apart or buckled, not bent.
inline constexpr double largest_support_deflection = 1e-3;

/// Every limit that state `q` of `m` passes, against its reference (q = 0) pose.
[[nodiscard]] std::vector<ModelLimit> model_limits(const Mechanism& m, const Eigen::VectorXd& q);

}  // namespace flexgrip::reduction
