#pragma once
/// @file A flexure hinge reduced to a planar elastic element between two bodies.
///
/// In the hinge's own frame (x across, y along the bisector, as in the FEM profile model) the
/// element stores
///   - the moment over the stroke, M(θ) = K0·θ + m2·θ² + m3·θ³ (least squares on the FEM's
///     free-block curve, K0 from its small-angle condensation);
///   - the path of the crossing point, d0(θ) = a1·θ + a2·θ² + a3·θ³ + a4·θ⁴ (2-vectors, least
///     squares on the FEM's block translations): the centre shift;
///   - the translational (support) stiffness K_t, 2×2, from the FEM's condensed block stiffness
///     at 0° (the rotation relaxed);
///   - the load dependence dK/dN (N along the bisector, tension > 0).
/// Its energy is ½ (d − d0(θ))ᵀ K_t (d − d0(θ)) + ∫M dθ + ½ (dK/dN)·N·θ² with N the axial
/// component of K_t (d − d0): docs/gripper-model.md.

#include "fem/hinge_analysis.hpp"

#include <Eigen/Core>
#include <vector>

namespace flexgrip::reduction {

/// A strain gauge's reading as a function of the hinge's deflection θ and axial load N, fitted to
/// the 2-D FEM: ε = c1 θ + c2 θ² + c3 θ³ + c4 θ⁴ (least squares on the free-block curve)
/// + N·(s0 + s1 θ + s2 θ² + s3 θ³) (least squares on the stroke under the axial loads, the
/// load's strain at each angle less the unloaded one's; s0 alone when only θ = 0 was loaded).
struct GaugeFit {
  fem::StrainGauge where;
  Eigen::Vector4d coefficients = Eigen::Vector4d::Zero();       ///< c1..c4, 1/rad^k
  Eigen::Vector4d load_coefficients = Eigen::Vector4d::Zero();  ///< s0..s3, 1/(N·rad^k)
  /// @param theta  deflection, rad;  @param axial  N along the bisector (tension > 0)
  [[nodiscard]] double strain(double theta, double axial) const {
    return strain(theta, axial, [](double c) { return c; });
  }
  /// The same in any scalar T (the PRBM's automatic differentiation); `lift` makes a T of a double.
  template <class T, class Lift>
  [[nodiscard]] T strain(const T& theta, const T& axial, const Lift& lift) const {
    const auto& c = coefficients;
    const auto& s = load_coefficients;
    return theta * (lift(c(0)) + theta * (lift(c(1)) + theta * (lift(c(2)) + theta * lift(c(3))))) +
           axial * (lift(s(0)) + theta * (lift(s(1)) + theta * (lift(s(2)) + theta * lift(s(3)))));
  }
};

struct HingeModel {
  int id = 0;
  double k0 = 0.0;                                              ///< small-angle stiffness, N·m/rad
  double m2 = 0.0;                                              ///< N·m/rad²
  double m3 = 0.0;                                              ///< N·m/rad³
  Eigen::Vector2d a1 = Eigen::Vector2d::Zero();                 ///< centre path, m/rad
  Eigen::Vector2d a2 = Eigen::Vector2d::Zero();                 ///< m/rad²
  Eigen::Vector2d a3 = Eigen::Vector2d::Zero();                 ///< m/rad³
  Eigen::Vector2d a4 = Eigen::Vector2d::Zero();                 ///< m/rad⁴
  Eigen::Matrix2d support = Eigen::Matrix2d::Identity() * 1e6;  ///< K_t, N/m
  double dk_dn = 0.0;                                           ///< N·m/rad per N
  double fitted_range = 0.0;                                    ///< |θ| up to which the FEM curve was fitted, rad (0: table model)
  std::vector<GaugeFit> gauges;                                 ///< the strain gauges it was characterised with (none for a table model)

  /// The fit of the gauge at `where`, or nullptr.
  [[nodiscard]] const GaugeFit* gauge(const fem::StrainGauge& where) const {
    for (const auto& g : gauges)
      if (g.where == where) return &g;
    return nullptr;
  }

  /// M(θ), N·m.
  [[nodiscard]] double moment(double theta) const { return theta * (k0 + theta * (m2 + theta * m3)); }
  /// d0(θ), m.
  [[nodiscard]] Eigen::Vector2d centre_path(double t) const { return t * (a1 + t * (a2 + t * (a3 + t * a4))); }
  /// ∫₀^θ M, J.
  [[nodiscard]] double energy(double theta) const { return theta * theta * (0.5 * k0 + theta * (m2 / 3.0 + theta * m3 / 4.0)); }
};

/// Reduces a free-block FEM characterisation (2-D or 3-D). Needs the curve (≥ 3 points), the
/// support stiffness at 0° and, for dK/dN, two axial loads; without them dK/dN is 0. Throws
/// std::invalid_argument naming what is missing.
[[nodiscard]] HingeModel hinge_model_from_fem(const fem::HingeResponse& response);

/// The hinge models of a set of hinges from their 2-D plane-stress FEM (neo-Hookean, E, ν):
/// curve over ±20° in 5 steps per side, axial loads ±1 N, support stiffness at 0°, and every
/// hinge read at `gauges`; hinges are solved `threads` at a time. Throws std::runtime_error
/// naming a hinge whose solve failed.
[[nodiscard]] std::vector<HingeModel> fem_hinge_models(const std::vector<mesh::HingeGeometry>& hinges, double youngs_modulus,
                                                       double poisson_ratio, int threads, const std::vector<fem::StrainGauge>& gauges = {});

/// A linear rotational spring of stiffness k (thesis Table VI) with a given support stiffness
/// and no centre shift or load dependence.
[[nodiscard]] HingeModel hinge_model_from_table(int id, double k, const Eigen::Matrix2d& support);

}  // namespace flexgrip::reduction
