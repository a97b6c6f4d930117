// Regression against the thesis's published matrices (Appendix C) read with the conventions
// of thesis-notes §1–2: the eigenvalue table of thesis-notes §3 and the control optima of §2.
#include "blm/confidence.hpp"
#include "blm/control_law.hpp"
#include "blm/force_estimate.hpp"
#include "blm/sensor_selection.hpp"
#include "blm/thesis_dataset.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace fb = flexgrip::blm;

namespace {

/// Half a unit of the last printed digit of a number written as in the table, so that the
/// assertion is "agrees to the printed digits".
double printed_tolerance(const std::string& text) {
  const auto e = text.find_first_of("eE");
  const std::string mantissa = text.substr(0, e);
  const int exponent = e == std::string::npos ? 0 : std::stoi(text.substr(e + 1));
  const auto dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return 0.5 * std::pow(10.0, exponent - decimals);
}

struct EigenRow {
  std::vector<int> sensors;
  std::vector<std::string> lambda;  // printed, descending, N²
};

fb::Gaussian thesis_prior(const fb::BlmModel& m) {
  return fb::make_prior(m.x_bar, fb::ParamVector::Constant(m.x_bar.size(), fb::thesis_parameter_sigma));
}

void PrintTo(const EigenRow& r, std::ostream* os) {
  for (int id : r.sensors) *os << id << " ";
}

class ThesisEigenvalues : public ::testing::TestWithParam<EigenRow> {};

}  // namespace

TEST_P(ThesisEigenvalues, MatchPrintedDigits) {
  const fb::BlmModel model = fb::thesis_dataset();
  const auto candidates = fb::thesis_sensor_candidates();
  const auto sensors = fb::make_sensor_model(model, candidates, GetParam().sensors);
  const auto post = fb::estimate_parameters(thesis_prior(model), sensors, Eigen::VectorXd());
  const auto forces = fb::estimate_forces(model, post.mean, post.cov, model.u_bar);
  const fb::ForceVector lambda = fb::sorted_eigenvalues(forces.cov);
  for (int k = 0; k < 5; ++k) {
    const std::string& printed = GetParam().lambda[static_cast<std::size_t>(k)];
    EXPECT_NEAR(lambda(k), std::stod(printed), printed_tolerance(printed)) << "lambda" << k + 1 << " printed " << printed;
  }
}

INSTANTIATE_TEST_SUITE_P(ThesisNotesSection3, ThesisEigenvalues,
                         ::testing::Values(EigenRow{{}, {"16.07", "2.281", "0.0701", "0.0191", "2.71e-4"}},
                                           EigenRow{{2}, {"16.07", "0.0773", "0.0698", "0.0191", "1.6e-4"}},
                                           EigenRow{{4}, {"15.91", "2.281", "0.0568", "0.0076", "2.7e-4"}},
                                           EigenRow{{5}, {"8.537", "1.390", "0.0605", "0.0082", "2.6e-4"}},
                                           EigenRow{{8}, {"16.05", "0.109", "0.0563", "0.0149", "1.6e-4"}},
                                           EigenRow{{10}, {"2.281", "0.0814", "0.0351", "9.7e-4", "2.7e-4"}},
                                           EigenRow{{2, 3, 10}, {"0.0810", "0.0750", "0.0337", "9.7e-4", "1.6e-4"}},
                                           EigenRow{{2, 8, 10}, {"0.0779", "0.0736", "0.0069", "9.2e-4", "1.6e-4"}},
                                           EigenRow{{8, 9, 10}, {"0.0756", "0.0679", "0.0024", "6.9e-4", "1.6e-4"}},
                                           EigenRow{{5, 7, 10}, {"0.582", "0.0774", "0.0092", "9.2e-4", "2.6e-4"}}),
                         [](const ::testing::TestParamInfo<EigenRow>& p) {
                           std::string name = "sensors";
                           for (int id : p.param.sensors) name += "_" + std::to_string(id);
                           return p.param.sensors.empty() ? std::string("no_sensor") : name;
                         });

namespace {

fb::ControlResult thesis_control(const std::vector<int>& ids, fb::Direction d) {
  const fb::BlmModel model = fb::thesis_dataset();
  const auto sensors = fb::make_sensor_model(model, fb::thesis_sensor_candidates(), ids);
  const auto post = fb::estimate_parameters(thesis_prior(model), sensors, Eigen::VectorXd());
  return fb::solve_control(model, post.mean, post.cov, d, fb::ControlOptions{});
}

bool has(const fb::ControlResult& r, int contact, fb::ConstraintSide side) {
  for (const auto& c : r.active)
    if (c.contact == contact && c.side == side) return true;
  return false;
}

}  // namespace

TEST(ThesisControl, Sensors2_8_10Vertical) {
  const auto r = thesis_control({2, 8, 10}, fb::Direction::y);
  ASSERT_EQ(r.status, fb::ControlStatus::feasible);
  EXPECT_NEAR(r.external_force, 5.02, 0.02);
  EXPECT_NEAR(r.actuator_force, 37.1, 0.05);  // printed to 0.1 N
  EXPECT_TRUE(has(r, 1, fb::ConstraintSide::upper));
  EXPECT_TRUE(has(r, 5, fb::ConstraintSide::lower));
  EXPECT_EQ(r.active.size(), 2u);
}

TEST(ThesisControl, Sensors2_8_10Horizontal) {
  const auto r = thesis_control({2, 8, 10}, fb::Direction::x);
  ASSERT_EQ(r.status, fb::ControlStatus::feasible);
  EXPECT_NEAR(r.external_force, 13.2, 0.05);  // printed to 0.1 N
  EXPECT_NEAR(r.actuator_force, 23.8, 0.05);
  EXPECT_TRUE(has(r, 1, fb::ConstraintSide::upper));
  EXPECT_TRUE(has(r, 4, fb::ConstraintSide::lower));
  EXPECT_EQ(r.active.size(), 2u);
}

TEST(ThesisControl, PalmSensorVertical) {
  const auto r = thesis_control({10}, fb::Direction::y);
  ASSERT_EQ(r.status, fb::ControlStatus::feasible);
  EXPECT_NEAR(r.external_force, 4.41, 0.02);
  EXPECT_NEAR(r.actuator_force, 34.9, 0.05);
}

TEST(ThesisControl, NoSensorIsInfeasibleInBothAxes) {
  for (auto d : {fb::Direction::x, fb::Direction::y}) {
    const auto r = thesis_control({}, d);
    EXPECT_EQ(r.status, fb::ControlStatus::infeasible);
    EXPECT_GT(r.min_violation, 0.0);
    EXPECT_EQ(r.external_force, 0.0);
    EXPECT_FALSE(r.active.empty());
  }
}

TEST(ThesisControl, JointConfidenceZScoreIsBonferroni) {
  EXPECT_NEAR(fb::z_score(0.95, fb::ConfidenceMode::joint, 10), 2.5758, 1e-4);
  EXPECT_NEAR(fb::z_score(0.95, fb::ConfidenceMode::per_constraint, 10), 1.6449, 1e-4);
}

TEST(ThesisControl, AccelerationConventions) {
  // eq. 15 with m = 0.15 kg, k = 1.2, and the thesis's Table III reading (k applied twice)
  EXPECT_NEAR(fb::acceleration(5.02, 0.15, 1.2), 5.02 / 0.18, 1e-12);
  EXPECT_NEAR(fb::thesis_acceleration_g(5.1, 0.15, 1.2), 2.4, 0.05);   // Table III case 3 a_y
  EXPECT_NEAR(fb::thesis_acceleration_g(11.6, 0.15, 1.2), 5.5, 0.05);  // Table III case 3 a_x
}
