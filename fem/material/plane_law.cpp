#include "fem/material/plane_law.hpp"

#include <cmath>

namespace flexgrip::fem {

Eigen::Matrix3d embed(const Eigen::Matrix2d& F, double stretch_33) {
  Eigen::Matrix3d F3 = Eigen::Matrix3d::Zero();
  F3.topLeftCorner<2, 2>() = F;
  F3(2, 2) = stretch_33;
  return F3;
}

double MaterialLaw::plane_stress_stretch(const Eigen::Matrix2d& F) const {
  double l33 = 1.0;
  for (int it = 0; it < 50; ++it) {
    const MaterialResponse r = evaluate(embed(F, l33));
    if (!std::isfinite(r.energy)) break;
    const double p33 = r.first_piola(2, 2);
    const double k = r.tangent(8, 8);  // (3,3) in the flattened 3×3
    if (std::abs(p33) <= 1e-15 * r.tangent.diagonal().cwiseAbs().maxCoeff() || !(k > 0.0)) break;
    double step = -p33 / k;
    while (l33 + step <= 0.0) step *= 0.5;
    l33 += step;
  }
  return l33;
}

namespace {

/// The in-plane part of a 3-D response at F_33 = stretch, condensed when plane stress.
PlaneResponse plane_part(const MaterialResponse& r, double stretch, bool condense, Order order) {
  PlaneResponse out;
  out.energy = r.energy;
  out.stretch_33 = stretch;
  if (order == Order::energy) return out;
  out.first_piola = r.first_piola.topLeftCorner<2, 2>();
  if (order == Order::stress) return out;
  const int idx[4] = {0, 1, 3, 4};  // (0,0) (0,1) (1,0) (1,1) in the 3×3 flattening
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) out.tangent(a, b) = r.tangent(idx[a], idx[b]);
  if (condense && r.tangent(8, 8) > 0.0)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) out.tangent(a, b) -= r.tangent(idx[a], 8) * r.tangent(8, idx[b]) / r.tangent(8, 8);
  return out;
}

}  // namespace

PlaneResponse MaterialLaw::plane_stress(const Eigen::Matrix2d& F, Order order) const {
  const double l33 = plane_stress_stretch(F);
  return plane_part(evaluate(embed(F, l33), order), l33, true, order);
}

PlaneResponse evaluate_plane(const MaterialLaw& law, PlaneMode mode, const Eigen::Matrix2d& F, Order order) {
  if (mode == PlaneMode::plane_stress) return law.plane_stress(F, order);
  return plane_part(law.evaluate(embed(F, 1.0), order), 1.0, false, order);
}

}  // namespace flexgrip::fem
