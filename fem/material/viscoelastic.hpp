#pragma once
/// @file Finite-strain viscoelasticity: a Prony series on top of any hyperelastic law, applied
/// to the second Piola–Kirchhoff stress in the reference configuration (so rigid rotations
/// cause no viscous stress; Simo 1987, Holzapfel "Nonlinear Solid Mechanics" §6.10):
///   S(t) = g∞ S0(E(t)) + Σ h_i(t),   h_i' + h_i/τ_i = g_i dS0/dt,   h_i(0) = 0.
/// Over a time step Δt in which S0 varies linearly the convolution is integrated exactly:
///   h_i⁺ = e^{−x_i} h_i + g_i γ_i (S0⁺ − S0),   x_i = Δt/τ_i,  γ_i = (1 − e^{−x_i})/x_i,
/// so during the step S⁺ = c S0(E⁺) + H with c = g∞ + Σ g_i γ_i and a history stress
/// H = Σ (e^{−x_i} h_i − g_i γ_i S0) frozen at the step's start. That stress derives from the
/// incremental potential c·W0(E) + H : E, which the Newton solver minimises like any
/// hyperelastic energy (docs/solver.md). An instantaneous load (Δt = 0) gives c = 1, H = 0.
/// In 2-D the series acts on the plane law's in-plane S0 (plane stress or strain): exact for a
/// series that relaxes shear and bulk response alike (ν constant), which is what it models.

#include "fem/material/prony.hpp"

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace flexgrip::fem {

/// The viscous part of one quadrature point's stress during one time step:
/// S = scale · S0(E) + history.
template <int Dim>
struct ViscousTerm {
  double scale = 1.0;                                                                 ///< c, dimensionless
  Eigen::Matrix<double, Dim, Dim> history = Eigen::Matrix<double, Dim, Dim>::Zero();  ///< H, Pa
};

/// The internal variables h_i of every quadrature point of a body, and their update.
template <int Dim>
class PronyHistory {
 public:
  using Stress = Eigen::Matrix<double, Dim, Dim>;

  /// @param series  validated by the caller (PronySeries::validate)
  /// @param points  quadrature points of the body (HyperelasticBody::point_count)
  PronyHistory(PronySeries series, std::size_t points);

  /// The terms of a step of length dt ≥ 0 (s) from the committed state, one per point.
  [[nodiscard]] std::vector<ViscousTerm<Dim>> step_terms(double dt) const;
  /// Commits a converged step of length dt (s) that ended at the base stresses S0⁺ (Pa, one per
  /// point, HyperelasticBody::base_second_piola).
  void commit(double dt, const std::vector<Stress>& base_stress);

  [[nodiscard]] const PronySeries& series() const { return series_; }

 private:
  PronySeries series_;
  std::vector<Stress> base_;                   // S0 at the committed time, per point
  std::vector<std::vector<Stress>> internal_;  // h_i per term, per point
};

/// γ(x) = (1 − e^{−x})/x, with γ(0) = 1.
[[nodiscard]] double prony_step_factor(double x);

extern template class PronyHistory<2>;
extern template class PronyHistory<3>;

}  // namespace flexgrip::fem
