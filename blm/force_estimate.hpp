#pragma once
/// @file Contact-force estimate and its covariance (thesis eqs. 9–10, corrected).

#include "blm/blm_model.hpp"

namespace flexgrip::blm {

/// Estimated contact forces with their covariance.
struct ForceEstimate {
  ForceVector mean;  ///< f̂, 5, N
  ForceMatrix cov;   ///< P_f, 5×5, N²
};

/// f̂ = f̄ + (J_f + H_f·Δf_a)·Δx̂ + L_f·Δu and P_f = (J_f + H_f·Δf_a) P (J_f + H_f·Δf_a)ᵀ.
/// @param x_hat  estimated parameters, 12, m
/// @param P      their covariance, 12×12, m²
/// @param u      inputs (f_e,x, f_e,y, f_a), N
[[nodiscard]] ForceEstimate estimate_forces(const BlmModel& model, const ParamVector& x_hat, const ParamMatrix& P, const InputVector& u);

/// Eigenvalues of a force covariance, sorted descending, N².
[[nodiscard]] ForceVector sorted_eigenvalues(const ForceMatrix& cov);

}  // namespace flexgrip::blm
