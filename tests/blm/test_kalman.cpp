#include "blm/force_estimate.hpp"
#include "blm/kalman.hpp"
#include "blm/sensor_selection.hpp"
#include "blm/thesis_dataset.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <stdexcept>
#include <string>

namespace fb = flexgrip::blm;

namespace {

fb::Gaussian thesis_prior() {
  return fb::make_prior(fb::thesis_dataset().x_bar, fb::ParamVector::Constant(12, fb::thesis_parameter_sigma));
}

fb::Posterior posterior_for(const std::vector<int>& ids) {
  const auto model = fb::thesis_dataset();
  const auto s = fb::make_sensor_model(model, fb::thesis_sensor_candidates(), ids);
  return fb::estimate_parameters(thesis_prior(), s, Eigen::VectorXd());
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

}  // namespace

TEST(Kalman, ScalarDirectMeasurementMatchesClosedForm) {
  fb::Gaussian prior{fb::ParamVector::Zero(12), fb::ParamMatrix::Identity(12, 12) * 4.0};
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(1, 12);
  H(0, 3) = 1.0;
  Eigen::VectorXd r(1), z(1);
  r << 1.0;
  z << 2.0;
  const auto post = fb::kalman_update(prior, H, r, z);
  EXPECT_NEAR(post.cov(3, 3), 4.0 * 1.0 / (4.0 + 1.0), 1e-14);
  EXPECT_NEAR(post.mean(3), 4.0 / 5.0 * 2.0, 1e-14);
  EXPECT_NEAR(post.cov(0, 0), 4.0, 1e-14);  // unobserved parameter keeps its prior
}

TEST(Kalman, JosephFormEqualsInformationForm) {
  // P⁻¹ = P₀⁻¹ + Hᵀ R⁻¹ H for the optimal gain
  const auto model = fb::thesis_dataset();
  const auto s = fb::make_sensor_model(model, fb::thesis_sensor_candidates(), {2, 5, 8, 10});
  const auto prior = thesis_prior();
  const auto post = fb::estimate_parameters(prior, s, Eigen::VectorXd());
  const fb::ParamMatrix info = prior.cov.inverse() + s.H.transpose() * s.noise_variance.cwiseInverse().asDiagonal() * s.H;
  const fb::ParamMatrix expected = info.inverse();
  EXPECT_LT((post.cov - expected).norm(), 1e-9 * expected.norm());
}

TEST(Kalman, PosteriorIsSymmetricPositiveDefinite) {
  for (const auto& ids : std::vector<std::vector<int>>{{}, {1}, {2, 8, 10}, {4, 5, 6, 7}}) {
    const auto post = posterior_for(ids);
    EXPECT_EQ((post.cov - post.cov.transpose()).norm(), 0.0);
    const Eigen::SelfAdjointEigenSolver<fb::ParamMatrix> eig(post.cov);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  }
}

TEST(Kalman, AddingASensorNeverIncreasesAnyEigenvalue) {
  // Loewner order: P(S) − P(S ∪ {s}) is positive semi-definite, and so is its image in P_f.
  const auto model = fb::thesis_dataset();
  const std::vector<std::vector<int>> bases{{}, {10}, {2, 8}, {4, 7}, {1, 3, 9}};
  for (const auto& base : bases) {
    const auto p0 = posterior_for(base);
    for (int s = 1; s <= 10; ++s) {
      if (std::find(base.begin(), base.end(), s) != base.end()) continue;
      auto more = base;
      more.push_back(s);
      const auto p1 = posterior_for(more);
      const Eigen::SelfAdjointEigenSolver<fb::ParamMatrix> diff(p0.cov - p1.cov);
      EXPECT_GT(diff.eigenvalues().minCoeff(), -1e-18) << "adding " << s;
      const auto l0 = fb::sorted_eigenvalues(fb::estimate_forces(model, p0.mean, p0.cov, model.u_bar).cov);
      const auto l1 = fb::sorted_eigenvalues(fb::estimate_forces(model, p1.mean, p1.cov, model.u_bar).cov);
      for (int k = 0; k < 5; ++k) EXPECT_LE(l1(k), l0(k) * (1 + 1e-12) + 1e-15) << "adding " << s;
    }
  }
}

TEST(Kalman, OppositeJacobianRowsGiveIdenticalPosteriors) {
  // thesis sensors 4 and 6 have exactly opposite J_s columns (thesis-notes §3)
  const auto p4 = posterior_for({4});
  const auto p6 = posterior_for({6});
  EXPECT_LT((p4.cov - p6.cov).norm(), 1e-15);
}

TEST(Kalman, ReadingsMoveTheEstimateAlongTheGain) {
  const auto model = fb::thesis_dataset();
  const auto s = fb::make_sensor_model(model, fb::thesis_sensor_candidates(), {2, 8, 10});
  Eigen::VectorXd z = s.nominal;
  z(2) += 0.1;  // palm reads 0.1 N more
  const auto post = fb::estimate_parameters(thesis_prior(), s, z);
  const auto nominal = fb::estimate_parameters(thesis_prior(), s, Eigen::VectorXd());
  EXPECT_LT(((post.mean - nominal.mean) - post.gain.col(2) * 0.1).norm(), 1e-15);
}

TEST(Kalman, IteratedUpdateOfALinearModelIsTheLinearUpdate) {
  const auto model = fb::thesis_dataset();
  const auto s = fb::make_sensor_model(model, fb::thesis_sensor_candidates(), {2, 8, 10});
  Eigen::VectorXd z = s.nominal + Eigen::Vector3d(0.05, -0.02, 0.1);
  const auto lin = fb::estimate_parameters(thesis_prior(), s, z);
  auto h = [&](const fb::ParamVector& x, Eigen::VectorXd& out, Eigen::MatrixXd& H) {
    out = s.nominal + s.H * (x - model.x_bar);
    H = s.H;
  };
  const auto it = fb::iterated_update(thesis_prior(), s.noise_variance, z, h);
  EXPECT_EQ(it.status, fb::IterationStatus::converged);
  EXPECT_LE(it.iterations, 2);
  EXPECT_LT((it.posterior.mean - lin.mean).norm(), 1e-15);
  EXPECT_LT((it.posterior.cov - lin.cov).norm(), 1e-20);
}

TEST(Kalman, IteratedUpdateReachesTheMapStationaryPoint) {
  // h(x) = A x + 0.5 c (b·x)²: at the Gauss–Newton fixed point the MAP gradient vanishes,
  // P₀⁻¹(x − x₀) − Hᵀ R⁻¹ (z − h(x)) = 0, with H the Jacobian at x.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3, 12);
  A(0, 0) = 1.0;
  A(1, 1) = 2.0;
  A(2, 0) = 0.5;
  A(2, 2) = 1.0;
  fb::ParamVector b = fb::ParamVector::Zero(12);
  b(0) = 1.0;
  b(1) = -1.0;
  const Eigen::Vector3d c(0.3, 0.0, -0.2);
  auto h = [&](const fb::ParamVector& x, Eigen::VectorXd& out, Eigen::MatrixXd& H) {
    const double s = b.dot(x);
    out = A * x + 0.5 * c * s * s;
    H = A + c * (s * b.transpose());
  };
  fb::Gaussian prior{fb::ParamVector::Zero(12), fb::ParamMatrix::Identity(12, 12) * 0.25};
  Eigen::VectorXd r = Eigen::Vector3d(1e-2, 1e-2, 1e-2);
  Eigen::VectorXd z = Eigen::Vector3d(0.4, -0.3, 0.2);
  const auto it = fb::iterated_update(prior, r, z, h);
  ASSERT_EQ(it.status, fb::IterationStatus::converged);
  EXPECT_GT(it.iterations, 2);  // really nonlinear
  Eigen::VectorXd hz;
  Eigen::MatrixXd H;
  h(it.posterior.mean, hz, H);
  const fb::ParamVector grad =
      prior.cov.inverse() * (it.posterior.mean - prior.mean) - H.transpose() * r.cwiseInverse().asDiagonal() * (z - hz);
  EXPECT_LT(grad.norm(), 1e-10);
}

TEST(Kalman, IteratedUpdateReportsWhenItStopsShort) {
  auto h = [](const fb::ParamVector& x, Eigen::VectorXd& out, Eigen::MatrixXd& H) {
    out = Eigen::VectorXd::Constant(1, std::sin(10.0 * x(0)));
    H = Eigen::MatrixXd::Zero(1, 12);
    H(0, 0) = 10.0 * std::cos(10.0 * x(0));
  };
  fb::Gaussian prior{fb::ParamVector::Zero(12), fb::ParamMatrix::Identity(12, 12)};
  const auto it =
      fb::iterated_update(prior, Eigen::VectorXd::Constant(1, 1e-6), Eigen::VectorXd::Constant(1, 0.9), h, {.max_iterations = 2});
  EXPECT_EQ(it.status, fb::IterationStatus::max_iterations);
  EXPECT_EQ(it.iterations, 2);
  EXPECT_GT(it.last_step, 0.0);
}

TEST(Kalman, BadInputIsRejectedNamingTheField) {
  const auto model = fb::thesis_dataset();
  auto cands = fb::thesis_sensor_candidates();
  EXPECT_EQ(message_of([&] {
              (void)fb::make_sensor_model(model, cands, {2, 2});
            }),
            "sensors: 2 is not valid; each sensor id may appear only once");
  EXPECT_EQ(message_of([&] { (void)fb::make_sensor_model(model, cands, {11}); }),
            "sensors: 11 is not valid; known sensor ids are 1,2,3,4,5,6,7,8,9,10");
  cands[1].sigma = 0.0;
  EXPECT_EQ(message_of([&] { (void)fb::make_sensor_model(model, cands, {2}); }),
            "sensors[2].noise: 0 is not valid; must be finite and > 0");
  cands[1].sigma = -1.0;
  EXPECT_NE(message_of([&] { (void)fb::make_sensor_model(model, cands, {2}); }).find("sensors[2].noise"), std::string::npos);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(1, 12);
  EXPECT_EQ(message_of([&] { (void)fb::kalman_update(thesis_prior(), H, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)); }),
            "sensor noise variance: 0 is not valid; must be finite and > 0 (a noiseless "
            "sensor makes the update singular)");
  EXPECT_NE(
      message_of([&] { (void)fb::make_prior(fb::ParamVector::Zero(12), fb::ParamVector::Constant(12, -1.0)); }).find("object.sigma[0]"),
      std::string::npos);
}
