#include "fem/material/neo_hookean.hpp"
#include "errors/errors.hpp"

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <limits>

namespace flexgrip::fem {

Lame lame_parameters(double E, double nu) {
  char buf[64];
  if (!(E > 0.0) || !std::isfinite(E)) {
    std::snprintf(buf, sizeof buf, "%g Pa", E);
    throw flexgrip::InputError(std::string("material.youngs_modulus: ") + buf + " is not valid; must be > 0");
  }
  if (!(nu > -1.0 && nu < 0.5)) {
    std::snprintf(buf, sizeof buf, "%g", nu);
    throw flexgrip::InputError(std::string("material.poisson_ratio: ") + buf + " is not valid; expected a value in (-1, 0.5)");
  }
  return {E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), E / (2.0 * (1.0 + nu))};
}

MaterialResponse NeoHookean::evaluate(const Eigen::Matrix3d& F, Order order) const {
  MaterialResponse r;
  // With H = F − I, I₁ − 3 = 2 tr H + |H|² and J − 1 = I₁(H) + I₂(H) + I₃(H): computed this way the
  // energy of a small strain ε keeps its relative accuracy (|F|² − 3 loses ~1/ε² digits).
  const Eigen::Matrix3d H = F - Eigen::Matrix3d::Identity();
  const double trH = H.trace();
  const double Jm1 = trH + 0.5 * (trH * trH - (H * H).trace()) + H.determinant();
  const double J = 1.0 + Jm1;
  if (!(J > 0.0)) {
    r.energy = std::numeric_limits<double>::infinity();
    r.first_piola.setZero();
    r.tangent.setZero();
    return r;
  }
  const double mu = lame_.mu, lambda = lame_.lambda;
  const double lnJ = std::log1p(Jm1);
  const Eigen::Matrix3d Finv = order == Order::energy ? Eigen::Matrix3d::Zero() : Eigen::Matrix3d(F.inverse());
  const Eigen::Matrix3d FinvT = Finv.transpose();
  r.energy = mu * (trH - lnJ) + 0.5 * mu * H.squaredNorm() + 0.5 * lambda * lnJ * lnJ;
  if (order == Order::energy) return r;
  r.first_piola = mu * (F - FinvT) + lambda * lnJ * FinvT;
  if (order == Order::stress) return r;
  // ∂P_iJ/∂F_kL = μ δ_ik δ_JL + (μ − λ ln J) F⁻¹_Li F⁻¹_Jk + λ F⁻¹_Ji F⁻¹_Lk
  const double c = mu - lambda * lnJ;
  for (int i = 0; i < 3; ++i)
    for (int Jx = 0; Jx < 3; ++Jx)
      for (int k = 0; k < 3; ++k)
        for (int L = 0; L < 3; ++L)
          r.tangent(3 * i + Jx, 3 * k + L) =
              (i == k && Jx == L ? mu : 0.0) + c * Finv(L, i) * Finv(Jx, k) + lambda * Finv(Jx, i) * Finv(L, k);
  return r;
}

double NeoHookean::plane_stress_stretch(const Eigen::Matrix2d& F) const {
  const double J2 = F.determinant();
  if (!(J2 > 0.0)) return 1.0;
  const double mu = lame_.mu, lambda = lame_.lambda;
  double l = 1.0;
  for (int it = 0; it < 30; ++it) {
    const double r = mu * (l * l - 1.0) + lambda * std::log(J2 * l);
    const double dr = 2.0 * mu * l + lambda / l;
    double step = -r / dr;
    while (l + step <= 0.0) step *= 0.5;
    l += step;
    if (std::abs(step) <= 1e-15 * l) break;
  }
  return l;
}

}  // namespace flexgrip::fem
