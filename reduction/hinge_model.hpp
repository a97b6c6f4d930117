#pragma once
/// @file A flexure hinge reduced to a planar elastic element between two bodies.
///
/// In the hinge's own frame (x across, y along the bisector, as in the FEM profile model) the
/// element stores
///   - the moment over the stroke, M(θ) = K0·θ + m2·θ² + m3·θ³ (least squares on the FEM's
///     free-block curve, K0 from its small-angle condensation);
///   - the path of the crossing point, d0(θ) = a1·θ + a2·θ² + a3·θ³ + a4·θ⁴ (2-vectors, least
///     squares on the FEM's block translations): the centre shift;
///   - the translational (support) stiffness K_t(θ), 2×2, from the FEM's block stiffness with the
///     rotation held: K_t at 0° and the compliance K_t(θ)⁻¹ over the stroke (a polynomial);
///   - dK/dN, the small-angle stiffness's slope in the axial load (N along the bisector, tension
///     > 0), as the FEM measured it.
/// Its energy is U(θ) + ½ eᵀ K_t(θ) e with e = d − d0(θ) and U = ∫M dθ (docs/gripper-model.md): at
/// no force the hinge follows the FEM's own path with the FEM's own moment, and a force F = K_t e
/// adds −F·d0'(θ) − ½FᵀC'(θ)F to the moment. That is the FEM's load dependence, by reciprocity
/// (dK/dN = −2·a2_y, within 1e-4 for the thesis's hinges): no separate dK/dN term.

#include "fem/hinge_analysis.hpp"

#include <Eigen/Core>

#include <array>
#include <cmath>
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
  Eigen::Matrix2d support = Eigen::Matrix2d::Identity() * 1e6;  ///< K_t at θ = 0, N/m
  /// The support's compliance over the stroke, C(θ) = K_t⁻¹ + Σ c_k θ^k (k = 1..4), each c_k
  /// holding (C_xx, C_xy, C_yy) in m/N per rad^k: fitted on the FEM's block stiffness at the
  /// stroke's angles; zero (C constant) for a table model. Beyond `fitted_range` C continues
  /// along its tangent.
  std::array<Eigen::Vector3d, 4> compliance = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d::Zero()};
  double dk_dn = 0.0;            ///< the FEM's dK/dN at θ = 0, N·m/rad per N (reported; the energy's is −2·a2_y)
  double fitted_range = 0.0;     ///< |θ| up to which the FEM curve was fitted, rad (0: table model)
  std::vector<GaugeFit> gauges;  ///< the strain gauges it was characterised with (none for a table model)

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
  /// Whether the support's compliance changes over the stroke.
  [[nodiscard]] bool varying_support() const {
    for (const auto& c : compliance)
      if (!c.isZero()) return true;
    return false;
  }
  /// C(θ) = K_t(θ)⁻¹ as (C_xx, C_xy, C_yy), m/N, in any scalar T (`lift` makes a T of a double;
  /// `value` is θ's value).
  template <class T, class Lift>
  [[nodiscard]] std::array<T, 3> compliance_at(const T& theta, double value, const Lift& lift) const {
    const Eigen::Matrix2d c0 = support.inverse();
    const double base[3] = {c0(0, 0), 0.5 * (c0(0, 1) + c0(1, 0)), c0(1, 1)};
    // beyond the fitted stroke, along the tangent at its end (a compliance that grows stays > 0)
    const double end = value > 0.0 ? fitted_range : -fitted_range;
    const bool beyond = fitted_range > 0.0 && std::abs(value) > fitted_range;
    std::array<T, 3> out;
    for (int j = 0; j < 3; ++j) {
      if (!beyond) {
        T p = lift(compliance[3](j));
        for (int k = 2; k >= 0; --k) p = lift(compliance[static_cast<std::size_t>(k)](j)) + theta * p;
        out[static_cast<std::size_t>(j)] = lift(base[j]) + theta * p;
        continue;
      }
      double at_end = base[j], slope = 0.0;
      for (int k = 0; k < 4; ++k) {
        at_end += compliance[static_cast<std::size_t>(k)](j) * std::pow(end, k + 1);
        slope += (k + 1) * compliance[static_cast<std::size_t>(k)](j) * std::pow(end, k);
      }
      out[static_cast<std::size_t>(j)] = lift(at_end) + (theta - lift(end)) * lift(slope);
    }
    return out;
  }
  /// K_t(θ), N/m.
  [[nodiscard]] Eigen::Matrix2d support_at(double theta) const;
  /// ∫₀^θ M, J.
  [[nodiscard]] double energy(double theta) const { return theta * theta * (0.5 * k0 + theta * (m2 / 3.0 + theta * m3 / 4.0)); }
};

/// Reduces a free-block FEM characterisation (2-D or 3-D). Needs the curve (≥ 3 points) and the
/// support stiffness at 0°; the support at ≥ 4 other angles gives the compliance over the stroke
/// (else it is constant), two axial loads give dK/dN (else 0). Throws
/// std::invalid_argument naming what is missing.
[[nodiscard]] HingeModel hinge_model_from_fem(const fem::HingeResponse& response);

/// The model of the same hinge with every modulus × c (neo-Hookean, ν kept). For a prescribed
/// rotation the displacement field does not change and every force scales with c: M(θ), K_t
/// ×c, the compliance ×1/c, the centre path, dK/dN and the gauges' strain at an angle unchanged,
/// their load slope ×1/c. Throws std::invalid_argument unless c > 0 is finite.
[[nodiscard]] HingeModel scaled(const HingeModel& h, double c);

/// The stroke a hinge model is fitted over by default, ±30° (fem::HingeAnalysisOptions::max_angle).
inline constexpr double default_hinge_stroke = 0.5235987755982988;

/// The FEM analysis a hinge model is fitted from: the curve over ±stroke in steps of at most 5°,
/// axial loads ±1 N, the support stiffness at the stroke's checkpoints (stroke_angles), the
/// hinge read at `gauges`.
[[nodiscard]] fem::HingeAnalysisOptions model_analysis(double stroke = default_hinge_stroke,
                                                       const std::vector<fem::StrainGauge>& gauges = {});

/// The hinge models of a set of hinges from their 2-D plane-stress FEM (neo-Hookean, E, ν) with
/// model_analysis(stroke, gauges); hinges are solved `threads` at a time. Throws NoConvergence
/// naming a hinge whose solve failed.
[[nodiscard]] std::vector<HingeModel> fem_hinge_models(const std::vector<mesh::HingeGeometry>& hinges, double youngs_modulus,
                                                       double poisson_ratio, int threads, const std::vector<fem::StrainGauge>& gauges = {},
                                                       double stroke = default_hinge_stroke);

/// The stroke's checkpoint angles, 0 and ±k·θ_max/n (k = 1..n), rad: where the hinge analysis
/// gives the support stiffness at no extra solve, the angles a hinge model's compliance is fitted on.
[[nodiscard]] std::vector<double> stroke_angles(const fem::HingeAnalysisOptions& o);

/// A linear rotational spring of stiffness k (thesis Table VI) with a given support stiffness
/// and no centre shift or load dependence.
[[nodiscard]] HingeModel hinge_model_from_table(int id, double k, const Eigen::Matrix2d& support);

}  // namespace flexgrip::reduction
