#include "blm/kalman.hpp"

#include "blm/input_error.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

namespace flexgrip::blm {

Gaussian make_prior(const ParamVector& mean, const ParamVector& sigma) {
  if (sigma.size() != mean.size())
    throw InputError("object.sigma", std::to_string(sigma.size()) + " values",
                     "expected one per object parameter (" + std::to_string(mean.size()) + ")");
  for (Eigen::Index i = 0; i < sigma.size(); ++i)
    if (!(sigma(i) >= 0.0) || !std::isfinite(sigma(i)))
      throw InputError("object.sigma[" + std::to_string(i) + "]", number(sigma(i)), "a standard deviation must be finite and >= 0");
  Gaussian g;
  g.mean = mean;
  g.cov = sigma.array().square().matrix().asDiagonal();
  return g;
}

Posterior kalman_update(const Gaussian& prior, const Eigen::MatrixXd& H, const Eigen::VectorXd& noise_variance,
                        const Eigen::VectorXd& innovation) {
  const Eigen::Index m = H.rows();
  const Eigen::Index n = prior.mean.size();
  if (prior.cov.rows() != n || prior.cov.cols() != n)
    throw InputError("prior covariance", std::to_string(prior.cov.rows()) + "×" + std::to_string(prior.cov.cols()),
                     "expected " + std::to_string(n) + "×" + std::to_string(n) + " (one row per object parameter)");
  if (H.cols() != n) throw InputError("H", std::to_string(H.cols()) + " columns", "expected " + std::to_string(n));
  if (noise_variance.size() != m || innovation.size() != m)
    throw InputError("sensor readings", std::to_string(innovation.size()) + " values",
                     "expected one reading and one noise value per sensor (" + std::to_string(m) + ")");
  for (Eigen::Index i = 0; i < m; ++i)
    if (!(noise_variance(i) > 0.0) || !std::isfinite(noise_variance(i)))
      throw InputError("sensor noise variance", number(noise_variance(i)),
                       "must be finite and > 0 (a noiseless sensor makes the update singular)");

  Posterior post;
  if (m == 0) {
    post.mean = prior.mean;
    post.cov = prior.cov;
    post.gain = Eigen::MatrixXd::Zero(n, 0);
    return post;
  }
  const Eigen::MatrixXd PHt = prior.cov * H.transpose();  // 12×m
  Eigen::MatrixXd S = H * PHt;
  S.diagonal() += noise_variance;
  const Eigen::LLT<Eigen::MatrixXd> chol(S);
  if (chol.info() != Eigen::Success)
    throw InputError("sensors", "this sensor set", "its innovation covariance H P Hᵀ + R is not positive definite");
  // K = P Hᵀ S⁻¹  ⇔  S Kᵀ = H P
  post.gain = chol.solve(PHt.transpose()).transpose();
  post.mean = prior.mean + post.gain * innovation;
  const ParamMatrix A = ParamMatrix::Identity(n, n) - post.gain * H;
  post.cov = A * prior.cov * A.transpose() + post.gain * noise_variance.asDiagonal() * post.gain.transpose();
  post.cov = 0.5 * (post.cov + post.cov.transpose()).eval();
  return post;
}

IteratedPosterior iterated_update(const Gaussian& prior, const Eigen::VectorXd& noise_variance, const Eigen::VectorXd& readings,
                                  const MeasurementFunction& h, const IteratedOptions& options) {
  if (options.max_iterations < 1) throw InputError("max_iterations", std::to_string(options.max_iterations), "must be >= 1");
  IteratedPosterior out;
  ParamVector x = prior.mean;
  Eigen::VectorXd z;
  Eigen::MatrixXd H;
  out.status = IterationStatus::max_iterations;
  for (int k = 1; k <= options.max_iterations; ++k) {
    h(x, z, H);
    if (z.size() != readings.size())
      throw InputError("measurement function", std::to_string(z.size()) + " outputs", "expected " + std::to_string(readings.size()));
    const Eigen::VectorXd r = readings - z - H * (prior.mean - x);
    out.posterior = kalman_update(prior, H, noise_variance, r);
    out.last_step = (out.posterior.mean - x).norm();
    x = out.posterior.mean;
    out.iterations = k;
    if (out.last_step <= options.step_tolerance) {
      out.status = IterationStatus::converged;
      break;
    }
    // A linear h reaches the fixed point in one step: the second evaluation confirms it.
  }
  return out;
}

}  // namespace flexgrip::blm
