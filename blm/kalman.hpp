#pragma once
/// @file Kalman measurement update of the object parameters (thesis eqs. 6–8, corrected).

#include "blm/blm_model.hpp"

#include <Eigen/Core>
#include <functional>

namespace flexgrip::blm {

/// A Gaussian belief over the object parameters.
struct Gaussian {
  ParamVector mean;  ///< n_x, m
  ParamMatrix cov;   ///< n_x×n_x, m²
};

/// Prior N(x̄, diag(σ²)).
/// @param mean   n_x, m
/// @param sigma  n_x standard deviations, m (≥ 0; zero for a parameter known exactly)
[[nodiscard]] Gaussian make_prior(const ParamVector& mean, const ParamVector& sigma);

/// Result of one measurement update.
struct Posterior {
  ParamVector mean;      ///< x̂, n_x, m
  ParamMatrix cov;       ///< P, n_x×n_x, m² (Joseph form: symmetric positive semi-definite)
  Eigen::MatrixXd gain;  ///< K, n_x×m
};

/// Linear update x̂ = x₀ + K·r, K = P₀Hᵀ(HP₀Hᵀ + R)⁻¹ with a Cholesky solve of S,
/// P = (I−KH)P₀(I−KH)ᵀ + KRKᵀ (Joseph form; thesis eq. 8 has its factors in the wrong order).
/// @param prior           prior belief
/// @param H               measurement Jacobian, m×n_x (SI per metre)
/// @param noise_variance  m noise variances (> 0), SI²
/// @param innovation      r = z − h(x₀), m readings, SI
/// With m = 0 the posterior is the prior. Throws InputError on shape mismatch, non-positive
/// noise, or a sensor set whose innovation covariance is not positive definite.
[[nodiscard]] Posterior kalman_update(const Gaussian& prior, const Eigen::MatrixXd& H, const Eigen::VectorXd& noise_variance,
                                      const Eigen::VectorXd& innovation);

/// A measurement model z = h(x) with its Jacobian, for the iterated update.
/// @param x  object parameters, n_x, m
/// @param z  out: m readings, SI
/// @param H  out: m×n_x Jacobian
using MeasurementFunction = std::function<void(const ParamVector& x, Eigen::VectorXd& z, Eigen::MatrixXd& H)>;

/// Options of the iterated (Gauss–Newton) update.
struct IteratedOptions {
  int max_iterations = 20;        ///< Gauss–Newton steps
  double step_tolerance = 1e-12;  ///< stop when ‖x_{k+1} − x_k‖ is below this, m
};

enum class IterationStatus { converged, max_iterations };

/// Result of the iterated update: the posterior at the last linearisation point.
struct IteratedPosterior {
  Posterior posterior;
  IterationStatus status = IterationStatus::converged;
  int iterations = 0;
  double last_step = 0.0;  ///< ‖x_k − x_{k−1}‖ of the last iteration, m
};

/// Iterated extended Kalman update (Bell & Cathey 1993): Gauss–Newton on the MAP cost
/// ½‖x − x₀‖²_{P₀⁻¹} + ½‖z − h(x)‖²_{R⁻¹},
/// x_{k+1} = x₀ + K_k (z − h(x_k) − H_k (x₀ − x_k)). For a linear h it stops after the
/// first step with the result of kalman_update.
/// @param readings        measured z, m, SI
/// @param noise_variance  m variances (> 0), SI²
[[nodiscard]] IteratedPosterior iterated_update(const Gaussian& prior, const Eigen::VectorXd& noise_variance,
                                                const Eigen::VectorXd& readings, const MeasurementFunction& h,
                                                const IteratedOptions& options = {});

}  // namespace flexgrip::blm
