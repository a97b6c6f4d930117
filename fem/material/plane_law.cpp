#include "fem/material/plane_law.hpp"

#include <cmath>

namespace flexgrip::fem {

Eigen::Matrix3d embed(const Eigen::Matrix2d& F, double stretch_33) {
  Eigen::Matrix3d F3 = Eigen::Matrix3d::Zero();
  F3.topLeftCorner<2, 2>() = F;
  F3(2, 2) = stretch_33;
  return F3;
}

PlaneResponse evaluate_plane(const MaterialLaw& law, PlaneMode mode, const Eigen::Matrix2d& F) {
  double l33 = 1.0;
  MaterialResponse r = law.evaluate(embed(F, l33));
  if (mode == PlaneMode::plane_stress) {
    // P_33(λ) = 0; index of (3,3) in the flattened 3×3 is 8
    for (int it = 0; it < 50 && std::isfinite(r.energy); ++it) {
      const double p33 = r.first_piola(2, 2);
      const double k = r.tangent(8, 8);
      if (std::abs(p33) <= 1e-15 * r.tangent.diagonal().cwiseAbs().maxCoeff() || !(k > 0.0)) break;
      double step = -p33 / k;
      while (l33 + step <= 0.0) step *= 0.5;
      l33 += step;
      r = law.evaluate(embed(F, l33));
    }
  }
  PlaneResponse out;
  out.energy = r.energy;
  out.stretch_33 = l33;
  const int idx[4] = {0, 1, 3, 4};  // (0,0) (0,1) (1,0) (1,1) in the 3×3 flattening
  out.first_piola = r.first_piola.topLeftCorner<2, 2>();
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) out.tangent(a, b) = r.tangent(idx[a], idx[b]);
  if (mode == PlaneMode::plane_stress && r.tangent(8, 8) > 0.0)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) out.tangent(a, b) -= r.tangent(idx[a], 8) * r.tangent(8, idx[b]) / r.tangent(8, 8);
  return out;
}

}  // namespace flexgrip::fem
