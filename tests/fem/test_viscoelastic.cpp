// The finite-strain Prony material: the exact step integration of the convolution, the
// derivatives of its incremental potential, and the FEM hinge's relaxation against the series.
#include "fem/hinge_viscoelastic.hpp"
#include "fem/material/neo_hookean.hpp"
#include "fem/material/viscoelastic.hpp"
#include "fem/rigid_block_problem.hpp"
#include "mesh/hinge_geometry.hpp"
#include "mesh/strip_mesher.hpp"
#include "mesh/tet_mesh.hpp"
#include "mesh/tfch_profile.hpp"
#include "tests/fem/derivative_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace ff = flexgrip::fem;
namespace fm = flexgrip::mesh;

namespace {

const ff::PronySeries two_terms{{2.0, 50.0}, {0.3, 0.2}};

/// S(t) of one point under S0(t) = S0 ramp·t: Σ over the convolution, closed form.
double ramp_response(const ff::PronySeries& s, double rate, double t) {
  double out = s.long_term() * rate * t;
  for (std::size_t i = 0; i < s.times.size(); ++i) out += s.weights[i] * rate * s.times[i] * -std::expm1(-t / s.times[i]);
  return out;
}

/// The stress of the point after a step: c·S0⁺ + H.
double stepped_stress(const ff::PronyHistory<2>& h, double dt, double s0) {
  const auto terms = h.step_terms(dt);
  return terms[0].scale * s0 + terms[0].history(0, 0);
}

}  // namespace

TEST(PronyHistory, HeldStrainRelaxesLikeTheSeriesWhateverTheSteps) {
  ff::PronyHistory<2> h(two_terms, 1);
  const Eigen::Matrix2d S0 = Eigen::Matrix2d::Identity() * 1e6;
  h.commit(0.0, {S0});  // an instantaneous step at t = 0
  double t = 0.0;
  for (double dt : {0.1, 0.7, 3.0, 20.0, 200.0}) {
    const double s = stepped_stress(h, dt, 1e6);
    t += dt;
    EXPECT_NEAR(s, 1e6 * two_terms.relaxation(t), 1e-6) << "t = " << t;
    h.commit(dt, {S0});
  }
}

TEST(PronyHistory, LinearRampIsIntegratedExactly) {
  ff::PronyHistory<2> h(two_terms, 1);
  const double rate = 2e5;  // Pa/s
  double t = 0.0;
  for (double dt : {0.5, 1.5, 4.0, 30.0}) {
    const double s0 = rate * (t + dt);
    const double s = stepped_stress(h, dt, s0);
    t += dt;
    EXPECT_NEAR(s, ramp_response(two_terms, rate, t), 1e-6 * rate * t) << "t = " << t;
    h.commit(dt, {Eigen::Matrix2d::Identity() * s0});
  }
}

TEST(PronyHistory, StepFactorHasItsLimits) {
  EXPECT_DOUBLE_EQ(ff::prony_step_factor(0.0), 1.0);
  EXPECT_NEAR(ff::prony_step_factor(1e-9), 1.0, 1e-9);
  EXPECT_NEAR(ff::prony_step_factor(1.0), 1.0 - std::exp(-1.0), 1e-15);
  EXPECT_NEAR(ff::prony_step_factor(1e3), 1e-3, 1e-15);
}

namespace {

/// Central differences of energy → gradient and gradient → tangent of a problem with viscous terms.
void check_viscous_derivatives(const ff::NonlinearProblem& p, unsigned seed) {
  ff::testing::check_derivatives(p, Eigen::VectorXd(), seed, 1.0);
}

template <int Dim>
std::vector<ff::ViscousTerm<Dim>> random_terms(std::size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> n01;
  std::vector<ff::ViscousTerm<Dim>> terms(n);
  for (auto& t : terms) {
    t.scale = 0.6;
    Eigen::Matrix<double, Dim, Dim> A;
    for (int i = 0; i < A.size(); ++i) A(i) = 2e6 * n01(gen);  // Pa
    t.history = 0.5 * (A + A.transpose());
  }
  return terms;
}

}  // namespace

TEST(ViscousBody, PlaneIncrementalPotentialMatchesFiniteDifferences) {
  const auto mesh = fm::mesh_strip(0.02, 0.002, Eigen::Vector2d(0.01, 0.0), 0.3, 0.005, 1, {8, 2});
  ff::PlaneHyperelastic body(mesh, std::make_shared<ff::NeoHookean>(ff::lame_parameters(1e9, 0.4)));
  body.set_viscous_terms(random_terms<2>(body.point_count(), 3));
  ff::PlaneBoundary bc;
  for (int n : mesh.node_sets.at("root")) bc.clamped.emplace_back(n, 0), bc.clamped.emplace_back(n, 1);
  const ff::PlaneProblem p(body, mesh, bc);
  check_viscous_derivatives(p, 4);
}

TEST(ViscousBody, SolidIncrementalPotentialMatchesFiniteDifferences) {
  fm::PlateFrame frame;
  frame.centre = Eigen::Vector3d(0.01, 0.0, 0.0);
  const auto mesh = fm::mesh_plate(0.02, -0.003, 0.003, 0.001, frame, 1, {4, 2, 2});
  ff::SolidHyperelastic body(mesh, std::make_shared<ff::NeoHookean>(ff::lame_parameters(1e9, 0.4)));
  body.set_viscous_terms(random_terms<3>(body.point_count(), 5));
  ff::SolidBoundary bc;
  for (int n : mesh.node_sets.at("root"))
    for (int c = 0; c < 3; ++c) bc.clamped.emplace_back(n, c);
  const ff::SolidProblem p(body, mesh, bc);
  check_viscous_derivatives(p, 6);
}

TEST(ViscousBody, RigidRotationFeedsNothingIntoTheHistory) {
  // the history is fed by S0 in the reference frame, which a rigid rotation leaves at zero
  const auto mesh = fm::mesh_strip(0.02, 0.002, Eigen::Vector2d(0.01, 0.0), 0.3, 0.005, 1, {8, 2});
  ff::PlaneHyperelastic body(mesh, std::make_shared<ff::NeoHookean>(ff::lame_parameters(1e9, 0.4)));
  auto terms = random_terms<2>(body.point_count(), 7);
  body.set_viscous_terms(terms);
  const double a = 0.9;
  Eigen::Matrix2d R;
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  Eigen::VectorXd u(body.dof_count());
  for (int i = 0; i < mesh.node_count(); ++i) u.segment<2>(2 * i) = (R - Eigen::Matrix2d::Identity()) * mesh.nodes.row(i).transpose();
  EXPECT_NEAR(body.energy(u), 0.0, 1e-12);  // E = 0 ⇒ c·W0 + H:E = 0
  const auto S0 = body.base_second_piola(u);
  for (const auto& S : S0) EXPECT_LT(S.cwiseAbs().maxCoeff(), 1e-3);  // Pa, round-off of E ≈ 1e-16
}

TEST(ViscousBody, WrongTermCountIsRejected) {
  const auto mesh = fm::mesh_strip(0.02, 0.002, Eigen::Vector2d(0.01, 0.0), 0.3, 0.005, 1, {8, 2});
  ff::PlaneHyperelastic body(mesh, std::make_shared<ff::NeoHookean>(ff::lame_parameters(1e9, 0.4)));
  try {
    body.set_viscous_terms(std::vector<ff::ViscousTerm<2>>(3));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "viscous terms: 3 is not valid; the body has " + std::to_string(body.point_count()) + " quadrature points");
  }
}

namespace {

const auto neo = std::make_shared<ff::NeoHookean>(ff::lame_parameters(1.42e9, 0.4));

std::vector<double> decades(double t0, double t1, int per_decade) {
  std::vector<double> t;
  for (double d = std::log10(t0); d <= std::log10(t1) + 1e-9; d += 1.0 / per_decade) t.push_back(std::pow(10.0, d));
  return t;
}

/// max over the curve of |M(t)/M(0⁺) / g(t) − 1| and that the rotation stayed held.
double relaxation_defect(const ff::HingeTimeResponse& r, const ff::PronySeries& s, double angle) {
  double worst = 0.0;
  for (std::size_t k = 0; k < r.times.size(); ++k) {
    EXPECT_NEAR(r.angles[k], angle, 1e-12);
    worst = std::max(worst, std::abs(r.moments[k] / r.instantaneous_moment / s.relaxation(r.times[k]) - 1.0));
  }
  return worst;
}

}  // namespace

TEST(ViscoelasticHinge, SmallAngleRelaxationFollowsTheSeries2D) {
  // linear viscoelastic correspondence: K(t)/K(0) = E(t)/E(0) (the issue asks ≤ 1 %)
  const auto s = ff::assumed_pa2200_series();
  const double angle = 1.0 * std::numbers::pi / 180;
  const auto r = ff::hinge_time_response<2>(fm::thesis_hinges()[0], neo, s, ff::HeldQuantity::angle, angle, decades(0.1, 1e5, 2));
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT(relaxation_defect(r, s, angle), 1e-6);
  EXPECT_NEAR(r.moments.back() / r.instantaneous_moment, s.relaxation(1e5), 1e-6);  // 0.68 at 1e5 s
}

TEST(ViscoelasticHinge, LargeAngleRelaxationScalesTheElasticMoment2D) {
  // one relaxation function for every stress component: the strain field stays put under a
  // held rotation, so M(θ, t) = g(t)·M(θ, 0⁺) even where M(θ) is nonlinear
  const auto s = ff::assumed_pa2200_series();
  const double angle = 15.0 * std::numbers::pi / 180;
  const auto r = ff::hinge_time_response<2>(fm::thesis_hinges()[2], neo, s, ff::HeldQuantity::angle, angle, decades(1.0, 1e4, 1));
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT(relaxation_defect(r, s, angle), 1e-6);
}

TEST(ViscoelasticHinge, SmallAngleRelaxationFollowsTheSeries3D) {
  const auto s = ff::assumed_pa2200_series();
  ff::ViscoelasticHingeOptions o;
  o.analysis.mesh_3d = {5, 4, 2, 2.0};
  const double angle = 1.0 * std::numbers::pi / 180;
  const auto r = ff::hinge_time_response<3>(fm::thesis_hinges()[0], neo, s, ff::HeldQuantity::angle, angle, decades(0.1, 1e5, 1), o);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT(relaxation_defect(r, s, angle), 1e-6);
}

TEST(ViscoelasticHinge, CreepConvergesToTheStandardLinearSolidWithTheStepLimit) {
  // one Prony term, a small moment (linear regime): θ(t) = M/K∞ − (M/K∞ − M/K0)·exp(−t/τ_c),
  // τ_c = τ·K0/K∞. The adaptive steps converge at second order: a 10× tighter tolerance
  // takes ≈ 10^½ × the steps and cuts the error ≈ 10×
  const auto s = ff::PronySeries{{10.0}, {0.3}};
  const double M = 2e-4;
  const std::vector<double> times{5.0, 20.0, 100.0};
  const auto error = [&](double limit, int& steps) {
    ff::ViscoelasticHingeOptions o;
    o.rotation_tolerance = limit;
    o.analysis.newton.relative_tolerance = 1e-12;
    const auto r = ff::hinge_time_response<2>(fm::thesis_hinges()[0], neo, s, ff::HeldQuantity::moment, M, times, o);
    EXPECT_TRUE(r.converged) << r.message;
    steps = r.time_steps;
    const double k0 = r.instantaneous_moment / r.instantaneous_angle, kinf = k0 * s.long_term(), tau_c = 10.0 / s.long_term();
    double worst = 0.0;
    for (std::size_t k = 0; k < times.size(); ++k) {
      const double exact = M / kinf - (M / kinf - M / k0) * std::exp(-times[k] / tau_c);
      worst = std::max(worst, std::abs(r.angles[k] / exact - 1.0));
    }
    return worst;
  };
  int coarse_steps = 0, fine_steps = 0;
  const double coarse = error(1e-3, coarse_steps), fine = error(1e-4, fine_steps);
  // order p in the step count: error ratio = (step ratio)^p, asserted p > 1.5 (measured ≈ 2.1)
  const double order = std::log(coarse / fine) / std::log(static_cast<double>(fine_steps) / coarse_steps);
  EXPECT_GT(order, 1.5) << coarse << " (" << coarse_steps << " steps) vs " << fine << " (" << fine_steps << " steps)";
  EXPECT_LT(fine, 5e-6);
}

TEST(ViscoelasticHinge, BadTimesAndValuesAreRejected) {
  const auto s = ff::assumed_pa2200_series();
  try {
    (void)ff::hinge_time_response<2>(fm::thesis_hinges()[0], neo, s, ff::HeldQuantity::angle, 0.01, {1.0, 10.0, 5.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "times[2]: 5 s is not valid; expected increasing times > 0 s");
  }
  try {
    (void)ff::hinge_time_response<2>(fm::thesis_hinges()[0], neo, s, ff::HeldQuantity::moment, 0.0, {1.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "held moment: 0 is not valid; expected a finite, non-zero value");
  }
  EXPECT_THROW(
      (void)ff::hinge_time_response<2>(fm::thesis_hinges()[0], neo, ff::PronySeries{{1.0}, {-0.1}}, ff::HeldQuantity::angle, 0.01, {1.0}),
      std::invalid_argument);
}
