#pragma once
/// @file St Venant–Kirchhoff material, Bonet & Wood (2008) eq. 6.17.

#include "fem/material/material_response.hpp"

namespace flexgrip::fem {

/// E = ½(FᵀF − I), W = λ/2 (tr E)² + μ E:E, S = λ tr E I + 2μE, P = F S.
class StVenantKirchhoff final : public MaterialLaw {
 public:
  explicit StVenantKirchhoff(Lame lame) : lame_(lame) {}
  [[nodiscard]] MaterialResponse evaluate(const Eigen::Matrix3d& F, Order order = Order::tangent) const override;

 private:
  Lame lame_;
};

}  // namespace flexgrip::fem
