#include "blm/force_estimate.hpp"
#include "blm/sensor_selection.hpp"
#include "blm/thesis_dataset.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

namespace fb = flexgrip::blm;

namespace {

fb::Gaussian prior_of(const fb::BlmModel& m) {
  return fb::make_prior(m.x_bar, fb::ParamVector::Constant(m.x_bar.size(), fb::thesis_parameter_sigma));
}

/// Mirror map of the ten thesis sensors: 2↔3 and 8↔9 (forces), 4↔6 and 5↔7 (angles, sign
/// flips), 1 and 10 on the symmetry axis.
Eigen::MatrixXd mirror_sensors() {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(10, 10);
  S(0, 0) = 1;
  S(1, 2) = S(2, 1) = 1;
  S(7, 8) = S(8, 7) = 1;
  S(3, 5) = S(5, 3) = -1;
  S(4, 6) = S(6, 4) = -1;
  S(9, 9) = 1;
  return S;
}

/// The thesis matrices averaged with their mirror image: exactly symmetric.
fb::BlmModel symmetric_thesis() {
  fb::BlmModel m = fb::thesis_dataset();
  const fb::ParamMatrix M = fb::mirror_params();
  const fb::ForceMatrix C = fb::mirror_contacts();
  const Eigen::MatrixXd S = mirror_sensors();
  m.J_f = 0.5 * (m.J_f + C * m.J_f * M);
  m.H_f = 0.5 * (m.H_f + C * m.H_f * M);
  m.f_bar = 0.5 * (m.f_bar + C * m.f_bar);
  m.J_z = 0.5 * (m.J_z + S * m.J_z * M);
  return m;
}

fb::SelectionOptions small_options(int samples) {
  fb::SelectionOptions o;
  o.monte_carlo.samples = samples;
  return o;
}

}  // namespace

TEST(SensorSelection, EnumeratesEverySubsetUpToThreeOnce) {
  const auto model = fb::thesis_dataset();
  const auto all = fb::evaluate_all_subsets(model, prior_of(model), fb::thesis_sensor_candidates(), small_options(0));
  EXPECT_EQ(all.size(), 176u);  // 10 + 45 + 120 and the empty set
  std::set<std::vector<int>> seen;
  for (const auto& e : all) {
    auto s = e.sensors;
    std::sort(s.begin(), s.end());
    EXPECT_TRUE(seen.insert(s).second);
  }
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].rank, static_cast<int>(i) + 1);
    if (i > 0) {
      EXPECT_FALSE(fb::ranks_before(all[i], all[i - 1], fb::Direction::y));
    }
  }
}

TEST(SensorSelection, MonteCarloErrorsMatchTheGaussianPosterior) {
  // with the linear sensor model x̂ − x ~ N(0, P) exactly, so E|e_j| = sqrt(2 P_jj / π)
  const auto model = fb::thesis_dataset();
  const auto prior = prior_of(model);
  const auto cands = fb::thesis_sensor_candidates();
  const auto opts = small_options(20000);
  const auto samples = fb::draw_samples(prior, 10, opts.monte_carlo);
  for (const auto& ids : std::vector<std::vector<int>>{{}, {10}, {2, 8, 10}, {5, 7, 10}}) {
    const auto e = fb::evaluate_subset(model, prior, cands, ids, samples, opts);
    const auto post = fb::estimate_parameters(prior, fb::make_sensor_model(model, cands, ids), {});
    const double expected = (2.0 * post.cov.diagonal().array() / std::numbers::pi).sqrt().mean();
    // standard error of the mean of |e| over 20000 samples is below 0.6 %; allow 4 of them
    EXPECT_NEAR(e.mean_abs_param_error, expected, 0.025 * expected);
    const auto pf = fb::estimate_forces(model, post.mean, post.cov, model.u_bar).cov;
    for (int i = 0; i < 5; ++i) {
      const double ef = std::sqrt(2.0 * pf(i, i) / std::numbers::pi);
      EXPECT_NEAR(e.mean_abs_force_error(i), ef, 0.025 * ef) << "contact " << i + 1;
    }
    EXPECT_GT(e.mean_param_error_norm, e.mean_abs_param_error);  // ‖e‖ ≥ mean |e_j|
  }
}

TEST(SensorSelection, SeededRunsReproduce) {
  const auto model = fb::thesis_dataset();
  const auto prior = prior_of(model);
  const auto cands = fb::thesis_sensor_candidates();
  auto opts = small_options(500);
  const auto a = fb::evaluate_subset(model, prior, cands, {2, 8}, fb::draw_samples(prior, 10, opts.monte_carlo), opts);
  const auto b = fb::evaluate_subset(model, prior, cands, {2, 8}, fb::draw_samples(prior, 10, opts.monte_carlo), opts);
  EXPECT_EQ(a.mean_abs_param_error, b.mean_abs_param_error);
  opts.monte_carlo.seed = 2;
  const auto c = fb::evaluate_subset(model, prior, cands, {2, 8}, fb::draw_samples(prior, 10, opts.monte_carlo), opts);
  EXPECT_NE(a.mean_abs_param_error, c.mean_abs_param_error);
}

TEST(SensorSelection, MirrorSensorPairsGiveIdenticalResults) {
  const auto model = symmetric_thesis();
  const auto prior = prior_of(model);
  const auto cands = fb::thesis_sensor_candidates();
  const auto opts = small_options(0);
  const fb::MonteCarloSamples none = fb::draw_samples(prior, 10, opts.monte_carlo);
  const std::vector<std::pair<std::vector<int>, std::vector<int>>> pairs{
      {{2}, {3}}, {{8}, {9}}, {{4}, {6}}, {{5}, {7}}, {{2, 10}, {3, 10}}, {{2, 8, 10}, {3, 9, 10}}, {{4, 5, 10}, {6, 7, 10}}};
  for (const auto& [left, right] : pairs) {
    const auto a = fb::evaluate_subset(model, prior, cands, left, none, opts);
    const auto b = fb::evaluate_subset(model, prior, cands, right, none, opts);
    EXPECT_LT((a.eigenvalues_nominal - b.eigenvalues_nominal).norm(), 1e-12 * a.eigenvalues_nominal.norm());
    EXPECT_EQ(a.control_y.status, b.control_y.status);
    EXPECT_NEAR(a.control_y.external_force, b.control_y.external_force, 1e-9);
    EXPECT_NEAR(a.control_y.min_violation, b.control_y.min_violation, 1e-9);
  }
}

TEST(SensorSelection, MoreSensorsNeverLowerTheAdmissibleForce) {
  // P shrinks in Loewner order, so every σ_i shrinks at every f_a and the feasible set grows
  const auto model = fb::thesis_dataset();
  const auto prior = prior_of(model);
  const auto cands = fb::thesis_sensor_candidates();
  const auto greedy = fb::greedy_selection(model, prior, cands, 6, small_options(0));
  ASSERT_EQ(greedy.size(), 6u);
  for (std::size_t k = 1; k < greedy.size(); ++k) {
    EXPECT_EQ(greedy[k].sensors.size(), k + 1);
    EXPECT_TRUE(std::equal(greedy[k - 1].sensors.begin(), greedy[k - 1].sensors.end(), greedy[k].sensors.begin()));
    if (greedy[k - 1].control_y.status == fb::ControlStatus::feasible) {
      ASSERT_EQ(greedy[k].control_y.status, fb::ControlStatus::feasible);
      EXPECT_GE(greedy[k].control_y.external_force, greedy[k - 1].control_y.external_force - 1e-12);
    }
  }
  // greedy's first pick is the best single sensor of the exhaustive ranking
  const auto all = fb::evaluate_all_subsets(model, prior, cands, small_options(0));
  const auto best_single = std::find_if(all.begin(), all.end(), [](const auto& e) { return e.sensors.size() == 1; });
  EXPECT_EQ(greedy[0].sensors, best_single->sensors);
}

TEST(SensorSelection, TableIIICasesOrderAsTheThesisArgues) {
  const auto model = fb::thesis_dataset();
  const auto cases = fb::control_cases(model, prior_of(model), fb::thesis_sensor_candidates(), {2, 8, 10}, small_options(0));
  for (auto axis : {fb::Direction::x, fb::Direction::y}) {
    auto pick = [axis](const fb::SubsetEvaluation& e) { return axis == fb::Direction::x ? e.control_x : e.control_y; };
    ASSERT_EQ(pick(cases.round_no_sensors).status, fb::ControlStatus::feasible);
    ASSERT_EQ(pick(cases.shaped_with_sensors).status, fb::ControlStatus::feasible);
    EXPECT_EQ(pick(cases.shaped_no_sensors).status, fb::ControlStatus::infeasible);
    EXPECT_GT(pick(cases.round_no_sensors).external_force, pick(cases.shaped_with_sensors).external_force);
    EXPECT_EQ(cases.round_no_sensors.eigenvalues_nominal.norm(), 0.0);
  }
}
