#pragma once
/// @file Contact-force estimate and its covariance (thesis eqs. 9–10, corrected).

#include "blm/blm_model.hpp"

namespace flexgrip::blm {

/// Estimated contact forces with their covariance.
struct ForceEstimate {
  ForceVector mean;  ///< f̂, n_c, N
  ForceMatrix cov;   ///< P_f, n_c×n_c, N²
};

/// f̂ = f̄ + (J_f + H_f·Δf_a)·Δx̂ + L_f·Δu and P_f = (J_f + H_f·Δf_a) P (J_f + H_f·Δf_a)ᵀ.
/// @param x_hat  estimated parameters, n_x, m
/// @param P      their covariance, n_x×n_x, m²
/// @param u      inputs (f_e,x, f_e,y, f_a, ...), n_u, N
[[nodiscard]] ForceEstimate estimate_forces(const BlmModel& model, const ParamVector& x_hat, const ParamMatrix& P, const InputVector& u);

/// Eigenvalues of a force covariance, sorted descending, N².
[[nodiscard]] ForceVector sorted_eigenvalues(const ForceMatrix& cov);

}  // namespace flexgrip::blm
