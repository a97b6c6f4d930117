#pragma once
/// @file A hinge's viscoelastic rotational spring (long-term stiffness plus Prony terms, a
/// generalised Maxwell model) integrated in time with SUNDIALS IDA (adaptive BDF):
///   M = K∞·θ + Σ m_i,   m_i' = −m_i/τ_i + K_i·θ',   K∞ = g∞·K0,  K_i = g_i·K0.
/// Relaxation holds θ (M(t) falls), creep holds M (θ(t) grows): a DAE of index 1.

#include "fem/hinge_viscoelastic.hpp"
#include "fem/material/prony.hpp"
#include "mesh/hinge_geometry.hpp"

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

/// A hinge's viscoelastic rotational spring, fitted to the FEM relaxation of the hinge held at
/// a small angle: K(t) = k0·g(t) with its own Prony series (long-term stiffness k0·g∞ plus
/// terms k0·g_i), ready for hinge_relaxation / hinge_creep and the gripper's hold.
struct ViscoelasticSpring {
  int id = 0;
  double k0 = 0.0;                    ///< fitted K(0⁺), N·m/rad
  fem::PronySeries series;            ///< fitted
  double fem_instantaneous = 0.0;     ///< the FEM's M(0⁺)/θ, N·m/rad
  double rms_residual = 0.0;          ///< of the fit against the FEM curve, N·m/rad
  std::vector<double> fem_times;      ///< s
  std::vector<double> fem_stiffness;  ///< M(t)/θ from the FEM, N·m/rad
  int time_steps = 0;                 ///< the FEM's
};

struct ViscoelasticSpringOptions {
  fem::ViscoelasticHingeOptions fem;  ///< model and time steps of the FEM relaxation
  double angle = 1e-3;                ///< held rotation, rad (small: the linear regime)
  double first_time = 0.1;            ///< s
  double last_time = 1e5;             ///< s
  int points_per_decade = 4;          ///< of the FEM curve
  int terms_per_decade = 1;           ///< of the fit (fem::fit_relaxation)
};

/// The 2-D FEM relaxation of each hinge with `law` relaxing by `material` (Pa-level series),
/// each fitted by NNLS to a spring. Throws std::runtime_error naming the hinge when its FEM
/// relaxation stops short.
[[nodiscard]] std::vector<ViscoelasticSpring> fem_viscoelastic_springs(const std::vector<mesh::HingeGeometry>& hinges,
                                                                       std::shared_ptr<const fem::MaterialLaw> law,
                                                                       const fem::PronySeries& material,
                                                                       const ViscoelasticSpringOptions& options = {});

/// n times log-spaced from t0 to t1 (s), both included.
[[nodiscard]] std::vector<double> log_times(double t0, double t1, int n);

}  // namespace flexgrip::reduction
