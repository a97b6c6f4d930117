// blm/ on models of sizes other than the thesis's 5 × 12 × 3: the estimator, the control law with
// per-contact bounds and any pull-out direction, mirror maps and sensor selection, each against a
// closed form.
#include "blm/blm_model.hpp"
#include "blm/control_law.hpp"
#include "blm/force_estimate.hpp"
#include "blm/kalman.hpp"
#include "blm/sensor_selection.hpp"

#include <gtest/gtest.h>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace fb = flexgrip::blm;

namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

/// Two contacts on an object of two circles (n_x = 6), inputs (f_e,x, f_e,y, f_a, f_a2), three
/// sensors. Contact 1 loses force under a pull along x and y, contact 2 is unloaded by it.
fb::BlmModel two_contact_model() {
  fb::BlmModel m;
  m.name = "two contacts";
  m.x_bar = Eigen::VectorXd::LinSpaced(6, -0.01, 0.01);
  m.u_bar = Eigen::Vector4d(0.0, 0.0, 10.0, 3.0);
  m.f_bar = Eigen::Vector2d(2.0, 2.0);
  m.J_f = Eigen::MatrixXd::Zero(2, 6);
  m.J_f << 100, -50, 20, 0, 10, 5,  //
      -100, 50, 0, 20, 5, 10;
  m.H_f = Eigen::MatrixXd::Zero(2, 6);
  m.L_f = Eigen::MatrixXd::Zero(2, 4);
  m.L_f << -1.0, -1.0, 0.5, 0.2,  //
      0.0, 0.0, 0.5, 0.3;
  m.s_bar = Eigen::Vector3d(0.1, -2.0, 0.3);
  m.J_z = Eigen::MatrixXd::Zero(3, 6);
  m.J_z << 1, 0, 0, 0, 0, 0,  //
      0, 10, 0, 5, 0, 0,      //
      0, 0, 2, 0, 0, 3;
  m.actuator = 2;
  m.contact_names = {"left jaw", "right jaw"};
  return m;
}

/// The two-contact model with six random sensor rows and their candidates ("gauge 1".."gauge 6").
std::pair<fb::BlmModel, std::vector<fb::SensorCandidate>> six_sensor_model() {
  auto m = two_contact_model();
  std::mt19937_64 gen(3);
  std::normal_distribution<double> n01;
  m.s_bar = Eigen::VectorXd::Zero(6);
  m.J_z = Eigen::MatrixXd(6, 6);
  for (Eigen::Index i = 0; i < 36; ++i) m.J_z(i / 6, i % 6) = 10.0 * n01(gen);
  std::vector<fb::SensorCandidate> c;
  for (int i = 1; i <= 6; ++i) c.push_back({i, "hinge_angle", "rad", 0.01, "gauge " + std::to_string(i)});
  return {m, c};
}

}  // namespace

TEST(AnySize, ValidateNamesTheMatrixItsShapeAndTheExpectedShape) {
  auto m = two_contact_model();
  EXPECT_NO_THROW(m.validate());
  m.H_f = Eigen::MatrixXd::Zero(3, 6);
  EXPECT_EQ(message_of([&] { m.validate(); }), "H_f: 3×6 is not valid; expected 2×6 (contacts × parameters)");
  m = two_contact_model();
  m.contact_names = {"a", "a"};
  EXPECT_EQ(message_of([&] { m.validate(); }), "contact_names: \"a\" is not valid; names must be unique");
  m = two_contact_model();
  m.actuator = 4;
  EXPECT_EQ(message_of([&] { m.validate(); }), "actuator: 4 is not valid; expected an actuator input, 2..3");
}

TEST(AnySize, NamesFallBackToTheThesisNumbering) {
  auto m = two_contact_model();
  m.contact_names.clear();
  EXPECT_EQ(m.contact_name(1), "f2");
  EXPECT_EQ(m.param_name(5), "y_2");
  EXPECT_EQ(m.input_name(3), "f_a2");
  EXPECT_EQ(m.sensor_name(2), "z3");
}

TEST(AnySize, KalmanPosteriorEqualsTheInformationForm) {
  const auto m = two_contact_model();
  const Eigen::VectorXd sigma = Eigen::VectorXd::LinSpaced(6, 1e-3, 2e-3);
  const auto prior = fb::make_prior(m.x_bar, sigma);
  const Eigen::Vector3d noise(1e-6, 4e-6, 9e-6);
  const auto post = fb::kalman_update(prior, m.J_z, noise, Eigen::Vector3d(1e-3, -2e-3, 5e-4));
  // P⁻¹ = P₀⁻¹ + Hᵀ R⁻¹ H
  const Eigen::MatrixXd info = prior.cov.inverse() + m.J_z.transpose() * noise.cwiseInverse().asDiagonal() * m.J_z;
  EXPECT_LT((post.cov - info.inverse()).norm(), 1e-12 * info.inverse().norm());
  EXPECT_EQ(post.gain.rows(), 6);
  EXPECT_EQ(post.gain.cols(), 3);
}

TEST(AnySize, ControlLawWithPerContactBoundsMatchesTheHandSolution) {
  // P = 0 and Δx = 0: f1 = 2 + 0.5Δf_a − f_e, f2 = 2 + 0.5Δf_a along x. The crush bound of
  // contact 2 (6 N) caps Δf_a at 8 N; contact 1's minimum force (1 N) then caps f_e at 6 − 1 = 5 N.
  const auto m = two_contact_model();
  fb::ControlOptions o;
  o.z_score = 1.645;
  o.upper_bounds = {10.0, 6.0};
  o.lower_bounds = {1.0, 0.0};
  const auto r = fb::solve_control(m, m.x_bar, Eigen::MatrixXd::Zero(6, 6), fb::Direction::x, o);
  ASSERT_EQ(r.status, fb::ControlStatus::feasible);
  EXPECT_NEAR(r.actuator_force, 18.0, 1e-9);
  EXPECT_NEAR(r.external_force, 5.0, 1e-9);
  ASSERT_EQ(r.active.size(), 2u);
  EXPECT_EQ(fb::to_string(r.active[0]), "f1 lower");
  EXPECT_EQ(fb::to_string(r.active[1]), "f2 upper");
  EXPECT_NEAR(r.forces(0), 1.0, 1e-9);
  EXPECT_NEAR(r.forces(1), 6.0, 1e-9);
}

TEST(AnySize, PullOutAtAnAngleLoadsAlongItsDirection) {
  // at 45° contact 1 loses (cos α + sin α) = √2 N per newton of f_e: f_e = 5/√2
  const auto m = two_contact_model();
  fb::ControlOptions o;
  o.upper_bounds = {10.0, 6.0};
  o.lower_bounds = {1.0, 0.0};
  const Eigen::MatrixXd P = Eigen::MatrixXd::Zero(6, 6);
  const auto r = fb::solve_control(m, m.x_bar, P, std::numbers::pi / 4, o);
  ASSERT_EQ(r.status, fb::ControlStatus::feasible);
  EXPECT_NEAR(r.external_force, 5.0 / std::sqrt(2.0), 1e-9);
  // the named directions are the angles 0 and 90°, bit for bit
  const auto y = fb::solve_control(m, m.x_bar, P, fb::Direction::y, o);
  const auto y_angle = fb::solve_control(m, m.x_bar, P, std::numbers::pi / 2, o);
  EXPECT_EQ(y.external_force, y_angle.external_force);
  EXPECT_EQ(y.actuator_force, y_angle.actuator_force);
  // pushing the object into jaw 1 (α = 180°) loads it: f1 = 2 + 0.5Δf_a + f_e ≤ 10 is best kept
  // at the least actuator force that holds the object at rest (f1 ≥ 1 N: Δf_a = −2 N), f_e = 9 N
  const auto push = fb::solve_control(m, m.x_bar, P, std::numbers::pi, o);
  ASSERT_EQ(push.status, fb::ControlStatus::feasible);
  EXPECT_NEAR(push.external_force, 9.0, 1e-9);
  EXPECT_NEAR(push.actuator_force, 8.0, 1e-9);
}

TEST(AnySize, ControlOptionsOfTheWrongCountAreRefusedByName) {
  const auto m = two_contact_model();
  fb::ControlOptions o;
  o.upper_bounds = {10.0, 6.0, 3.0};
  EXPECT_EQ(message_of([&] { (void)fb::solve_control(m, m.x_bar, Eigen::MatrixXd::Zero(6, 6), fb::Direction::x, o); }),
            "upper_bounds: 3 values is not valid; expected one per contact (2) or none");
  o.upper_bounds = {10.0, 6.0};
  o.lower_bounds = {1.0, 7.0};
  EXPECT_EQ(message_of([&] { (void)fb::solve_control(m, m.x_bar, Eigen::MatrixXd::Zero(6, 6), fb::Direction::x, o); }),
            "contact right jaw bounds: [7, 6] N is not valid; expected finite 0 <= minimum force < crush force");
}

TEST(AnySize, ForceEstimateUsesTheModelsActuatorInput) {
  auto m = two_contact_model();
  m.H_f.setConstant(1.0);
  Eigen::VectorXd u = m.u_bar;
  u(3) += 2.0;  // the second actuator: linear only
  u(2) += 1.0;  // the controlled one: bi-linear
  const Eigen::VectorXd x = m.x_bar + Eigen::VectorXd::Constant(6, 1e-3);
  const auto e = fb::estimate_forces(m, x, Eigen::MatrixXd::Identity(6, 6) * 1e-6, u);
  const Eigen::VectorXd expected = m.f_bar + (m.J_f + m.H_f * 1.0) * (x - m.x_bar) + m.L_f * (u - m.u_bar);
  EXPECT_LT((e.mean - expected).norm(), 1e-14);
}

TEST(AnySize, MirrorMapsPairTheirPartnersAndAreInvolutions) {
  const auto M = fb::mirror_params({1, 0, 2});
  EXPECT_EQ(M.rows(), 8);
  EXPECT_LT((M * M - Eigen::MatrixXd::Identity(8, 8)).norm(), 1e-15);
  Eigen::VectorXd x(8);
  x << 0.5, 1, 2, 3, 4, 5, 6, 7;
  const Eigen::VectorXd y = M * x;
  EXPECT_EQ(y(0), -0.5);  // x_o negated
  EXPECT_EQ(y(2), -4.0);  // x_1 ← −x_2
  EXPECT_EQ(y(5), 3.0);   // y_2 ← y_1
  EXPECT_EQ(y(6), -6.0);  // circle 3 on the plane: its own partner
  EXPECT_EQ(message_of([] {
              (void)fb::mirror_params({1, 2, 0});
            }),
            "circle_partner[0]: 1 is not valid; mirror partners must pair up: partner[partner[i]] = i, each in 0..2");
  const Eigen::MatrixXd swap = fb::mirror_contacts({1, 0});
  EXPECT_EQ(swap(0, 1), 1.0);
  EXPECT_EQ(swap(0, 0), 0.0);
}

TEST(AnySize, EverySubsetUpToTheBoundIsScoredAndGreedyGoesBeyond) {
  // six candidates: 1 + 6 + 15 + 20 = 42 subsets up to three; greedy continues to five
  const auto [m, c] = six_sensor_model();
  const auto prior = fb::make_prior(m.x_bar, Eigen::VectorXd::Constant(6, 1e-3));
  fb::SelectionOptions o;
  o.max_subset_size = 3;
  o.monte_carlo.samples = 0;
  o.control.upper_bounds = {10.0, 6.0};
  const auto all = fb::evaluate_all_subsets(m, prior, c, o);
  EXPECT_EQ(all.size(), 42u);
  for (std::size_t i = 1; i < all.size(); ++i) EXPECT_FALSE(fb::ranks_before(all[i], all[i - 1], o.rank_direction));
  const auto greedy = fb::greedy_selection(m, prior, c, 5, o);
  ASSERT_EQ(greedy.size(), 5u);
  EXPECT_EQ(greedy[4].sensors.size(), 5u);
  EXPECT_EQ(fb::find_sensor(c, "gauge 4"), 4);
  EXPECT_EQ(fb::find_sensor(c, "4"), 4);
  EXPECT_EQ(message_of([&] { (void)fb::find_sensor(c, "gauge 9"); }),
            "sensors: \"gauge 9\" is not valid; not a sensor; the sensors are 1 gauge 1, 2 gauge 2, 3 gauge 3, 4 gauge 4, 5 gauge 5, 6 "
            "gauge 6");
}

TEST(AnySize, MonteCarloMetricsGoToTheBestRankedSubsetsAndLeaveTheRankingAsItIs) {
  const auto [m, c] = six_sensor_model();
  const auto prior = fb::make_prior(m.x_bar, Eigen::VectorXd::Constant(6, 1e-3));
  fb::SelectionOptions o;
  o.monte_carlo.samples = 500;
  o.control.upper_bounds = {10.0, 6.0};
  const auto every = fb::evaluate_all_subsets(m, prior, c, o);  // 42 subsets, under the default 1000: all sampled
  o.monte_carlo_subsets = 5;
  const auto best = fb::evaluate_all_subsets(m, prior, c, o);
  ASSERT_EQ(best.size(), every.size());
  for (std::size_t i = 0; i < every.size(); ++i) {
    EXPECT_EQ(best[i].sensors, every[i].sensors) << i;
    EXPECT_TRUE(every[i].sampled);
    EXPECT_EQ(best[i].sampled, i < 5) << i;
    if (i < 5) {  // the same samples, the same numbers to the bit
      EXPECT_EQ(best[i].mean_abs_param_error, every[i].mean_abs_param_error);
      EXPECT_EQ(best[i].mean_param_error_norm, every[i].mean_param_error_norm);
    }
  }
}

TEST(AnySize, GreedyGoesOnFromTheBestSubsetOfTheExhaustiveSearch) {
  const auto [m, c] = six_sensor_model();
  const auto prior = fb::make_prior(m.x_bar, Eigen::VectorXd::Constant(6, 1e-3));
  fb::SelectionOptions o;
  o.max_subset_size = 2;
  o.monte_carlo.samples = 0;
  o.control.upper_bounds = {10.0, 6.0};
  const auto all = fb::evaluate_all_subsets(m, prior, c, o);
  std::vector<int> best_pair;
  for (const auto& e : all)
    if (e.sensors.size() == 2) {
      best_pair = e.sensors;
      break;
    }
  const auto greedy = fb::greedy_selection(m, prior, c, 5, o, best_pair);
  ASSERT_EQ(greedy.size(), 3u);  // sizes 3, 4, 5
  for (const auto& g : greedy)
    for (int id : best_pair) EXPECT_NE(std::find(g.sensors.begin(), g.sensors.end(), id), g.sensors.end());
  EXPECT_EQ(greedy.front().sensors.size(), 3u);
  // each step is the best of its one-sensor extensions
  for (const auto& cand : c) {
    if (std::find(best_pair.begin(), best_pair.end(), cand.id) != best_pair.end()) continue;
    auto trial = best_pair;
    trial.push_back(cand.id);
    const auto e = fb::evaluate_subset(m, prior, c, trial, fb::draw_samples(prior, 6, {0, 1}), o);
    EXPECT_FALSE(fb::ranks_before(e, greedy.front(), o.rank_direction)) << cand.id;
  }
  EXPECT_EQ(message_of([&] { (void)fb::greedy_selection(m, prior, c, 2, o, best_pair); }), "greedy size: 2 is not valid; must lie in 3..6");
}
