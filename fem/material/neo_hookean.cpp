#include "fem/material/neo_hookean.hpp"

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <limits>

namespace flexgrip::fem {

Lame lame_parameters(double E, double nu) {
  char buf[64];
  if (!(E > 0.0) || !std::isfinite(E)) {
    std::snprintf(buf, sizeof buf, "%g Pa", E);
    throw std::invalid_argument(std::string("material.youngs_modulus: ") + buf + " is not valid; must be > 0");
  }
  if (!(nu > -1.0 && nu < 0.5)) {
    std::snprintf(buf, sizeof buf, "%g", nu);
    throw std::invalid_argument(std::string("material.poisson_ratio: ") + buf +
                                " is not valid; expected a value in (-1, 0.5)");
  }
  return {E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), E / (2.0 * (1.0 + nu))};
}

MaterialResponse NeoHookean::evaluate(const Eigen::Matrix3d& F) const {
  MaterialResponse r;
  const double J = F.determinant();
  if (!(J > 0.0)) {
    r.energy = std::numeric_limits<double>::infinity();
    r.first_piola.setZero();
    r.tangent.setZero();
    return r;
  }
  const double mu = lame_.mu, lambda = lame_.lambda;
  const double lnJ = std::log(J);
  const Eigen::Matrix3d Finv = F.inverse();
  const Eigen::Matrix3d FinvT = Finv.transpose();
  r.energy = 0.5 * mu * ((F.transpose() * F).trace() - 3.0) - mu * lnJ + 0.5 * lambda * lnJ * lnJ;
  r.first_piola = mu * (F - FinvT) + lambda * lnJ * FinvT;
  // ∂P_iJ/∂F_kL = μ δ_ik δ_JL + (μ − λ ln J) F⁻¹_Li F⁻¹_Jk + λ F⁻¹_Ji F⁻¹_Lk
  const double c = mu - lambda * lnJ;
  for (int i = 0; i < 3; ++i)
    for (int Jx = 0; Jx < 3; ++Jx)
      for (int k = 0; k < 3; ++k)
        for (int L = 0; L < 3; ++L)
          r.tangent(3 * i + Jx, 3 * k + L) = (i == k && Jx == L ? mu : 0.0) + c * Finv(L, i) * Finv(Jx, k) +
                                              lambda * Finv(Jx, i) * Finv(L, k);
  return r;
}

}  // namespace flexgrip::fem
