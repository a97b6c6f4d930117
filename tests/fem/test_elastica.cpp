// Verification of the geometrically nonlinear 2-D model against closed forms (thesis-notes §5).
#include "fem/leaf_spring.hpp"
#include "fem/material/neo_hookean.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace ff = flexgrip::fem;

namespace {

struct ElasticaRow {
  double alpha, v, u, theta;  // thesis-notes §5
};

std::shared_ptr<const ff::MaterialLaw> unit_material(double nu) { return std::make_shared<ff::NeoHookean>(ff::lame_parameters(1.0e9, nu)); }

}  // namespace

class Elastica : public ::testing::TestWithParam<ElasticaRow> {};

TEST_P(Elastica, TipForcePlaneStressWithinHalfAPercent) {
  const auto& row = GetParam();
  const ff::LeafSpring leaf{0.1, 0.01, 0.001};  // L/t = 100
  const double EI = 1.0e9 * leaf.width * std::pow(leaf.thickness, 3) / 12.0;
  const double P = row.alpha * EI / (leaf.length * leaf.length);
  const auto r = ff::solve_leaf_spring(leaf, unit_material(0.3), Eigen::Vector2d(0.0, P), 0.0);
  ASSERT_TRUE(r.converged) << r.message;
  const double v = r.tip_displacement.y() / leaf.length;
  const double u = -r.tip_displacement.x() / leaf.length;
  EXPECT_NEAR(v / row.v, 1.0, 0.005) << "v/L = " << v;
  EXPECT_NEAR(u / row.u, 1.0, 0.005) << "u/L = " << u;
  EXPECT_NEAR(r.tip_rotation / row.theta, 1.0, 0.005) << "theta = " << r.tip_rotation;
}

TEST_P(Elastica, TipForceNarrow3DStripWithinHalfAPercent) {
  // a 100 × 2 × 1 mm T10 strip with beam-like ends (plane root section, free contraction)
  const auto& row = GetParam();
  const ff::LeafSpring leaf{0.1, 0.002, 0.001};
  const double EI = 1.0e9 * leaf.width * std::pow(leaf.thickness, 3) / 12.0;
  ff::LeafSpringOptions o;
  o.mesh_3d = {25, 2, 2, 1.0};
  const auto r =
      ff::solve_leaf_spring<3>(leaf, unit_material(0.3), Eigen::Vector2d(0.0, row.alpha * EI / (leaf.length * leaf.length)), 0.0, o);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.tip_displacement.y() / leaf.length / row.v, 1.0, 0.005);
  EXPECT_NEAR(-r.tip_displacement.x() / leaf.length / row.u, 1.0, 0.005);
  EXPECT_NEAR(r.tip_rotation / row.theta, 1.0, 0.005);
  // no sideways drift (lateral buckling would make it comparable to the deflection): the
  // tetrahedral splitting is not mirror-symmetric across the width, so it is small, not zero
  // (2e-4 of the deflection at α = 10)
  EXPECT_LT(std::abs(r.tip_displacement.z()), 1e-3 * std::abs(r.tip_displacement.y()));
}

INSTANTIATE_TEST_SUITE_P(ThesisNotesSection5, Elastica,
                         ::testing::Values(ElasticaRow{1, 0.301721, 0.056433, 0.461352}, ElasticaRow{2, 0.493457, 0.160642, 0.781750},
                                           ElasticaRow{5, 0.713792, 0.387628, 1.215368}, ElasticaRow{10, 0.810609, 0.554996, 1.430286}));

TEST(Elastica, TipMomentRollsTheLeafIntoAClosedCircle) {
  // M = 2π EI/L bends the leaf into one full circle: the tip returns to the root, rotated 2π
  const ff::LeafSpring leaf{0.1, 0.01, 0.001};
  const double EI = 1.0e9 * leaf.width * std::pow(leaf.thickness, 3) / 12.0;
  ff::LeafSpringOptions o;
  o.mesh = {200, 2};
  const auto r = ff::solve_leaf_spring(leaf, unit_material(0.3), Eigen::Vector2d::Zero(), 2.0 * std::numbers::pi * EI / leaf.length, o);
  ASSERT_TRUE(r.converged) << r.message;
  const Eigen::Vector3d tip = Eigen::Vector3d(leaf.length, 0.0, 0.0) + r.tip_displacement;
  EXPECT_LT(tip.norm() / leaf.length, 0.01) << "tip at " << tip.transpose();
  EXPECT_NEAR(r.tip_rotation / (2.0 * std::numbers::pi), 1.0, 0.01);
}
