#pragma once
/// @file What a hyperelastic material law returns at one deformation gradient.

#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace flexgrip::fem {

/// Strain energy density, first Piola–Kirchhoff stress and material tangent at F (3-D).
/// Index convention of the tangent: A(3·i + J, 3·k + L) = ∂P_iJ/∂F_kL, i.e. F and P flattened
/// row-major (row = spatial index, column = material index).
struct MaterialResponse {
  double energy = 0.0;                  ///< W, J/m³ (per reference volume)
  Eigen::Matrix3d first_piola;          ///< P, Pa
  Eigen::Matrix<double, 9, 9> tangent;  ///< ∂P/∂F, Pa
};

/// How much of the response to compute: each level includes the ones before it.
enum class Order { energy, stress, tangent };

/// Energy, in-plane first Piola stress and tangent at a 2×2 deformation gradient.
/// Tangent index: A(2·i + J, 2·k + L) = ∂P_iJ/∂F_kL.
struct PlaneResponse {
  double energy = 0.0;          ///< J/m³
  Eigen::Matrix2d first_piola;  ///< Pa
  Eigen::Matrix4d tangent;      ///< Pa
  double stretch_33 = 1.0;      ///< out-of-plane stretch F_33
};

/// A hyperelastic law W(F). Implementations: NeoHookean (default), StVenantKirchhoff.
class MaterialLaw {
 public:
  virtual ~MaterialLaw() = default;
  /// Response at the 3×3 deformation gradient F, up to `order` (fields beyond it are unset).
  [[nodiscard]] virtual MaterialResponse evaluate(const Eigen::Matrix3d& F, Order order = Order::tangent) const = 0;
  /// Out-of-plane stretch F_33 for which P_33 = 0, given the in-plane gradient (plane stress).
  /// The default solves it by Newton on evaluate(); laws may give a faster closed form.
  [[nodiscard]] virtual double plane_stress_stretch(const Eigen::Matrix2d& F) const;
  /// The plane-stress response at the in-plane gradient F: F_33 from plane_stress_stretch, the
  /// tangent condensed statically (fem/material/plane_law.hpp). The default goes through
  /// evaluate(); laws may give a closed form that skips the 9×9 tangent.
  [[nodiscard]] virtual PlaneResponse plane_stress(const Eigen::Matrix2d& F, Order order = Order::tangent) const;
};

/// Lamé parameters from E and ν.
struct Lame {
  double lambda;  ///< Pa
  double mu;      ///< Pa (shear modulus)
};

/// λ = Eν/((1+ν)(1−2ν)), μ = E/(2(1+ν)). Throws std::invalid_argument for E ≤ 0 or ν outside
/// (−1, 0.5), naming material.youngs_modulus / material.poisson_ratio.
[[nodiscard]] Lame lame_parameters(double youngs_modulus, double poisson_ratio);

}  // namespace flexgrip::fem
