// Prony series, their fit, and the viscoelastic hinge integrated with SUNDIALS IDA.
#include "fem/hinge_viscoelastic.hpp"
#include "fem/material/neo_hookean.hpp"
#include "fem/material/prony.hpp"
#include "mesh/hinge_geometry.hpp"
#include "reduction/viscoelastic_hinge.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ff = flexgrip::fem;
namespace fr = flexgrip::reduction;

TEST(Creep, IdaRelaxationIsTheStiffnessTimesThePronyFunction) {
  const auto s = ff::assumed_pa2200_series();
  const double k0 = 0.13, angle = 0.2;
  const auto times = fr::log_times(0.1, 1e5, 31);
  const auto c = fr::hinge_relaxation(k0, s, angle, times);
  ASSERT_EQ(c.values.size(), times.size());
  for (std::size_t k = 0; k < times.size(); ++k) EXPECT_NEAR(c.values[k] / (k0 * angle * s.relaxation(times[k])), 1.0, 1e-6) << times[k];
  EXPECT_GT(c.steps, 10);
}

TEST(Creep, IdaCreepOfAStandardLinearSolidMatchesItsClosedForm) {
  // one Prony term: θ(t) = M/K∞ − (M/K∞ − M/K0)·exp(−t/τ_c), τ_c = τ·K0/K∞
  const ff::PronySeries s{{50.0}, {0.3}};
  const double k0 = 0.1, M = 0.02, kinf = 0.07, tau_c = 50.0 / 0.7;
  const auto times = fr::log_times(0.1, 1e4, 25);
  const auto c = fr::hinge_creep(k0, s, M, times);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double exact = M / kinf - (M / kinf - M / k0) * std::exp(-times[k] / tau_c);
    EXPECT_NEAR(c.values[k] / exact, 1.0, 1e-6) << times[k];
  }
}

TEST(Creep, ManyTermCreepRunsFromTheGlassyToTheLongTermCompliance) {
  const auto s = ff::assumed_pa2200_series();
  const double k0 = 0.13, M = 0.01;
  const auto c = fr::hinge_creep(k0, s, M, {1e-4, 1.0, 100.0, 1e4, 1e7});
  EXPECT_NEAR(c.values.front(), M / k0, 1e-4 * M / k0);
  EXPECT_NEAR(c.values.back(), M / (k0 * s.long_term()), 1e-6 * M / k0);
  for (std::size_t k = 1; k < c.values.size(); ++k) EXPECT_GT(c.values[k], c.values[k - 1]);
}

TEST(Creep, FitRecoversAKnownSeriesFromNoisyData) {
  const ff::PronySeries truth{{1.0, 10.0, 100.0, 1000.0}, {0.10, 0.05, 0.15, 0.08}};
  const double E0 = 1.6e9;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.001 * E0);
  std::vector<double> t = fr::log_times(0.1, 1e4, 60), E;
  for (double ti : t) E.push_back(E0 * truth.relaxation(ti) + noise(rng));
  const auto f = ff::fit_relaxation(t, E);
  EXPECT_NEAR(f.series.long_term(), truth.long_term(), 0.01);
  EXPECT_NEAR(f.instantaneous / E0, 1.0, 0.01);
  // every decade's weight within 0.02, and the curve within 3× the noise
  for (std::size_t i = 0; i < truth.times.size(); ++i) {
    double w = 0.0;
    for (std::size_t j = 0; j < f.series.times.size(); ++j)
      if (std::abs(std::log10(f.series.times[j] / truth.times[i])) < 0.01) w = f.series.weights[j];
    EXPECT_NEAR(w, truth.weights[i], 0.02) << "τ = " << truth.times[i];
  }
  EXPECT_LT(f.rms_residual, 1.5 * 0.001 * E0);
}

TEST(Creep, TheFitDoesNotDependOnTheUnitOfTheData) {
  // the same curve in GPa and in Pa (and at 1e90, where the unscaled squares overflowed to a NaN
  // fit): the same weights, E0 and residual in proportion
  const ff::PronySeries truth{{1.0, 10.0, 100.0}, {0.1, 0.2, 0.05}};
  const std::vector<double> t = fr::log_times(0.1, 1e3, 30);
  auto fitted = [&](double scale) {
    std::vector<double> E;
    for (double ti : t) E.push_back(scale * 1.6 * truth.relaxation(ti) * (1.0 + 1e-3 * std::sin(7 * ti)));
    return ff::fit_relaxation(t, E, 2);
  };
  const auto gpa = fitted(1.0);
  for (const double scale : {1e9, 1e90}) {
    const auto f = fitted(scale);
    ASSERT_EQ(f.series.weights.size(), gpa.series.weights.size()) << scale;
    for (std::size_t i = 0; i < gpa.series.weights.size(); ++i) EXPECT_NEAR(f.series.weights[i], gpa.series.weights[i], 1e-12) << scale;
    EXPECT_NEAR(f.instantaneous / scale, gpa.instantaneous, 1e-12 * gpa.instantaneous) << scale;
    EXPECT_NEAR(f.rms_residual / scale, gpa.rms_residual, 1e-9 * gpa.rms_residual + 1e-300) << scale;
  }
  try {
    (void)ff::fit_relaxation({1.0, 2.0, 3.0}, {2e190, 1e9, 0.9e9});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "relaxation data row 1: value 2e+190 is not valid; expected 1e-100..1e100 in the data's unit");
  }
  try {
    (void)ff::fit_relaxation({1e-9, 1.0, 1e9}, {3.0, 2.0, 1.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "relaxation data: times 1e-09 s to 1e+09 s span 18 decades; expected at most 16");
  }
}

TEST(Creep, InterconversionOfAStandardLinearSolidIsExact) {
  // J(t) = J0 + J1(1 − e^{−t/λ}) ⇔ E(t) = E∞ + (E0 − E∞) e^{−t/τ}, E0 = 1/J0, E∞ = 1/(J0 + J1),
  // τ = λ·J0/(J0 + J1)
  const double J0 = 2.0, J1 = 0.5, lambda = 40.0;
  double E0 = 0.0;
  const auto s = ff::relaxation_from_creep(J0, {lambda}, {J1}, E0);
  ASSERT_EQ(s.times.size(), 1u);
  EXPECT_NEAR(E0, 0.5, 1e-15);
  EXPECT_NEAR(s.times[0], lambda * J0 / (J0 + J1), 1e-9);
  EXPECT_NEAR(s.long_term(), J0 / (J0 + J1), 1e-12);
}

TEST(Creep, CreepFitRecoversAKnownRelaxationSeriesFromNoisyCreepData) {
  // synthetic creep: the IDA hinge under a held moment (θ/M is the compliance), 0.1 % noise
  const ff::PronySeries truth{{1.0, 10.0, 100.0, 1000.0}, {0.10, 0.05, 0.15, 0.08}};
  const double k0 = 0.13, M = 0.01;
  const auto t = fr::log_times(0.1, 1e4, 60);
  const auto c = fr::hinge_creep(k0, truth, M, t);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.001);
  std::vector<double> J;
  for (double v : c.values) J.push_back(v / M * (1.0 + noise(rng)));
  const auto f = ff::fit_creep(t, J);
  EXPECT_NEAR(f.instantaneous / k0, 1.0, 0.01);
  EXPECT_NEAR(f.series.long_term(), truth.long_term(), 0.01);
  double worst = 0.0;  // the relaxation function over the data's span
  for (double ti : fr::log_times(0.1, 1e4, 41)) worst = std::max(worst, std::abs(f.series.relaxation(ti) - truth.relaxation(ti)));
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(f.rms_residual, 1.5 * 0.001 * (M / (k0 * truth.long_term())) / M);
  EXPECT_NO_THROW(f.series.validate("creep"));
}

TEST(Creep, CreepFitRejectsFallingData) {
  try {
    (void)ff::fit_creep({1.0, 2.0, 3.0, 4.0}, {10.0, 9.0, 8.0, 7.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "creep data row 2: value 9 falls below the earlier 10; a creep curve must not decrease (is this relaxation data?)");
  }
}

namespace {
const auto pa2200_law = std::make_shared<ff::NeoHookean>(ff::lame_parameters(1.42e9, 0.4));
}  // namespace

TEST(Creep, FemAndIdaAgreeOnAHingeRelaxationCurve) {
  const auto s = ff::assumed_pa2200_series();
  const auto times = fr::log_times(0.1, 1e5, 13);
  const double angle = 0.02;
  const auto fe = ff::hinge_time_response<2>(flexgrip::mesh::thesis_hinges()[0], pa2200_law, s, ff::HeldQuantity::angle, angle, times);
  const auto ida = fr::hinge_relaxation(fe.instantaneous_moment / angle, s, angle, times);
  for (std::size_t k = 0; k < times.size(); ++k) EXPECT_NEAR(fe.moments[k] / ida.values[k], 1.0, 1e-6) << times[k] << " s";
}

TEST(Creep, FemAndIdaAgreeOnAHingeCreepCurve) {
  // held moment, small angle (0.9°): the FEM's adaptive steps against IDA's BDF on the reduced
  // spring with the FEM's instantaneous stiffness
  const auto s = ff::assumed_pa2200_series();
  const auto times = fr::log_times(0.1, 1e5, 13);
  const double M = 2e-3;
  const auto fe = ff::hinge_time_response<2>(flexgrip::mesh::thesis_hinges()[0], pa2200_law, s, ff::HeldQuantity::moment, M, times);
  ASSERT_TRUE(fe.converged) << fe.message;
  const auto ida = fr::hinge_creep(M / fe.instantaneous_angle, s, M, times);
  for (std::size_t k = 0; k < times.size(); ++k) EXPECT_NEAR(fe.angles[k] / ida.values[k], 1.0, 2e-4) << times[k] << " s";
  EXPECT_NEAR(fe.angles.back() / fe.instantaneous_angle, 1.0 / s.long_term(), 0.01);  // nearly fully crept at 1e5 s
}

TEST(Creep, SpringsFittedFromTheFemRelaxationRecoverTheMaterialSeries) {
  const auto hinges = flexgrip::mesh::thesis_hinges();
  const auto s = ff::assumed_pa2200_series();
  const auto springs = fr::fem_viscoelastic_springs({hinges[0], hinges[3]}, pa2200_law, s);
  ASSERT_EQ(springs.size(), 2u);
  for (const auto& sp : springs) {
    EXPECT_NEAR(sp.k0 / sp.fem_instantaneous, 1.0, 1e-3) << "hinge " << sp.id;
    EXPECT_LT(sp.rms_residual, 1e-4 * sp.k0);
    for (double t : fr::log_times(0.1, 1e5, 25)) EXPECT_NEAR(sp.series.relaxation(t), s.relaxation(t), 2e-3) << t << " s";
  }
  EXPECT_NE(springs[0].k0, springs[1].k0);  // each hinge its own fit
}

TEST(Creep, BadSeriesAndDataAreRejectedNamingTheEntry) {
  ff::PronySeries s{{1.0, -10.0}, {0.1, 0.2}};
  try {
    s.validate("creep.prony");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "creep.prony.times[1]: -10 s is not valid; relaxation times must be > 0 s");
  }
  s = {{1.0, 10.0}, {0.1, -0.2}};
  EXPECT_THROW(s.validate("creep.prony"), std::invalid_argument);
  s = {{1.0, 10.0}, {0.6, 0.4}};
  try {
    s.validate("creep.prony");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("they sum to 1"), std::string::npos) << e.what();
  }
  try {
    (void)ff::fit_relaxation({1.0, 2.0, 1.5, 4.0}, {10.0, 9.0, 8.0, 7.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "relaxation data row 3: time 1.5 s does not increase (previous 2 s); times must increase");
  }
  EXPECT_THROW((void)ff::fit_relaxation({1.0, 2.0, 3.0, 4.0}, {10.0, 9.0, 12.0, 7.0}), std::invalid_argument);  // rises: creep data?
  EXPECT_THROW((void)fr::hinge_relaxation(0.1, ff::PronySeries{{1.0}, {1.2}}, 0.1, {1.0}), std::invalid_argument);
}

#include "blm/thesis_dataset.hpp"
#include "mesh/hinge_geometry.hpp"
#include "reduction/gripper_hold.hpp"
#include "reduction/thesis_gripper.hpp"

namespace {
const fr::Mechanism& gripper() {
  static const fr::Mechanism m = fr::thesis_gripper(fr::fem_hinge_models(flexgrip::mesh::thesis_hinges(), 1.42e9, 0.4, 2));
  return m;
}
}  // namespace

TEST(GripperHold, StartsAsTheElasticGraspAndEndsAsTheRelaxedOne) {
  // the quasi-linear split is exact at t = 0⁺ with or without the hinges' load dependence: the
  // arms relax the rotational spring U'(θ), and the load dependence is the centre path's coupling
  // to the force, geometry that stays elastic (before issue 32 the ΔK(N) term made t = 0⁺ differ
  // from the elastic grasp by 2–4 %)
  const auto d = flexgrip::blm::thesis_dataset();
  const auto s = ff::assumed_pa2200_series();
  for (const bool load : {false, true}) {
    auto m = gripper();
    m.load_dependence = load;
    const auto hold = fr::hold_grasp(m, s, d.x_bar, d.u_bar, fr::HoldMode::force, {10.0, 3600.0, 1e5, 1e8});
    ASSERT_EQ(hold.states.size(), 5u);
    const auto elastic = fr::solve_equilibrium(m, d.x_bar, d.u_bar);
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(hold.states[0].contact_forces(i), elastic.contact_forces(i), 1e-6) << load << " " << i;
    // t → ∞: the equilibrium of the gripper whose hinges have relaxed to g∞ (the arms are empty)
    const auto relaxed = fr::solve_equilibrium(fr::relaxed(m, s.long_term()), d.x_bar, d.u_bar);
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(hold.states.back().contact_forces(i), relaxed.contact_forces(i), 1e-5) << load << " " << i;
    // the hinges' opening moments relax: the proximal contacts gain force over time
    EXPECT_GT(hold.states[3].contact_forces(0), hold.states[0].contact_forces(0)) << load;
  }
}

TEST(GripperHold, AtHeldActuatorPositionTheActuatorForceRelaxesInstead) {
  auto m = gripper();
  m.load_dependence = false;
  const auto d = flexgrip::blm::thesis_dataset();
  const auto s = ff::assumed_pa2200_series();
  const auto hold = fr::hold_grasp(m, s, d.x_bar, d.u_bar, fr::HoldMode::position, {10.0, 3600.0});
  EXPECT_NEAR(hold.states[0].actuator_force, 20.0, 1e-3);
  // the hinges resist the closed pose less and less: the slider needs less force to stay put
  EXPECT_LT(hold.states.back().actuator_force, hold.states[0].actuator_force);
  EXPECT_THROW((void)fr::hold_grasp(m, s, d.x_bar, d.u_bar, fr::HoldMode::force, {10.0, 5.0}), std::invalid_argument);
}

TEST(GripperHold, SparseKluAndDenseLuGiveTheSameHold) {
  // IDA's Newton systems through the fixed-pattern CSC Jacobian and KLU, or dense LU
  const auto d = flexgrip::blm::thesis_dataset();
  const auto s = ff::assumed_pa2200_series();
  const auto klu = fr::hold_grasp(gripper(), s, d.x_bar, d.u_bar, fr::HoldMode::force, {60.0, 1e5}, fr::HoldLinearSolver::klu);
  const auto dense = fr::hold_grasp(gripper(), s, d.x_bar, d.u_bar, fr::HoldMode::force, {60.0, 1e5}, fr::HoldLinearSolver::dense);
  ASSERT_EQ(klu.states.size(), dense.states.size());
  // the two factorisations differ in round-off only, which IDA's error control (rtol 1e-6) carries
  // into its step choices: the holds agree to 1e-8 of each force, 100× inside that tolerance
  for (std::size_t k = 0; k < klu.states.size(); ++k)
    for (int i = 0; i < 5; ++i)
      EXPECT_NEAR(klu.states[k].contact_forces(i), dense.states[k].contact_forces(i), 1e-8 * std::abs(dense.states[k].contact_forces(i)))
          << k << " " << i;
  const int n = static_cast<int>(gripper().unknowns() + gripper().hinges.size() * s.times.size());
  EXPECT_EQ(dense.jacobian_nonzeros, n * n);
  EXPECT_LT(klu.jacobian_nonzeros, n * n / 5);  // 1846 of 11236 stored
}
