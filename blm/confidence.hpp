#pragma once
/// @file z-scores of the chance constraints (thesis eqs. 11–12).

namespace flexgrip::blm {

/// How a confidence level is read.
enum class ConfidenceMode {
  per_constraint,  ///< each constraint holds with the level (one-sided)
  joint            ///< all constraints hold together with at least the level (Bonferroni)
};

/// One-sided z-score: Φ⁻¹(level) per constraint, or Φ⁻¹(1 − (1 − level)/n) jointly.
/// @param level          confidence in (0, 1), e.g. 0.95
/// @param n_constraints  number of constraints sharing the joint level (≥ 1)
/// Throws InputError for a level outside (0, 1) or n < 1.
[[nodiscard]] double z_score(double level, ConfidenceMode mode, int n_constraints);

/// Standard normal CDF Φ(z).
[[nodiscard]] double normal_cdf(double z);

}  // namespace flexgrip::blm
