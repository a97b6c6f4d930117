// The starts the unloaded tangent gives the hinge analysis (fem/block_stiffness.hpp), against
// differences of equilibria solved to the round-off floor: the stroke's rate and curvature at
// θ = 0, and the linear response to an axial load on the moving block.
#include "fem/block_stiffness.hpp"
#include "fem/hinge_analysis.hpp"
#include "fem/material/neo_hookean.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <vector>

namespace ff = flexgrip::fem;
namespace fm = flexgrip::mesh;

namespace {

constexpr double E = 1.42e9, nu = 0.4, theta_max = 20.0 * std::numbers::pi / 180.0;

/// Hinge 3 of Table VI on the default 2-D mesh, and the equilibrium of `p` at load factor λ
/// reached from q = 0 in one increment, Newton's tolerance at its floor.
struct Hinge {
  ff::HingeAnalysisOptions o;
  fm::TriMesh mesh = ff::hinge_mesh<2>(fm::thesis_hinges()[2], o);
  ff::PlaneHyperelastic body{mesh, std::make_shared<ff::NeoHookean>(ff::lame_parameters(E, nu))};
  ff::PlaneProblem problem(ff::BlockSupport support, double angle, double axial) const {
    return {body, mesh, ff::hinge_boundary<2>(mesh, support, angle, axial)};
  }
  static Eigen::VectorXd equilibrium(const ff::PlaneProblem& p, double load) {
    ff::NewtonOptions tight;
    tight.relative_tolerance = 1e-13;
    ff::NewtonSolver solver(tight);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(p.size());
    EXPECT_TRUE(solver.solve(p, q, 0.0, load, load).converged);
    return q;
  }
};

}  // namespace

TEST(BlockStiffness, TheStrokesRateAndCurvatureAreTheDerivativesOfItsEquilibria) {
  for (const auto support : {ff::BlockSupport::free, ff::BlockSupport::pinned}) {
    SCOPED_TRACE(support == ff::BlockSupport::free ? "free" : "pinned");
    const Hinge h;
    const ff::PlaneProblem base = h.problem(support, 0.0, 0.0);
    ff::BlockStiffness<2> stiffness(base);
    const Eigen::VectorXd rate = theta_max * stiffness.unloaded(base, support).second;
    const ff::PlaneProblem stroke = h.problem(support, theta_max, 0.0);
    const Eigen::VectorXd curvature = stiffness.curvature(stroke, rate);
    // central differences over ±δ: (q(δ) − q(−δ))/2δ = q' + O(δ²), (q(δ) + q(−δ))/δ² = q'' + O(δ²)
    // (q(0) = 0): second order in δ, the curvature's until its own difference (~1e-5) is reached
    // (measured: free 1.6e-5, 1.1e-5, 1.0e-5; pinned 3.1e-4, 8.2e-5, 2.5e-5)
    std::vector<double> rate_error, curvature_error;
    for (const double delta : {0.02, 0.01, 0.005}) {
      const Eigen::VectorXd up = Hinge::equilibrium(stroke, delta), down = Hinge::equilibrium(stroke, -delta);
      rate_error.push_back(((up - down) / (2.0 * delta) - rate).norm() / rate.norm());
      curvature_error.push_back(((up + down) / (delta * delta) - curvature).norm() / curvature.norm());
    }
    EXPECT_NEAR(rate_error[0] / rate_error[1], 4.0, 0.2);
    EXPECT_NEAR(rate_error[1] / rate_error[2], 4.0, 0.2);
    EXPECT_LT(curvature_error[1], curvature_error[0]);
    EXPECT_LT(curvature_error[2], curvature_error[1]);
    EXPECT_LT(curvature_error[2], 5e-5);
  }
}

TEST(BlockStiffness, TheUnitResponseIsTheLinearisedAxialDeflection) {
  const Hinge h;
  const ff::PlaneProblem base = h.problem(ff::BlockSupport::free, 0.0, 0.0);
  ff::BlockStiffness<2> stiffness(base);
  (void)stiffness.unloaded(base, ff::BlockSupport::free);
  constexpr double N = 0.05;  // newtons along the bisector, θ held at 0
  const ff::PlaneProblem pull = h.problem(ff::BlockSupport::free, 0.0, N), push = h.problem(ff::BlockSupport::free, 0.0, -N);
  const Eigen::VectorXd response = stiffness.unit_response(pull, 1);
  const Eigen::VectorXd slope = (Hinge::equilibrium(pull, 1.0) - Hinge::equilibrium(push, 1.0)) / (2.0 * N);
  EXPECT_LT((slope - response).norm(), 1e-6 * response.norm());
}

TEST(BlockStiffness, TheRateAtAStrokeStateIsTheDerivativeOfItsEquilibria) {
  // at θ = 8°: the rate from the condensed tangent against central differences over ±δ of
  // equilibria at 8° ± δ·20°, second order in δ
  for (const auto support : {ff::BlockSupport::free, ff::BlockSupport::pinned}) {
    SCOPED_TRACE(support == ff::BlockSupport::free ? "free" : "pinned");
    const Hinge h;
    const ff::PlaneProblem base = h.problem(support, 0.0, 0.0);
    ff::BlockStiffness<2> stiffness(base);
    (void)stiffness.unloaded(base, support);
    const ff::PlaneProblem stroke = h.problem(support, theta_max, 0.0);
    constexpr double at = 0.4;  // λ: 8°
    const Eigen::VectorXd q = Hinge::equilibrium(stroke, at);
    const Eigen::VectorXd rate = theta_max * stiffness.stiffness_and_rate(stroke, q, at, support).second;  // dq/dλ
    std::vector<double> error;
    for (const double delta : {0.02, 0.01}) {
      const Eigen::VectorXd up = Hinge::equilibrium(stroke, at + delta), down = Hinge::equilibrium(stroke, at - delta);
      error.push_back(((up - down) / (2.0 * delta) - rate).norm() / rate.norm());
    }
    EXPECT_NEAR(error[0] / error[1], 4.0, 0.2);
    EXPECT_LT(error[1], 1e-4);
  }
}

TEST(BlockStiffness, TheHermitePredictorIsExactForACubic) {
  // q(λ) = c0 + c1 λ + c2 λ² + c3 λ³ from its values and rates at 0.2 and 0.4: between and beyond
  const Eigen::Vector3d c0(1.0, -2.0, 0.5), c1(0.3, 4.0, -1.0), c2(-2.0, 0.7, 3.0), c3(5.0, -1.5, 2.5);
  const auto q = [&](double l) { return Eigen::VectorXd(c0 + l * c1 + l * l * c2 + l * l * l * c3); };
  const auto dq = [&](double l) { return Eigen::VectorXd(c1 + 2.0 * l * c2 + 3.0 * l * l * c3); };
  for (const double l : {0.3, 0.6, 0.8})
    EXPECT_LT((ff::hermite_point(0.2, q(0.2), dq(0.2), 0.4, q(0.4), dq(0.4), l) - q(l)).norm(), 1e-13 * q(l).norm()) << l;
}
