// Material laws: finite-difference checks of stress and tangent, and their invariants.
#include "fem/material/neo_hookean.hpp"
#include "fem/material/st_venant_kirchhoff.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <random>

namespace ff = flexgrip::fem;

namespace {

Eigen::Matrix3d random_gradient(std::mt19937_64& gen, double amplitude) {
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) F(i, j) += u(gen);
  return F;
}

template <class Law>
void check_derivatives(const Law& law, const Eigen::Matrix3d& F, double scale) {
  const auto r = law.evaluate(F);
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i)
    for (int J = 0; J < 3; ++J) {
      Eigen::Matrix3d Fp = F, Fm = F;
      Fp(i, J) += h;
      Fm(i, J) -= h;
      const auto rp = law.evaluate(Fp), rm = law.evaluate(Fm);
      // P = ∂W/∂F
      EXPECT_NEAR((rp.energy - rm.energy) / (2 * h), r.first_piola(i, J), 1e-6 * scale);
      // A = ∂P/∂F, column (i, J)
      for (int k = 0; k < 3; ++k)
        for (int L = 0; L < 3; ++L)
          EXPECT_NEAR((rp.first_piola(k, L) - rm.first_piola(k, L)) / (2 * h), r.tangent(3 * k + L, 3 * i + J), 1e-6 * scale);
    }
  // major symmetry of a hyperelastic tangent
  EXPECT_LT((r.tangent - r.tangent.transpose()).norm(), 1e-9 * scale);
}

}  // namespace

TEST(Materials, LameParametersOfPa2200) {
  const auto l = ff::lame_parameters(1.42e9, 0.4);
  EXPECT_NEAR(l.mu, 1.42e9 / 2.8, 1e-3);
  EXPECT_NEAR(l.lambda, 1.42e9 * 0.4 / (1.4 * 0.2), 1e-3);
}

TEST(Materials, NeoHookeanStressAndTangentMatchFiniteDifferences) {
  const ff::NeoHookean law(ff::lame_parameters(1.0, 0.3));
  std::mt19937_64 gen(3);
  for (int t = 0; t < 5; ++t) check_derivatives(law, random_gradient(gen, 0.3), 1.0);
}

TEST(Materials, StVenantKirchhoffStressAndTangentMatchFiniteDifferences) {
  const ff::StVenantKirchhoff law(ff::lame_parameters(1.0, 0.3));
  std::mt19937_64 gen(4);
  for (int t = 0; t < 5; ++t) check_derivatives(law, random_gradient(gen, 0.3), 1.0);
}

TEST(Materials, RestStateIsStressFreeAndRigidRotationsCostNothing) {
  const ff::NeoHookean nh(ff::lame_parameters(1.0, 0.45));
  const ff::StVenantKirchhoff svk(ff::lame_parameters(1.0, 0.45));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (const Eigen::Matrix3d& F : {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), Eigen::Matrix3d(R)}) {
    EXPECT_NEAR(nh.evaluate(F).energy, 0.0, 1e-14);
    EXPECT_NEAR(svk.evaluate(F).energy, 0.0, 1e-14);
    EXPECT_LT(nh.evaluate(F).first_piola.norm(), 1e-14);
    EXPECT_LT(svk.evaluate(F).first_piola.norm(), 1e-14);
  }
}

TEST(Materials, SmallStrainLimitIsLinearElasticity) {
  // uniaxial strain ε: σ_xx = (λ + 2μ) ε for both laws to first order
  const auto l = ff::lame_parameters(2.0, 0.3);
  const ff::NeoHookean nh(l);
  const ff::StVenantKirchhoff svk(l);
  const double eps = 1e-7;
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 0) += eps;
  EXPECT_NEAR(nh.evaluate(F).first_piola(0, 0) / eps, l.lambda + 2 * l.mu, 1e-5);
  EXPECT_NEAR(svk.evaluate(F).first_piola(0, 0) / eps, l.lambda + 2 * l.mu, 1e-5);
  EXPECT_NEAR(nh.evaluate(F).first_piola(1, 1) / eps, l.lambda, 1e-5);
}

TEST(Materials, InvertedElementHasInfiniteEnergy) {
  const ff::NeoHookean nh(ff::lame_parameters(1.0, 0.3));
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(2, 2) = -0.1;
  EXPECT_TRUE(std::isinf(nh.evaluate(F).energy));
}

TEST(Materials, RejectsImpossibleConstants) {
  EXPECT_THROW((void)ff::lame_parameters(0.0, 0.3), std::invalid_argument);
  EXPECT_THROW((void)ff::lame_parameters(1.0, 0.5), std::invalid_argument);
  try {
    (void)ff::lame_parameters(1e9, -1.0);
    FAIL() << "a Poisson ratio of -1 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "material.poisson_ratio: -1 is not valid; expected a value in (-1, 0.5)");
  }
}

TEST(Materials, NeoHookeanPlaneStressInClosedFormEqualsTheCondensedThreeDimensionalLaw) {
  // the 2×2 closed form against MaterialLaw's generic path (Newton on evaluate() for F_33, then
  // the 9×9 tangent condensed), at strains up to 30 % and a compressed state; Poisson ratios
  // from auxetic (λ < 0) through ν = 0 (λ = 0, no out-of-plane strain) to nearly incompressible,
  // across the series start of the out-of-plane stretch (|J₂ − 1| ≤ 0.2) and beyond it
  for (const double nu : {0.4, -0.3, 0.0, 0.2, 0.49}) {
    SCOPED_TRACE("nu " + std::to_string(nu));
    const ff::NeoHookean law(ff::lame_parameters(1.42e9, nu));
    std::mt19937_64 gen(7);
    for (int t = 0; t < 30; ++t) {
      const Eigen::Matrix2d F = random_gradient(gen, t < 10 ? 0.01 : t < 20 ? 0.05 : 0.3).topLeftCorner<2, 2>();
      const ff::PlaneResponse fast = law.plane_stress(F);
      const ff::PlaneResponse generic = law.ff::MaterialLaw::plane_stress(F);
      EXPECT_NEAR(fast.stretch_33, generic.stretch_33, 1e-14);
      EXPECT_NEAR(fast.energy, generic.energy, 1e-12 * std::abs(generic.energy));
      EXPECT_LT((fast.first_piola - generic.first_piola).norm(), 1e-12 * generic.first_piola.norm());
      EXPECT_LT((fast.tangent - generic.tangent).norm(), 1e-12 * generic.tangent.norm());
      EXPECT_EQ(fast.tangent, fast.tangent.transpose());  // symmetric to the bit: CHOLMOD reads one triangle
    }
    // an inverted gradient: infinite energy, as evaluate()
    Eigen::Matrix2d inverted = Eigen::Matrix2d::Identity();
    inverted(0, 0) = -0.5;
    EXPECT_TRUE(std::isinf(law.plane_stress(inverted).energy));
  }
}
