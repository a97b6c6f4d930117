#include "blm/confidence.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace fb = flexgrip::blm;

TEST(Confidence, QuantileInvertsTheCdf) {
  for (double p : {0.5, 0.8, 0.95, 0.99, 0.999}) {
    const double z = fb::z_score(p, fb::ConfidenceMode::per_constraint, 1);
    EXPECT_NEAR(fb::normal_cdf(z), p, 1e-12);
  }
  EXPECT_NEAR(fb::z_score(0.5, fb::ConfidenceMode::per_constraint, 1), 0.0, 1e-14);
}

TEST(Confidence, JointLevelHoldsByTheUnionBound) {
  // n constraints at the Bonferroni level violate together with probability ≤ n·(1 − Φ(z))
  const double z = fb::z_score(0.9, fb::ConfidenceMode::joint, 10);
  EXPECT_NEAR(10.0 * (1.0 - fb::normal_cdf(z)), 0.1, 1e-12);
}

TEST(Confidence, RejectsLevelsOutsideTheOpenInterval) {
  for (double p : {0.0, 1.0, -0.5, 1.5}) {
    try {
      (void)fb::z_score(p, fb::ConfidenceMode::per_constraint, 1);
      FAIL() << "accepted " << p;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("confidence.level"), std::string::npos);
    }
  }
}
