#pragma once
/// @file Compressible neo-Hookean material, Bonet & Wood (2008) eq. 6.28.

#include "fem/material/material_response.hpp"

#include <array>

namespace flexgrip::fem {

/// The plane-stress stretch as a Taylor series in d = J₂ − 1: its coefficients a_1 … a_8 and the
/// |d| up to which the series alone is exact to round-off.
struct PlaneStressSeries {
  static constexpr int order = 8;
  std::array<double, order> a{};
  double exact_within = 0.0;
};

/// W = μ/2 (tr FᵀF − 3) − μ ln J + λ/2 (ln J)²,  P = μ (F − F⁻ᵀ) + λ ln J F⁻ᵀ.
/// Reduces to linear elasticity with (λ, μ) at small strain.
class NeoHookean final : public MaterialLaw {
 public:
  explicit NeoHookean(Lame lame);
  /// Response at F (det F > 0). For det F ≤ 0 the energy is +∞ and P, A are zero, so that a
  /// line search on the energy rejects the step.
  [[nodiscard]] MaterialResponse evaluate(const Eigen::Matrix3d& F, Order order = Order::tangent) const override;
  /// Scalar Newton on μ(λ² − 1) + λ_L ln(J₂ λ) = 0 for the out-of-plane stretch λ.
  [[nodiscard]] double plane_stress_stretch(const Eigen::Matrix2d& F) const override;
  /// Plane stress in closed form on the 2×2 blocks (F⁻¹ is block diagonal with F₃₃⁻¹ = 1/λ):
  /// A_iJ,33 = λ_L F⁻¹_Ji / λ and A_33,33 = μ + (μ − λ_L ln J + λ_L)/λ², so that the condensed
  /// tangent never forms the 9×9 one. Equal to MaterialLaw::plane_stress to round-off.
  [[nodiscard]] PlaneResponse plane_stress(const Eigen::Matrix2d& F, Order order = Order::tangent) const override;

 private:
  Lame lame_;
  PlaneStressSeries series_;
};

}  // namespace flexgrip::fem
