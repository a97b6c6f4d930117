// The gripper's PRBM: equilibrium, its exact linearisation into the BLM, symmetry identities,
// contact changes and bad input (docs/gripper-model.md).
#include "blm/input_error.hpp"
#include "blm/thesis_dataset.hpp"
#include "fem/material/neo_hookean.hpp"
#include "mesh/hinge_geometry.hpp"
#include "reduction/blm_validation.hpp"
#include "reduction/mechanism_elements.hpp"
#include "reduction/planar_mechanism.hpp"
#include "reduction/pull_out.hpp"
#include "reduction/thesis_gripper.hpp"
#include "tests/reduction/thesis_prbm.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fr = flexgrip::reduction;
namespace fb = flexgrip::blm;

namespace {

using flexgrip::test_support::gripper;
using flexgrip::test_support::nominal;
using flexgrip::test_support::tight;
using flexgrip::test_support::u_bar;
using flexgrip::test_support::x_bar;

/// max |a − b| / max |b|
double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff(); }

}  // namespace

// Tests named PrbmCalibration check the targets the reconstruction's free geometry and contact
// stiffness were chosen to meet (docs/gripper-model.md, "Calibration targets and independent
// checks"): they show the calibration still holds, not that the model reproduces the thesis.
// The Prbm tests check what follows independently: symmetry, derivatives, limits, closed loop.

TEST(PrbmCalibration, NominalForcesWithinOneAndAHalfOfTheThesisAppendixC) {
  const auto& e = nominal();
  ASSERT_TRUE(e.converged) << e.message;
  const double thesis[5] = {8.042, 2.763, 8.042, 2.763, 1.073};
  for (int i = 0; i < 5; ++i) {
    EXPECT_GT(e.contact_forces(i) / thesis[i], 1.0 / 1.5) << "contact " << i + 1;
    EXPECT_LT(e.contact_forces(i) / thesis[i], 1.5) << "contact " << i + 1;
  }
}

TEST(Prbm, NominalGraspEngagesAllFiveContactsMirrorSymmetrically) {
  const auto& e = nominal();
  ASSERT_TRUE(e.converged) << e.message;
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(e.in_contact[static_cast<std::size_t>(i)]) << "contact " << i + 1;
  // mirror symmetry of the nominal grasp
  EXPECT_NEAR(e.contact_forces(0), e.contact_forces(2), 1e-9);
  EXPECT_NEAR(e.contact_forces(1), e.contact_forces(3), 1e-9);
  // the actuation links share the actuator force (their vertical components carry it all)
  EXPECT_NEAR(e.sensor_readings(1), e.sensor_readings(2), 1e-9);
  EXPECT_NEAR(e.sensor_readings(3), -e.sensor_readings(5), 1e-12);
  EXPECT_NEAR(e.sensor_readings(9), -e.contact_forces(4), 1e-12);
}

TEST(Prbm, LinearisationMatchesCentralDifferencesOfFullResolves) {
  const auto b = fr::linearise(gripper(), x_bar(), u_bar(), nominal());
  Eigen::MatrixXd fd_f(5, 15), fd_s(10, 15);
  for (int j = 0; j < 15; ++j) {
    const double h = j < 12 ? 1e-5 : 1e-2;
    fb::ParamVector xp = x_bar(), xm = x_bar();
    fb::InputVector up = u_bar(), um = u_bar();
    if (j < 12) {
      xp(j) += h;
      xm(j) -= h;
    } else {
      up(j - 12) += h;
      um(j - 12) -= h;
    }
    const auto ep = fr::solve_equilibrium(gripper(), xp, up, &nominal(), nullptr, nullptr, tight());
    const auto em = fr::solve_equilibrium(gripper(), xm, um, &nominal(), nullptr, nullptr, tight());
    ASSERT_TRUE(ep.converged && em.converged);
    fd_f.col(j) = (ep.contact_forces - em.contact_forces) / (2 * h);
    fd_s.col(j) = (ep.sensor_readings - em.sensor_readings) / (2 * h);
  }
  EXPECT_LT(relative(b.J_f, fd_f.leftCols(12)), 1e-4);
  EXPECT_LT(relative(b.L_f, fd_f.rightCols(3)), 1e-4);
  EXPECT_LT(relative(b.J_z, fd_s.leftCols(12)), 1e-4);
  // the bi-linear term: central difference of the exact J_f in f_a
  const double h = 0.05;
  fb::InputVector up = u_bar(), um = u_bar();
  up(2) += h;
  um(2) -= h;
  const auto bp =
      fr::linearise(gripper(), x_bar(), up, fr::solve_equilibrium(gripper(), x_bar(), up, &nominal(), nullptr, nullptr, tight()));
  const auto bm =
      fr::linearise(gripper(), x_bar(), um, fr::solve_equilibrium(gripper(), x_bar(), um, &nominal(), nullptr, nullptr, tight()));
  EXPECT_LT(relative(b.H_f, (bp.J_f - bm.J_f) / (2 * h)), 1e-4);
  EXPECT_GT(b.H_f.cwiseAbs().maxCoeff(), 1.0);  // and it is not negligible (1/m)
}

TEST(Prbm, RegeneratedMatricesAreMirrorSymmetric) {
  const auto b = fr::linearise(gripper(), x_bar(), u_bar(), nominal());
  const fb::ParamMatrix M = fb::mirror_params();
  const fb::ForceMatrix P = fb::mirror_contacts();
  // f(Mx, Du) = P f(x, u): J_f = P J_f M, H_f = P H_f M, L_f = P L_f D
  EXPECT_LT(relative(P * b.J_f * M, b.J_f), 1e-9);
  EXPECT_LT(relative(P * b.H_f * M, b.H_f), 1e-9);
  const Eigen::Matrix3d D = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  EXPECT_LT(relative(P * b.L_f * D, b.L_f), 1e-9);
  // sensors: 2↔3, 8↔9 swap; encoders 4↔6, 5↔7 swap and change sign; 1 and 10 stay
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(10, 10);
  S(0, 0) = S(9, 9) = 1;
  S(1, 2) = S(2, 1) = S(7, 8) = S(8, 7) = 1;
  S(3, 5) = S(5, 3) = S(4, 6) = S(6, 4) = -1;
  EXPECT_LT(relative(S * b.J_z * M, b.J_z), 1e-9);
}

TEST(Prbm, MovingTheCentreEqualsMovingEveryCircle) {
  // x_o enters through the circle centres x_o + x_i and as the pivot of the object's rotation:
  // ∂/∂x_o = Σ_i ∂/∂x_i up to the rotation, whose support is stiff (thesis Appendix C satisfies
  // the identity exactly: its object does not turn). Vertically the nominal grasp is symmetric
  // and the identity is exact; horizontally the defect falls as 1/(rotational support).
  auto defect = [&](double rotation_support, int c) {
    auto m = gripper();
    m.object_rotation_support = rotation_support;
    const auto e = fr::solve_equilibrium(m, x_bar(), u_bar(), nullptr, nullptr, nullptr, tight());
    const auto b = fr::linearise(m, x_bar(), u_bar(), e);
    Eigen::VectorXd sum_f = Eigen::VectorXd::Zero(5);
    for (int i = 0; i < 5; ++i) sum_f += b.J_f.col(2 + 2 * i + c);
    return (b.J_f.col(c) - sum_f).cwiseAbs().maxCoeff() / b.J_f.cwiseAbs().maxCoeff();
  };
  EXPECT_LT(defect(1e3, 1), 1e-10);
  const double d3 = defect(1e3, 0), d4 = defect(1e4, 0);
  EXPECT_LT(d3, 1e-6);
  EXPECT_NEAR(d4 / d3, 0.1, 0.02);
  // the flat palm makes x_5 irrelevant
  const auto b = fr::linearise(gripper(), x_bar(), u_bar(), nominal());
  EXPECT_LT(b.J_f.col(10).cwiseAbs().maxCoeff(), 1e-5 * b.J_f.cwiseAbs().maxCoeff());
}

TEST(Prbm, PalmContactAppearsWithActuatorForceAndOpensUnderPullOut) {
  const fb::ParamVector xb = x_bar();
  const fb::InputVector ub = u_bar();
  fb::InputVector u = u_bar();
  u(2) = 5.0;  // the fingers touch from 4.3 N, the palm from 5.9 N
  const auto low = fr::solve_equilibrium(gripper(), x_bar(), u, &nominal(), &xb, &ub);
  ASSERT_TRUE(low.converged) << low.message;
  EXPECT_FALSE(low.in_contact[4]);
  EXPECT_TRUE(low.in_contact[0] && low.in_contact[2]);
  u(2) = 30.0;
  const auto high = fr::solve_equilibrium(gripper(), x_bar(), u, &nominal(), &xb, &ub);
  ASSERT_TRUE(high.converged);
  EXPECT_TRUE(high.in_contact[4]);
  EXPECT_GT(high.contact_forces(4), nominal().contact_forces(4));
  // a pull-out force beyond the palm force lifts the object off the palm, the fingers hold it
  u = u_bar();
  u(1) = 4.0 * nominal().contact_forces(4);
  const auto pulled = fr::solve_equilibrium(gripper(), x_bar(), u, &nominal(), &xb, &ub);
  ASSERT_TRUE(pulled.converged);
  EXPECT_FALSE(pulled.in_contact[4]);
  EXPECT_TRUE(pulled.in_contact[1] && pulled.in_contact[3]);
  // a sideways load loads one finger and unloads the other
  u = u_bar();
  u(0) = 1.0;
  const auto side = fr::solve_equilibrium(gripper(), x_bar(), u, &nominal(), &xb, &ub);
  EXPECT_GT(side.contact_forces(0), side.contact_forces(2));
}

TEST(Prbm, BadMechanismsAreRejectedNamingTheField) {
  auto m = gripper();
  EXPECT_THROW((void)m.body_index("thumb"), fb::InputError);
  try {
    (void)m.hinge_index("left knee");
    FAIL();
  } catch (const fb::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the hinges are left base–proximal"), std::string::npos) << e.what();
  }
  // a body no element holds: under-constrained
  m.bodies.push_back({"loose", Eigen::Vector2d::Zero()});
  try {
    m.validate();
    FAIL();
  } catch (const fb::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "body loose: no hinge or guide is not valid; every body but the object needs a hinge or a guide (the mechanism is "
              "under-constrained)");
  }
  m = gripper();
  m.hinges[0].model.k0 = -1.0;
  EXPECT_THROW(m.validate(), fb::InputError);
  m = gripper();
  m.contacts[2].circle = 7;
  EXPECT_THROW(m.validate(), fb::InputError);
}

TEST(Prbm, NonFiniteInputReportsInsteadOfSolving) {
  fb::ParamVector x = x_bar();
  x(3) = std::nan("");
  const auto e = fr::solve_equilibrium(gripper(), x, u_bar());
  EXPECT_FALSE(e.converged);
  EXPECT_EQ(e.message, "object parameters or inputs are not finite");
  EXPECT_TRUE(e.contact_forces.allFinite());
}

const fr::BlmComparison& fig11() {
  // thesis Fig. 11: 180 objects (σ = 1 mm) at actuator forces 60–120 % of ū
  static const auto c = fr::compare_blm_with_prbm(gripper(), fr::linearise(gripper(), x_bar(), u_bar(), nominal()), nominal());
  return c;
}

TEST(PrbmCalibration, Fig11MeanBilinearErrorUnderFivePercentWithTheChosenContactStiffness) {
  // 3 N/mm was chosen for this (10 N/mm gives 21 % on the palm) and for about 20 samples losing it
  const auto& c = fig11();
  EXPECT_GT(c.kept_all, 120);
  for (int i = 0; i < 5; ++i) EXPECT_LT(c.errors[static_cast<std::size_t>(i)].mean_bilinear, 0.05) << "contact " << i + 1;
}

TEST(Prbm, BilinearModelBeatsTheLinearOneOnSampledObjects) {
  const auto& c = fig11();
  EXPECT_EQ(c.failed, 0);
  EXPECT_EQ(c.kept_all + c.lost_contact, 180);
  double linear = 0.0, bilinear = 0.0;
  for (int i = 0; i < 5; ++i) {
    linear += c.errors[static_cast<std::size_t>(i)].mean_linear;
    bilinear += c.errors[static_cast<std::size_t>(i)].mean_bilinear;
  }
  EXPECT_LT(bilinear, linear);  // the bi-linear term earns its place
}

TEST(HingeModelFromFem, FitReproducesTheFemCurveAndLoadSlope) {
  flexgrip::fem::HingeAnalysisOptions o;
  o.axial_loads = {-1.0, 1.0};
  o.support_angles = {0.0};
  const auto law = std::make_shared<flexgrip::fem::NeoHookean>(flexgrip::fem::lame_parameters(1.42e9, 0.4));
  const auto r = flexgrip::fem::analyse_hinge_2d(flexgrip::mesh::thesis_hinges()[0], law, 1.42e9, 0.4, o);
  const auto m = fr::hinge_model_from_fem(r);
  EXPECT_DOUBLE_EQ(m.k0, r.small_angle_stiffness);
  for (const auto& p : r.curve) {
    EXPECT_NEAR(m.moment(p.angle), p.moment, 2e-3 * std::abs(r.curve.back().moment)) << p.angle;
    EXPECT_NEAR((m.centre_path(p.angle) - p.translation).norm(), 0.0, 0.02 * r.curve.back().centre_shift);
  }
  EXPECT_NEAR(m.dk_dn, (r.axial[1].stiffness - r.axial[0].stiffness) / 2.0, 1e-15);
  // the mirrored model is the same hinge seen from the other side
  const auto mm = fr::mirrored(m);
  EXPECT_NEAR(mm.moment(0.2), -m.moment(-0.2), 1e-15);
  auto missing = r;
  missing.support.clear();
  EXPECT_THROW((void)fr::hinge_model_from_fem(missing), std::invalid_argument);
}

TEST(Prbm, FrictionIsAnOptionThatDelaysThePalmRelease) {
  // frictionless: the palm lets go when the pull-out force has taken its nominal force,
  // about f̄_5 / |∂f_5/∂f_e,y|
  const auto b = fr::linearise(gripper(), x_bar(), u_bar(), nominal());
  const double frictionless = fr::palm_release_force(gripper(), x_bar(), u_bar(), nominal());
  EXPECT_NEAR(frictionless, b.f_bar(4) / std::abs(b.L_f(4, 1)), 0.25 * frictionless);
  // a vanishing coefficient goes through the frictional (residual, LU) solver to the same state
  auto m = gripper();
  m.friction = 1e-9;
  const auto e = fr::solve_equilibrium(m, x_bar(), u_bar(), nullptr, nullptr, nullptr, tight());
  ASSERT_TRUE(e.converged) << e.message;
  EXPECT_LT((e.contact_forces - nominal().contact_forces).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_THROW((void)fr::linearise(m, x_bar(), u_bar(), e), flexgrip::InputError);
  // μ = 0.3 holds the object on the palm to a larger pull-out force
  m.friction = 0.3;
  const auto f = fr::solve_equilibrium(m, x_bar(), u_bar());
  ASSERT_TRUE(f.converged) << f.message;
  EXPECT_GT(fr::palm_release_force(m, x_bar(), u_bar(), f), 1.5 * frictionless);
  m.friction = -0.1;
  EXPECT_THROW(m.validate(), fb::InputError);
}

TEST(Prbm, ASolveThatCannotConvergeReportsHowFarItGot) {
  fr::SolveOptions o;
  o.max_iterations = 1;  // far too few for a 30 N step from the reference pose
  o.max_load_steps = 3;
  auto m = gripper();
  m.initial_state.resize(0);
  fb::InputVector u = u_bar();
  u(2) = 30.0;
  const auto e = fr::solve_equilibrium(m, x_bar(), u, nullptr, nullptr, nullptr, o);
  EXPECT_FALSE(e.converged);
  EXPECT_EQ(e.message.rfind("no equilibrium found: continuation reached ", 0), 0u) << e.message;
  EXPECT_NE(e.message.find("after 3 steps"), std::string::npos) << e.message;
  EXPECT_TRUE(e.contact_forces.allFinite());
  EXPECT_TRUE(e.sensor_readings.allFinite());
}

namespace {

/// A circle of radius 10 mm resting on the ground's surface (normal +y), pressed down by f_e,y
/// and pushed along it by f_e,x, held by the object support spring (200 N/m) and by one contact
/// (3 N/mm normal, the same tangentially) with friction; a guided slider that nothing loads.
fr::Mechanism block_on_ground() {
  fr::Mechanism m;
  m.bodies = {{"ground", Eigen::Vector2d::Zero()}, {"slider", Eigen::Vector2d(0.0, 0.1)}, {"object", Eigen::Vector2d(0.0, 0.01)}};
  fr::Guide g;
  g.body_a = 0;
  g.body_b = 1;
  g.point = Eigen::Vector2d(0.0, 0.1);
  g.stiffness_along = 1e3;
  m.guides = {g};
  fr::Contact c;
  c.name = "floor";
  c.body = 0;
  c.point = Eigen::Vector2d::Zero();
  c.normal = Eigen::Vector2d::UnitY();
  c.circle = 0;
  c.radius = 0.01;
  c.stiffness = 3000.0;
  m.contacts = {c};
  m.circles = 1;
  m.object = 2;
  m.slider = 1;
  m.object_support = 200.0;
  m.sensors.clear();
  m.validate();
  return m;
}

}  // namespace

TEST(PathFriction, SticksSlidesAndKeepsItsSlipWhenTheLoadReverses) {
  // closed forms: normal force N_c = 5 N · 3000/3200; sticking, the contact and the support share
  // the push as springs in parallel (w = F/3200 N/m); sliding, the contact carries μN_c and the
  // support the rest (w = (F − μN_c)/200); pushed back to 0 from F_max = 1.5 N the contact
  // sticks again, so the object stays w_max − F_max/3200 away — where a stick spring anchored at
  // the reference (the PRBM's [gripper] friction) would have returned it to 0
  const fr::Mechanism m = block_on_ground();
  const fb::ParamVector x = (fb::ParamVector(4) << 0.0, 0.01, 0.0, 0.0).finished();
  const double mu = 0.2, Nc = 5.0 * 3000.0 / 3200.0;
  fb::InputVector u(3);
  u << 0.0, 5.0, 0.0;
  const auto start = fr::solve_equilibrium(m, x, u, nullptr, nullptr, nullptr, tight());
  ASSERT_TRUE(start.converged) << start.message;
  ASSERT_NEAR(start.contact_forces(0), Nc, 1e-9);
  auto history = fr::stick_where_closed(m, x, u, start);
  fr::Equilibrium e = start;
  auto push = [&](double F) {
    u(0) = F;
    e = fr::solve_increment(m, x, u, e, {mu}, history, tight());
    return e.converged;
  };
  const double step = 0.05, F_max = 1.5;
  double w_stick = 0.0;
  for (double F = step; F <= F_max + 1e-12; F += step) {
    ASSERT_TRUE(push(F)) << F << ": " << e.message;
    if (std::abs(F - 0.5) < 1e-9) w_stick = std::abs(e.q(3));
  }
  EXPECT_NEAR(w_stick, 0.5 / 3200.0, 1e-9 * w_stick);
  const double w_max = std::abs(e.q(3));
  EXPECT_NEAR(w_max, (F_max - mu * Nc) / 200.0, 1e-3 * w_max);
  EXPECT_NEAR(e.contact_forces(0), Nc, 1e-6) << "sliding leaves the normal force alone";
  for (double F = F_max - step; F >= -1e-12; F -= step) ASSERT_TRUE(push(std::max(F, 0.0))) << F << ": " << e.message;
  // within the regularisation's extra slip on reversal, 0.1·μN_c/k_t (planar_mechanism.cpp)
  const double w_back = std::abs(e.q(3));
  EXPECT_NEAR(w_back, w_max - F_max / 3200.0, 0.1 * mu * Nc / 3000.0);
  EXPECT_GT(w_back, 0.8 * w_max) << "the slip stays";
  // the stick spring from the reference pose is elastic: no load, no displacement
  fr::Mechanism spring = m;
  spring.friction = mu;
  const auto back = fr::solve_equilibrium(spring, x, u, nullptr, nullptr, nullptr, tight());
  ASSERT_TRUE(back.converged) << back.message;
  EXPECT_LT(std::abs(back.q(3)), 1e-9);
  // without friction the path is elastic too
  auto free_history = fr::stick_where_closed(m, x, u, start);
  fr::Equilibrium f = start;
  for (const double F : {1.0, 0.0}) {
    u(0) = F;
    f = fr::solve_increment(m, x, u, f, {0.0}, free_history, tight());
    ASSERT_TRUE(f.converged) << f.message;
  }
  EXPECT_LT(std::abs(f.q(3)), 1e-9);
}

TEST(PathFriction, WithoutFrictionThePathReleasesThePalmWhereTheDirectSolveDoes) {
  fb::InputVector u0 = u_bar();
  u0(2) = 2.0;
  const auto start = fr::solve_equilibrium(gripper(), x_bar(), u0);
  ASSERT_TRUE(start.converged) << start.message;
  const auto path = fr::palm_release_along_path(gripper(), x_bar(), u_bar(), std::vector<double>(5, 0.0), start, u0);
  ASSERT_TRUE(path.converged) << path.message;
  EXPECT_NEAR(path.release, fr::palm_release_force(gripper(), x_bar(), u_bar(), nominal()), 2e-3);
  // with friction the palm holds longer, and more so the larger μ
  const auto a = fr::palm_release_along_path(gripper(), x_bar(), u_bar(), std::vector<double>(5, 0.1), start, u0);
  const auto b = fr::palm_release_along_path(gripper(), x_bar(), u_bar(), std::vector<double>(5, 0.2), start, u0);
  ASSERT_TRUE(a.converged && b.converged) << a.message << b.message;
  EXPECT_GT(a.release, path.release + 1.0);
  EXPECT_GT(b.release, a.release + 0.5);
}

TEST(PathFriction, TheIncrementsJacobianIsTheDerivativeOfItsResidualWhereContactsStickAndSlide) {
  // the thesis gripper held frictionless at f_a = 8 N, every contact stuck there, then pulled
  // down with μ = 0.209 (Fig. 15's fit) until contacts slide: at each increment's converged state
  // (with the history it started from) ∂R/∂q of increment_residual against central differences
  fb::InputVector u = u_bar();
  u(2) = 8.0;
  u(1) = 0.0;
  const fb::ParamVector x0 = x_bar();
  const fb::InputVector u0 = u_bar();
  const auto start = fr::solve_equilibrium(gripper(), x0, u, &nominal(), &x0, &u0, tight());
  ASSERT_TRUE(start.converged) << start.message;
  const std::vector<double> mu(5, 0.209);
  auto history = fr::stick_where_closed(gripper(), x_bar(), u, start);
  fr::Equilibrium e = start;
  int sticking = 0, sliding = 0;
  for (int k = 1; k <= 8; ++k) {
    u(1) = 0.1 * k;
    const fr::FrictionHistory before = history;
    const fr::Equilibrium next = fr::solve_increment(gripper(), x_bar(), u, e, mu, history, tight());
    ASSERT_TRUE(next.converged) << "f_e,y = " << u(1) << ": " << next.message;
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    fr::increment_residual(gripper(), next.q, x_bar(), u, mu, before, r, &J);
    EXPECT_LT(r.norm(), 1e-8) << "the increment's own equations, f_e,y = " << u(1);
    for (Eigen::Index j = 0; j < J.cols(); ++j) {
      const double h = 1e-8;
      Eigen::VectorXd qp = next.q, qm = next.q, rp, rm;
      qp(j) += h;
      qm(j) -= h;
      fr::increment_residual(gripper(), qp, x_bar(), u, mu, before, rp, nullptr);
      fr::increment_residual(gripper(), qm, x_bar(), u, mu, before, rm, nullptr);
      const Eigen::VectorXd fd = (rp - rm) / (2.0 * h);
      EXPECT_LT((J.col(j) - fd).norm(), 1e-5 * std::max(1.0, fd.norm())) << "f_e,y = " << u(1) << ", column " << j;
    }
    // which contacts slide: the tangential force |k ξ| beyond the stick line 0.9 μN
    for (std::size_t c = 0; c < 5; ++c) {
      if (!history.touching[c]) continue;
      const double tangential = std::abs(gripper().contacts[c].stiffness * history.stretch[c]);
      (tangential > 0.9 * mu[c] * next.contact_forces(static_cast<Eigen::Index>(c)) ? sliding : sticking) += 1;
    }
    e = next;
  }
  EXPECT_GT(sticking, 0);
  EXPECT_GT(sliding, 0) << "the pull slides some contact";
}

TEST(Prbm, TheImplicitTangentOfAnEquilibriumIsTheDerivativeOfTheSolvedOne) {
  // a family of mechanisms: every contact stiffness scaled by (1 + p), and the object's centre
  // moved down by p·1 mm; the tangent from ∂R/∂p at the nominal state against re-solved states
  auto family = [](double p, double mu) {
    auto m = gripper();
    m.friction = mu;
    for (auto& c : m.contacts) c.stiffness *= 1.0 + p;
    fb::ParamVector x = x_bar();
    x(1) -= p * 1e-3;
    return std::pair{m, x};
  };
  for (const double mu : {0.0, 0.2}) {  // the energy gradient, and the regularised friction's residual
    const auto [m0, x0] = family(0.0, mu);
    const auto e0 = fr::solve_equilibrium(m0, x0, u_bar(), nullptr, nullptr, nullptr, tight());
    ASSERT_TRUE(e0.converged) << e0.message;
    constexpr double h = 1e-4;
    const auto [mp, xp] = family(h, mu);
    const auto [mm, xm] = family(-h, mu);
    Eigen::VectorXd rp, rm;
    fr::equilibrium_residual(mp, e0.q, xp, u_bar(), rp, nullptr);
    fr::equilibrium_residual(mm, e0.q, xm, u_bar(), rm, nullptr);
    const Eigen::VectorXd tangent = fr::equilibrium_tangent(m0, e0.q, x0, u_bar(), (rp - rm) / (2.0 * h)).col(0);
    const auto ep = fr::solve_equilibrium(mp, xp, u_bar(), &e0, &x0, nullptr, tight());
    const auto em = fr::solve_equilibrium(mm, xm, u_bar(), &e0, &x0, nullptr, tight());
    ASSERT_TRUE(ep.converged && em.converged);
    const Eigen::VectorXd resolved = (ep.q - em.q) / (2.0 * h);
    EXPECT_LT((tangent - resolved).norm(), 1e-5 * resolved.norm()) << "μ = " << mu;
    EXPECT_GT(resolved.norm(), 1e-4) << "the family moves the equilibrium";
  }
  // a mechanism with a free motion has no tangent
  auto loose = gripper();
  for (auto& c : loose.contacts) c.stiffness = 1e-30;
  loose.object_support = 0.0;
  loose.object_rotation_support = 0.0;
  EXPECT_THROW((void)fr::equilibrium_tangent(loose, nominal().q, x_bar(), u_bar(), Eigen::VectorXd::Ones(loose.unknowns())),
               flexgrip::InputError);
}

TEST(Prbm, TheHingesClosedFormKinematicsGiveNestedDifferentiationsHessian) {
  // a hinge with every term of its model (centre path, coupled support changing over the stroke),
  // at states well away from the reference: gradient and Hessian as the six-variable nested
  // automatic differentiation gives them, to round-off
  fr::Hinge h;
  h.point = {0.013, -0.021};
  h.bisector = 0.4;
  h.neutral = 0.07;
  h.neutral_offset = {1e-5, -2e-5};
  h.model.k0 = 0.13;
  h.model.m2 = -0.02;
  h.model.m3 = 0.05;
  h.model.a1 = {1e-4, 2e-4};
  h.model.a2 = {-3e-4, 5e-4};
  h.model.a3 = {2e-4, -1e-4};
  h.model.a4 = {1e-4, 3e-4};
  h.model.support << 2e5, 3e4, 3e4, 9e5;
  h.model.compliance = {Eigen::Vector3d(1e-7, -2e-8, 3e-7), Eigen::Vector3d(4e-7, 1e-8, 6e-7), Eigen::Vector3d(-1e-7, 2e-8, 1e-7),
                        Eigen::Vector3d(2e-7, -1e-8, 5e-7)};  // the support's change over the stroke
  h.model.fitted_range = 0.25;                                // k = 4's state (t = 0.33) lies beyond it, on C's tangent
  h.model.dk_dn = 2e-3;
  for (const bool load : {false, true}) {
    const fr::detail::HingeEnergy e{&h, {0.002, -0.004}, {0.031, 0.008}, load};
    Eigen::Matrix<double, 6, 1> v;
    for (int k = 0; k < 5; ++k) {
      v << 1e-3 * k, -2e-3, 0.1 * k - 0.2, 3e-3, 1e-3 * k, 0.3 - 0.05 * k;
      double ea = 0.0, eb = 0.0;
      Eigen::Matrix<double, 6, 1> ga, gb;
      Eigen::Matrix<double, 6, 6> Ha, Hb;
      fr::detail::second_order<6>(e, v, ea, ga, Ha);
      e.derivatives(v, eb, gb, &Hb);
      double ec = 0.0;
      Eigen::Matrix<double, 6, 1> gc;
      e.derivatives(v, ec, gc, nullptr);  // the gradient alone
      EXPECT_NEAR(ec, ea, 1e-13 * std::abs(ea)) << k;
      EXPECT_LE((gc - ga).norm(), 1e-12 * ga.norm()) << k;
      EXPECT_NEAR(eb, ea, 1e-13 * std::abs(ea)) << k;
      EXPECT_LE((gb - ga).norm(), 1e-12 * ga.norm()) << k;
      EXPECT_LE((Hb - Ha).norm(), 1e-12 * Ha.norm()) << k << "\n" << Ha << "\n\n" << Hb;
      EXPECT_GT(std::abs(Ha(2, 5)), 0.0);  // the rotations couple: the check covers those terms
    }
  }
}
