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

/// A hyperelastic law W(F). Implementations: NeoHookean (default), StVenantKirchhoff.
class MaterialLaw {
 public:
  virtual ~MaterialLaw() = default;
  /// Response at the 3×3 deformation gradient F, up to `order` (fields beyond it are unset).
  [[nodiscard]] virtual MaterialResponse evaluate(const Eigen::Matrix3d& F, Order order = Order::tangent) const = 0;
  /// Out-of-plane stretch F_33 for which P_33 = 0, given the in-plane gradient (plane stress).
  /// The default solves it by Newton on evaluate(); laws may give a faster closed form.
  [[nodiscard]] virtual double plane_stress_stretch(const Eigen::Matrix2d& F) const;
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
