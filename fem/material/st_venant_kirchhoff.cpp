#include "fem/material/st_venant_kirchhoff.hpp"

namespace flexgrip::fem {

MaterialResponse StVenantKirchhoff::evaluate(const Eigen::Matrix3d& F, Order order) const {
  MaterialResponse r;
  const double mu = lame_.mu, lambda = lame_.lambda;
  const Eigen::Matrix3d H = F - Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d E = 0.5 * (H + H.transpose() + H.transpose() * H);  // no cancellation at small strain
  const double trE = E.trace();
  const Eigen::Matrix3d S = lambda * trE * Eigen::Matrix3d::Identity() + 2.0 * mu * E;
  r.energy = 0.5 * lambda * trE * trE + mu * (E.array() * E.array()).sum();
  if (order == Order::energy) return r;
  r.first_piola = F * S;
  if (order == Order::stress) return r;
  // ∂P_iJ/∂F_kL = δ_ik S_JL + F_iI C_IJLN F_kN = δ_ik S_JL + λ F_iJ F_kL + μ (F_iL F_kJ + (F Fᵀ)_ik δ_JL)
  for (int i = 0; i < 3; ++i)
    for (int Jx = 0; Jx < 3; ++Jx)
      for (int k = 0; k < 3; ++k)
        for (int L = 0; L < 3; ++L)
          r.tangent(3 * i + Jx, 3 * k + L) = (i == k ? S(Jx, L) : 0.0) + lambda * F(i, Jx) * F(k, L) +
                                             mu * (F(i, L) * F(k, Jx) + (Jx == L ? F.row(i).dot(F.row(k)) : 0.0));
  return r;
}

}  // namespace flexgrip::fem
