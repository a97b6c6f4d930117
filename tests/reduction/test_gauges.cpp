// Strain gauges on the leaves of a TFCH: the FEM's reading, its fit in the hinge model, and the
// gauge as a sensor of the PRBM (docs/any-gripper.md).
#include "fem/hinge_analysis.hpp"
#include "fem/material/neo_hookean.hpp"
#include "mesh/hinge_geometry.hpp"
#include "reduction/hinge_model.hpp"
#include "reduction/planar_mechanism.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>
#include <memory>

namespace ff = flexgrip::fem;
namespace fr = flexgrip::reduction;

namespace {

const std::vector<ff::StrainGauge>& gauges() {
  static const std::vector<ff::StrainGauge> g{{1, 0.15, 1}, {2, 0.15, 1}, {1, 0.15, -1}, {2, 0.85, -1}, {1, 0.3, 1}};
  return g;
}

ff::HingeResponse characterise(int intervals) {
  const auto hinge = flexgrip::mesh::thesis_hinges().front();
  ff::HingeAnalysisOptions o;
  o.axial_loads = {-1.0, 1.0};
  o.support_angles = {0.0};
  o.angle_intervals = intervals;
  o.gauges = gauges();
  const auto law = std::make_shared<ff::NeoHookean>(ff::lame_parameters(1.42e9, 0.4));
  return ff::analyse_hinge_2d(hinge, law, 1.42e9, 0.4, o);
}

}  // namespace

TEST(StrainGauge, ModelFittedOnTheStrokeReadsTheFemsOwnStrainBetweenItsPoints) {
  // the hinge model is fitted on the default curve (5° steps to ±30°, reduction::model_analysis);
  // the FEM at 2.5° steps, half of them between the fitted points, is its reference
  const auto fitted = characterise(6);
  const auto fine = characterise(12);
  ASSERT_TRUE(fitted.converged) << fitted.message;
  ASSERT_TRUE(fine.converged) << fine.message;
  const auto model = fr::hinge_model_from_fem(fitted);
  ASSERT_EQ(model.gauges.size(), gauges().size());
  for (std::size_t g = 0; g < gauges().size(); ++g) {
    double peak = 0.0, worst = 0.0;
    for (const auto& c : fine.curve) peak = std::max(peak, std::abs(c.gauge_strains[g]));
    for (const auto& c : fine.curve) worst = std::max(worst, std::abs(model.gauges[g].strain(c.angle, 0.0) - c.gauge_strains[g]));
    EXPECT_LT(worst, 0.01 * peak) << "gauge " << g + 1 << ": peak " << peak;
    EXPECT_GT(peak, 1e-3) << "gauge " << g + 1;  // 30° bends a leaf's face by more than 0.1 %
    std::printf("gauge %zu: within %.2g of its FEM strain between the fitted points (peak %.2g)\n", g + 1, worst, peak);
  }
}

TEST(StrainGauge, FacesOfALeafBendOppositelyAndTheHingesMirrorSwapsItsLeaves) {
  const auto r = characterise(5);
  ASSERT_TRUE(r.converged);
  const auto& small = r.curve[r.curve.size() / 2 + 1];  // +4°
  // bending dominates: the two faces of leaf 1 at 15 % read nearly opposite strains
  EXPECT_NEAR(small.gauge_strains[0], -small.gauge_strains[2], 0.05 * std::abs(small.gauge_strains[0]));
  // the profile is its own mirror image with the leaves swapped: (leaf 1, +1) at +θ reads what
  // (leaf 2, −1) reads at −θ; (leaf 1, +1) at 15 % against (leaf 2, −1) at 85 % is not that
  const auto& mirror = r.curve[r.curve.size() / 2 - 1];  // −4°
  const auto model = fr::hinge_model_from_fem(r);
  const auto flipped = fr::mirrored(model);
  const auto* a = model.gauge({1, 0.15, 1});
  const auto* b = flipped.gauge(ff::StrainGauge{1, 0.15, 1}.mirrored());
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  for (double t : {-0.3, -0.1, 0.05, 0.2}) EXPECT_NEAR(b->strain(t, 0.5), a->strain(-t, 0.5), 1e-15);
  EXPECT_NE(small.gauge_strains[0], mirror.gauge_strains[3]);
  // the strain grows with the angle (the fit's slope is the FEM's, within its 4° step)
  EXPECT_NEAR(model.gauges[0].coefficients(0), small.gauge_strains[0] / small.angle, 0.05 * std::abs(small.gauge_strains[0] / small.angle));
}

TEST(StrainGauge, AGaugeOffTheLeafIsRefusedNamingTheHingeAndTheField) {
  auto hinge = flexgrip::mesh::thesis_hinges().front();
  const auto message = [&](const ff::StrainGauge& g) {
    try {
      g.validate(hinge, "hinge 1 gauge 1");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({1, 1.2, 1}),
            "hinge 1 gauge 1.position: 1.2 is not valid; the gauge is off the leaf: expected a fraction of its length from its root in "
            "(0, 1)");
  EXPECT_EQ(message({3, 0.5, 1}), "hinge 1 gauge 1.leaf: 3 is not valid; expected 1 or 2 (the profile's two leaves)");
  EXPECT_EQ(message({1, 0.5, 0}), "hinge 1 gauge 1.side: 0 is not valid; expected +1 or -1 (a face of the leaf)");
  hinge.fillet_radius = 0.25 * hinge.leaf_length * 0.4;
  EXPECT_EQ(message({1, 0.05, 1}),
            "hinge 1 gauge 1.position: 0.05 is not valid; the gauge is off the leaf: expected a fraction of its length in (0.1, 0.9), "
            "beyond the root fillets");
}

TEST(StrainGauge, RotationAndAxialLoadTogetherMatchTheFemAtFiveTimesTheFittedLoad) {
  // the model's load term follows the angle (fitted on the stroke under ±1 N); the FEM with both
  // the rotation and 5 N at once is its reference. With the load's sensitivity at θ = 0 alone the
  // error was 2.1e-4, as large as the load's own effect.
  const auto hinge = flexgrip::mesh::thesis_hinges().front();
  const auto fitted = characterise(6);
  const auto model = fr::hinge_model_from_fem(fitted);
  double peak = 0.0;
  for (const auto& c : fitted.curve) peak = std::max(peak, std::abs(c.gauge_strains[0]));
  const auto law = std::make_shared<ff::NeoHookean>(ff::lame_parameters(1.42e9, 0.4));
  ff::HingeAnalysisOptions o;
  const auto mesh = ff::hinge_mesh<2>(hinge, o);
  const ff::HyperelasticBody<2> body(mesh, law, o.mode);
  ff::NewtonSolver solver(o.newton, o.steps);
  double worst = 0.0, largest_load_effect = 0.0;
  for (double angle : {-0.28, -0.14, 0.14, 0.28}) {
    for (double load : {-5.0, 5.0}) {
      const ff::RigidBlockProblem<2> p(body, mesh, ff::hinge_boundary<2>(mesh, ff::BlockSupport::free, angle, load));
      solver.reset_pattern();
      Eigen::VectorXd q = Eigen::VectorXd::Zero(p.size());
      ASSERT_TRUE(solver.solve(p, q, 0.0, 1.0).converged);
      const Eigen::VectorXd u = p.displacements(q, 1.0);
      for (std::size_t g = 0; g < gauges().size(); ++g) {
        const auto& fit = model.gauges[g];
        worst = std::max(worst, std::abs(fit.strain(angle, load) - ff::gauge_strain(mesh, u, hinge, gauges()[g])));
        largest_load_effect = std::max(largest_load_effect, std::abs(fit.strain(angle, load) - fit.strain(angle, 0.0)));
      }
    }
  }
  std::printf("rotation and 5 N: within %.2g of the FEM (peak strain %.2g, the load's effect up to %.2g)\n", worst, peak,
              largest_load_effect);
  EXPECT_LT(worst, 0.01 * peak);                 // measured 8.0e-6 against a peak of 1.4e-2
  EXPECT_LT(worst, 0.05 * largest_load_effect);  // and 2 % of the load's own effect, 4.1e-4
  EXPECT_GT(largest_load_effect, 1e-4);          // which is not negligible
}
