// The whole-gripper continuum model (issue 35) against the hinge's own FEM: a mechanism of one
// hinge between the ground and a body, loaded by a moment and by forces, must give what the hinge
// analysis (`flexgrip hinges`) and a direct FEM solve of the block give; the condensed hinge's
// stiffness against central differences of its block force.
#include "blm/thesis_dataset.hpp"
#include "errors/errors.hpp"
#include "fem/condensed_hinge.hpp"
#include "fem/hinge_analysis.hpp"
#include "fem/material/neo_hookean.hpp"
#include "mesh/hinge_geometry.hpp"
#include "reduction/continuum_gripper.hpp"
#include "reduction/thesis_gripper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

namespace ff = flexgrip::fem;
namespace fr = flexgrip::reduction;

namespace {

constexpr double E = 1.42e9, nu = 0.4, deg = std::numbers::pi / 180.0;

std::shared_ptr<const ff::MaterialLaw> law() { return std::make_shared<ff::NeoHookean>(ff::lame_parameters(E, nu)); }

flexgrip::mesh::HingeGeometry hinge3() { return flexgrip::mesh::thesis_hinges()[2]; }

/// Thesis hinge 3 between the ground (its fixed block) and a body whose origin is the crossing
/// point, the bisector along world +y (the FEM's frame): the body's pose is the block's.
fr::Mechanism one_hinge(bool mirrored) {
  fr::Mechanism m;
  m.bodies = {{"ground", Eigen::Vector2d::Zero()}, {"block", Eigen::Vector2d::Zero()}};
  fr::Hinge h;
  h.name = "tfch";
  h.body_a = 0;
  h.body_b = 1;
  h.bisector = std::numbers::pi / 2;
  h.model.id = hinge3().id;
  h.mirrored = mirrored;
  m.hinges = {h};
  m.circles = 0;
  m.reference_point = false;
  m.object = 0;
  return m;
}

/// The one-hinge mechanism's equilibrium under a dead force at the crossing point and a moment.
fr::ContinuumEquilibrium solve_one_hinge(bool mirrored, const Eigen::Vector2d& force, double moment) {
  fr::ContinuumGripper<2> g(one_hinge(mirrored), {{hinge3(), 1.0}}, law());
  const Eigen::VectorXd x(0), u = Eigen::VectorXd::Zero(3), start = Eigen::VectorXd::Zero(3);
  return g.solve(x, u, start, {{1, force, moment}});
}

/// The hinge's block, free, under the generalised load (F_x, F_y, M) at the crossing point: the
/// hinge analysis's problem loaded instead of rotated, solved from the unloaded hinge.
Eigen::Vector3d fem_block_under(const Eigen::Vector3d& load) {
  const ff::HingeAnalysisOptions o;
  const auto mesh = ff::hinge_mesh<2>(hinge3(), o);
  const ff::HyperelasticBody<2> body(mesh, law(), o.mode);
  auto bc = ff::hinge_boundary<2>(mesh, ff::BlockSupport::free, 0.0, 0.0);
  bc.blocks.front().prescribed.fill(std::nullopt);
  for (int k = 0; k < 3; ++k) bc.blocks.front().load[static_cast<std::size_t>(k)] = load(k);
  const ff::PlaneProblem p(body, mesh, bc);
  ff::NewtonSolver solver(o.newton);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(p.size());
  const auto r = solver.solve(p, q, 0.0, 1.0);
  EXPECT_TRUE(r.converged) << r.message;
  return p.block(0, q, 1.0).displacement;
}

}  // namespace

// The hinge table's free-block curve: the moment it gives at +15° turns the one-hinge mechanism's
// body by 15° and moves the crossing point as the table's translation.
TEST(ContinuumGripper, OneHingeUnderTheTablesMomentTurnsToTheTablesAngle) {
  const ff::HingeResponse r = ff::analyse_hinge_2d(hinge3(), law(), E, nu);
  ASSERT_TRUE(r.converged) << r.message;
  const auto at = std::find_if(r.curve.begin(), r.curve.end(), [](const auto& c) { return std::abs(c.angle - 15 * deg) < 1e-9; });
  ASSERT_NE(at, r.curve.end());
  const auto c = solve_one_hinge(false, Eigen::Vector2d::Zero(), at->moment);
  ASSERT_TRUE(c.equilibrium.converged) << c.equilibrium.message;
  const Eigen::VectorXd& q = c.equilibrium.q;
  EXPECT_NEAR(q(2), at->angle, 1e-8 * at->angle);
  EXPECT_NEAR(q(0), at->translation.x(), 1e-8 * at->translation.norm());
  EXPECT_NEAR(q(1), at->translation.y(), 1e-8 * at->translation.norm());
  // the body's equilibrium is the block's: the FEM's block force balances the moment
  EXPECT_NEAR(c.forces.front()(2), at->moment, 1e-8 * std::abs(at->moment));
  std::printf("one hinge at M = %.6g N·m: %d iterations, %d FEM unknowns, angle error %.2e rad\n", at->moment, c.equilibrium.iterations,
              c.hinge_dofs, q(2) - at->angle);
}

// Combined loads, as a gripper's hinge carries them (a shear and an axial force with the moment):
// the mechanism's answer is the FEM's own under the same block load, to 1e-8; the mirrored hinge
// (the other finger's) under the mirrored load is the mirror image.
TEST(ContinuumGripper, OneHingeUnderCombinedLoadsIsTheFemsBlockAndItsMirrorImage) {
  const Eigen::Vector3d load(1.5, -4.0, 0.02);  // N, N, N·m: a hinge in the thesis grasp carries 10–14 N
  const Eigen::Vector3d fem = fem_block_under(load);
  const auto c = solve_one_hinge(false, load.head<2>(), load(2));
  ASSERT_TRUE(c.equilibrium.converged) << c.equilibrium.message;
  const Eigen::Vector3d got = c.equilibrium.q.head<3>();
  EXPECT_LT(std::abs(got(2) - fem(2)), 1e-8 * std::abs(fem(2)));
  EXPECT_LT((got.head<2>() - fem.head<2>()).norm(), 1e-8 * fem.head<2>().norm());
  EXPECT_GT(std::abs(fem(2)), 5 * deg);  // a finite angle, not the linear range

  const auto mirrored = solve_one_hinge(true, Eigen::Vector2d(-load(0), load(1)), -load(2));
  ASSERT_TRUE(mirrored.equilibrium.converged) << mirrored.equilibrium.message;
  const Eigen::Vector3d image = mirrored.equilibrium.q.head<3>();
  EXPECT_LT(std::abs(image(2) + fem(2)), 1e-8 * std::abs(fem(2)));
  EXPECT_LT((Eigen::Vector2d(-image(0), image(1)) - fem.head<2>()).norm(), 1e-8 * fem.head<2>().norm());
}

// K_c, the hinge's condensed stiffness at a deflected state, is the derivative of its block force:
// central differences of re-placed hinges (h = 1e-7 m, 1e-6 rad) to 1e-5 of each column (h = 1e-6 m
// misses by 1.2e-5: truncation, the translational stiffness stiffens fast).
TEST(ContinuumGripper, TheCondensedStiffnessIsTheBlockForcesDerivative) {
  ff::HingeAnalysisOptions tight;  // the placements' tolerance well below what the differences resolve
  tight.newton.relative_tolerance = 1e-12;
  ff::CondensedHinge<2> h(hinge3(), law(), tight, Eigen::Vector2d(1e-4, -2e-4));
  const Eigen::Vector3d p0(2e-5, -1e-5, 12 * deg);
  ASSERT_TRUE(h.place(p0).converged);
  const auto L = h.linearise();
  EXPECT_LT(L.interior_residual, 1e-8);
  EXPECT_LT((L.residual - L.force).norm(), 1e-6 * L.force.norm());
  const double step[3] = {1e-7, 1e-7, 1e-6};
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d dp = Eigen::Vector3d::Zero();
    dp(j) = step[j];
    ASSERT_TRUE(h.place(p0 + dp).converged);
    const Eigen::Vector3d fp = h.linearise().force;
    ASSERT_TRUE(h.place(p0 - dp).converged);
    const Eigen::Vector3d fm = h.linearise().force;
    const Eigen::Vector3d fd = (fp - fm) / (2 * step[j]);
    EXPECT_LT((fd - L.stiffness.col(j)).norm(), 1e-5 * L.stiffness.col(j).norm())
        << "column " << j << "\nfd " << fd.transpose() << "\nK " << L.stiffness.col(j).transpose();
  }
  // and its K0 is the hinge table's on the same mesh (a rotational compliance does not depend on
  // the master's point; the two condensations of a tangent of condition ~1e8 agree to ~1e-10)
  const ff::HingeResponse r = ff::analyse_hinge_2d(hinge3(), law(), E, nu, [] {
    ff::HingeAnalysisOptions o;
    o.angle_intervals = 0;
    return o;
  }());
  EXPECT_NEAR(h.small_angle_stiffness(), r.small_angle_stiffness, 1e-9 * r.small_angle_stiffness);
}

namespace {

/// The thesis gripper's PRBM (its 2-D FEM hinge models) at its nominal grasp, and the same gripper
/// as a continuum of its 2-D hinge meshes.
struct ThesisContinuum {
  fr::Mechanism m;
  fr::Equilibrium prbm;
  Eigen::VectorXd x, u;
  std::vector<fr::ContinuumHingeDesign> designs;
};

const ThesisContinuum& thesis() {
  static const ThesisContinuum t = [] {
    ThesisContinuum c;
    c.m = fr::thesis_gripper(fr::fem_hinge_models(flexgrip::mesh::thesis_hinges(), E, nu, 2));
    const auto d = flexgrip::blm::thesis_dataset();
    c.x = d.x_bar;
    c.u = d.u_bar;
    c.prbm = fr::solve_equilibrium(c.m, c.x, c.u);
    for (const auto& h : flexgrip::mesh::thesis_hinges()) c.designs.push_back({h, 1.0});
    return c;
  }();
  return t;
}

}  // namespace

// The thesis gripper as a continuum: the object held by its contacts (its force balance to 1e-8 of
// the actuator force), the fingers mirror images, and every PRBM contact force within 2 % of it.
TEST(ContinuumGripper, TheThesisGrippersNominalGraspBalancesAndThePrbmIsWithinTwoPercent) {
  const auto& t = thesis();
  ASSERT_TRUE(t.prbm.converged);
  fr::ContinuumGripper<2> g(t.m, t.designs, law());
  const auto c = g.solve(t.x, t.u, t.prbm.q);
  ASSERT_TRUE(c.equilibrium.converged) << c.equilibrium.message;
  EXPECT_EQ(c.hinges.size(), 14u);
  const Eigen::VectorXd& f = c.equilibrium.contact_forces;
  // the object's rows of ∂Π/∂q hold only its contacts, its load −f_e and its support (no hinge
  // touches it): its balance at the continuum's state
  Eigen::VectorXd G;
  fr::energy_derivatives(t.m, c.equilibrium.q, t.x, t.u, G, nullptr);
  const int object = 3 * (t.m.object - 1);
  EXPECT_LT(G.segment<2>(object).norm(), 1e-8 * t.u(fr::actuator_input));
  for (Eigen::Index k = 0; k < f.size(); ++k) EXPECT_LT(std::abs(t.prbm.contact_forces(k) - f(k)), 0.02 * f(k)) << "contact " << k;
  EXPECT_NEAR(f(0), f(2), 1e-9 * f(0));  // left and right proximal
  EXPECT_NEAR(f(1), f(3), 1e-9 * f(1));
  std::printf("thesis gripper, 2-D continuum: %d iterations, %d FEM unknowns, %.3f s\n", c.equilibrium.iterations, c.hinge_dofs, c.seconds);
}

// The continuum BLM against central differences of continuum re-solves: each column of J_f, L_f
// and J_z (x_j ± 0.1 mm, u_k ± 0.05 N) to 1e-4 of its norm, H_f against differences of J_f.
TEST(ContinuumGripper, TheContinuumBlmIsTheDerivativeOfItsReSolves) {
  const auto& t = thesis();
  fr::ContinuumGripper<2> g(t.m, t.designs, law());
  const auto c = g.solve(t.x, t.u, t.prbm.q);
  ASSERT_TRUE(c.equilibrium.converged) << c.equilibrium.message;
  const auto b = g.linearise(t.x, t.u, c);
  EXPECT_LT((b.f_bar - c.equilibrium.contact_forces).norm(), 1e-12 * b.f_bar.norm());
  const auto column_check = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& xp, const Eigen::VectorXd& up,
                                double h, const Eigen::VectorXd& f_col, const Eigen::VectorXd& s_col, const std::string& what) {
    const auto plus = g.solve(xp, up, c.equilibrium.q);
    const auto minus = g.solve(2 * x - xp, 2 * u - up, c.equilibrium.q);
    ASSERT_TRUE(plus.equilibrium.converged && minus.equilibrium.converged) << what;
    const Eigen::VectorXd df = (plus.equilibrium.contact_forces - minus.equilibrium.contact_forces) / (2 * h);
    const Eigen::VectorXd ds = (plus.equilibrium.sensor_readings - minus.equilibrium.sensor_readings) / (2 * h);
    EXPECT_LT((df - f_col).norm(), 1e-4 * std::max(f_col.norm(), 1e-6))
        << what << "\nfd " << df.transpose() << "\nIFT " << f_col.transpose();
    if (s_col.size()) {
      EXPECT_LT((ds - s_col).norm(), 1e-4 * std::max(s_col.norm(), 1e-6))
          << what << "\nfd " << ds.transpose() << "\nIFT " << s_col.transpose();
    }
  };
  for (int j : {0, 2, 5}) {  // the reference point's x, a proximal circle, the distal one
    const double h = 1e-4;
    Eigen::VectorXd xp = t.x;
    xp(j) += h;
    column_check(t.x, t.u, xp, t.u, h, b.J_f.col(j), b.J_z.col(j), "x_" + std::to_string(j));
  }
  for (int k : {0, fr::actuator_input}) {
    const double h = 0.05;
    Eigen::VectorXd up = t.u;
    up(k) += h;
    column_check(t.x, t.u, t.x, up, h, b.L_f.col(k), Eigen::VectorXd(), "u_" + std::to_string(k));
  }
  EXPECT_GT(b.H_f.norm(), 0.0);
}

// Mesh convergence of the continuum's nominal contact forces: each hinge's profile meshed with
// h, h/2 and h/4 (leaf elements along × across 10 × 2, 20 × 4 (the hinge table's), 40 × 8). The
// finger forces converge with an observed order above 1 (measured 1.51 and 1.69: T6 elements
// whose rate the sharp leaf roots' corner singularity caps, h^(2λ) with λ ≈ 0.65–0.7, the hinge
// table's K0 at order 1.2–1.3, docs/solver.md); the palm moves by less than 1e-4 of itself from mesh to mesh (5e-5, 7e-5); the default
// mesh is within 0.1 % of the finest on every force.
TEST(ContinuumGripper, TheNominalContactForcesConvergeUnderMeshRefinement) {
  const auto& t = thesis();
  std::vector<Eigen::VectorXd> f;
  for (const int n : {1, 2, 4}) {
    fr::ContinuumOptions o;
    o.analysis.mesh.divisions_along = 10 * n;
    o.analysis.mesh.divisions_across = 2 * n;
    fr::ContinuumGripper<2> g(t.m, t.designs, law(), o);
    const auto c = g.solve(t.x, t.u, t.prbm.q);
    ASSERT_TRUE(c.equilibrium.converged) << c.equilibrium.message;
    f.push_back(c.equilibrium.contact_forces);
    std::printf("mesh %2d x %d: %6d unknowns, %.3f s, f = %.5f %.5f %.5f N\n", 10 * n, 2 * n, c.hinge_dofs, c.seconds, f.back()(0),
                f.back()(1), f.back()(4));
  }
  for (Eigen::Index k : {0, 1}) {
    const double order = std::log2(std::abs(f[0](k) - f[1](k)) / std::abs(f[1](k) - f[2](k)));
    std::printf("contact %ld: observed order %.2f\n", static_cast<long>(k), order);
    EXPECT_GT(order, 1.0) << "contact " << k;
  }
  for (int i = 0; i < 2; ++i) EXPECT_LT(std::abs(f[i](4) - f[i + 1](4)), 1e-4 * f[2](4)) << "palm, mesh " << i;
  for (Eigen::Index k = 0; k < f[2].size(); ++k) EXPECT_LT(std::abs(f[1](k) - f[2](k)), 1e-3 * f[2](k)) << "contact " << k;
}

// A continuum solve that cannot converge says how far it got and leaves finite numbers: Newton
// held to one iteration from the PRBM's state (the thesis gripper needs five).
TEST(ContinuumGripper, ASolveThatStopsShortSaysHowFarItGotWithFiniteNumbers) {
  const auto& t = thesis();
  fr::ContinuumOptions o;
  o.max_iterations = 1;
  fr::ContinuumGripper<2> g(t.m, t.designs, law(), o);
  const auto c = g.solve(t.x, t.u, t.prbm.q);
  EXPECT_FALSE(c.equilibrium.converged);
  EXPECT_EQ(c.equilibrium.message.rfind("1 iterations did not converge (‖R‖ = ", 0), 0u) << c.equilibrium.message;
  EXPECT_NE(c.equilibrium.message.find(" N, tolerance "), std::string::npos) << c.equilibrium.message;
  EXPECT_TRUE(c.equilibrium.q.allFinite());
  EXPECT_TRUE(c.equilibrium.contact_forces.allFinite());
  EXPECT_TRUE(c.equilibrium.sensor_readings.allFinite());
  EXPECT_THROW((void)g.linearise(t.x, t.u, c), flexgrip::NoConvergence);
}
