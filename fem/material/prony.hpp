#pragma once
/// @file Linear viscoelasticity as a Prony series: the relaxation function
///   g(t) = g∞ + Σ g_i exp(−t/τ_i),  g(0) = 1,  g∞ = 1 − Σ g_i > 0,
/// which scales a material's (or a hinge's) instantaneous stiffness over time. PA2200 has no
/// published creep data: the default series is an assumption (docs/creep.md).

#include <string>
#include <vector>

namespace flexgrip::fem {

struct PronySeries {
  std::vector<double> times;    ///< τ_i, s (> 0)
  std::vector<double> weights;  ///< g_i (≥ 0, Σ < 1)

  /// g∞ = 1 − Σ g_i.
  [[nodiscard]] double long_term() const;
  /// g(t), t ≥ 0 in s.
  [[nodiscard]] double relaxation(double t) const;
  /// Throws std::invalid_argument "FIELD.times[i]: ... is not valid; ..." for a negative or zero
  /// time, a negative weight, weights summing to 1 or more, or mismatched lengths.
  void validate(const std::string& field) const;
};

/// flexgrip's assumed series for PA2200: one term per decade from 1 s to 10⁴ s, 32 % relaxed at
/// 10⁵ s. Not measured data (thesis-notes §6).
[[nodiscard]] PronySeries assumed_pa2200_series();

struct PronyFit {
  PronySeries series;
  double instantaneous = 0.0;  ///< E0 = E(0⁺) of the fit, in the data's unit
  double rms_residual = 0.0;   ///< RMS of (fit − data), in the data's unit
  double max_residual = 0.0;
};

/// Fits E(t) = E0·g(t) to a measured relaxation curve (times s > 0, increasing; values > 0,
/// non-increasing up to noise): τ_i log-spaced, `per_decade` per decade over the data's time
/// span, non-negative E∞ and E_i by Lawson–Hanson NNLS. Throws std::invalid_argument naming the
/// row for non-monotone times, non-positive values or fewer than 3 points.
[[nodiscard]] PronyFit fit_relaxation(const std::vector<double>& times, const std::vector<double>& values, int per_decade = 1);

/// Fits a creep compliance J(t) = J0 + Σ J_k (1 − exp(−t/λ_k)) (generalised Kelvin chain,
/// λ_k log-spaced, non-negative J0, J_k by NNLS) to a measured creep curve (times s, values
/// > 0, non-decreasing up to noise; any unit, e.g. strain per stress or rotation per moment),
/// then converts it exactly to the relaxation series (relaxation_from_creep). `instantaneous`
/// is E0 = 1/J0 and the residuals are in the data's unit. Throws std::invalid_argument naming
/// the row for non-monotone times, non-positive values, falling data or fewer than 3 points.
[[nodiscard]] PronyFit fit_creep(const std::vector<double>& times, const std::vector<double>& compliance, int per_decade = 1);

/// The Prony relaxation series equivalent to the creep compliance J0 + Σ J_k (1 − exp(−t/λ_k)):
/// in Laplace form sĒ(s) = 1/(sJ̄(s)); the relaxation times are −1/z_i for the zeros z_i of
/// sJ̄(s), which interlace its poles (Tschoegl, "The Phenomenological Theory of Linear
/// Viscoelastic Behavior", ch. 4). E0 receives 1/J0. @param lambda, Jk  s and the data's unit
[[nodiscard]] PronySeries relaxation_from_creep(double J0, const std::vector<double>& lambda, const std::vector<double>& Jk, double& E0);

}  // namespace flexgrip::fem
