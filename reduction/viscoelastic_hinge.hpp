#pragma once
/// @file A hinge's viscoelastic rotational spring (long-term stiffness plus Prony terms, a
/// generalised Maxwell model) integrated in time with SUNDIALS IDA (adaptive BDF):
///   M = K∞·θ + Σ m_i,   m_i' = −m_i/τ_i + K_i·θ',   K∞ = g∞·K0,  K_i = g_i·K0.
/// Relaxation holds θ (M(t) falls), creep holds M (θ(t) grows): a DAE of index 1.

#include "fem/material/prony.hpp"

#include <vector>

namespace flexgrip::reduction {

struct TimeCurve {
  std::vector<double> times;   ///< s
  std::vector<double> values;  ///< N·m (relaxation) or rad (creep)
  long steps = 0;              ///< IDA's internal steps
  long residual_evaluations = 0;
};

struct TimeIntegration {
  double relative_tolerance = 1e-8;
  double absolute_tolerance = 1e-12;
};

/// Moment of a hinge of small-angle stiffness k0 (N·m/rad) held at `angle` (rad) from t = 0⁺,
/// at each of `times` (s, increasing, > 0). Throws std::runtime_error when IDA fails.
[[nodiscard]] TimeCurve hinge_relaxation(double k0, const fem::PronySeries& prony, double angle, const std::vector<double>& times,
                                         const TimeIntegration& options = {});

/// Rotation of the hinge under a moment (N·m) held from t = 0⁺.
[[nodiscard]] TimeCurve hinge_creep(double k0, const fem::PronySeries& prony, double moment, const std::vector<double>& times,
                                    const TimeIntegration& options = {});

/// n times log-spaced from t0 to t1 (s), both included.
[[nodiscard]] std::vector<double> log_times(double t0, double t1, int n);

}  // namespace flexgrip::reduction
