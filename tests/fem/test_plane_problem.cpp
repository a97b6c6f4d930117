// Finite-difference checks of the reduced residual and tangent of a plane problem with clamped
// DOFs and a free rigid block (the rotation's second-derivative term included).
#include "fem/material/neo_hookean.hpp"
#include "fem/material/st_venant_kirchhoff.hpp"
#include "fem/rigid_block_problem.hpp"
#include "mesh/strip_mesher.hpp"
#include "mesh/tet_mesh.hpp"
#include "tests/fem/derivative_check.hpp"

#include <gtest/gtest.h>

#include <random>

namespace ff = flexgrip::fem;
namespace fm = flexgrip::mesh;

namespace {

struct Setup {
  fm::TriMesh mesh;
  std::unique_ptr<ff::PlaneHyperelastic> body;
  std::unique_ptr<ff::PlaneProblem> problem;
};

Setup make(std::shared_ptr<const ff::MaterialLaw> law, ff::PlaneMode mode) {
  Setup s;
  s.mesh = fm::mesh_strip(0.02, 0.002, Eigen::Vector2d(0.01, 0.0), 0.3, 0.005, 1, {8, 2});
  s.body = std::make_unique<ff::PlaneHyperelastic>(s.mesh, law, mode);
  ff::PlaneBoundary bc;
  for (int n : s.mesh.node_sets.at("root")) bc.clamped.emplace_back(n, 0), bc.clamped.emplace_back(n, 1);
  ff::RigidBlock2D tip;
  tip.reference = s.mesh.nodes.row(s.mesh.node_sets.at("tip_mid").front()).transpose() + Eigen::Vector2d(0.001, 0.002);
  tip.nodes = s.mesh.node_sets.at("tip");
  tip.load = {0.5, -1.0, 0.01};
  bc.blocks.push_back(tip);
  s.problem = std::make_unique<ff::PlaneProblem>(*s.body, s.mesh, bc);
  return s;
}

void check_derivatives(const ff::NonlinearProblem& p, const Eigen::VectorXd& angles, unsigned seed) {
  ff::testing::check_derivatives(p, angles, seed, 0.7);
}

void check(const ff::PlaneProblem& p) { check_derivatives(p, Eigen::VectorXd::Constant(1, 0.05), 5); }

}  // namespace

TEST(PlaneProblem, NeoHookeanPlaneStressMatchesFiniteDifferences) {
  const auto s = make(std::make_shared<ff::NeoHookean>(ff::lame_parameters(1e9, 0.4)), ff::PlaneMode::plane_stress);
  check(*s.problem);
}

TEST(PlaneProblem, StVenantKirchhoffPlaneStrainMatchesFiniteDifferences) {
  const auto s = make(std::make_shared<ff::StVenantKirchhoff>(ff::lame_parameters(1e9, 0.3)), ff::PlaneMode::plane_strain);
  check(*s.problem);
}

TEST(PlaneProblem, RigidMotionsCostNoEnergy) {
  const auto s = make(std::make_shared<ff::NeoHookean>(ff::lame_parameters(1e9, 0.4)), ff::PlaneMode::plane_stress);
  const double t = 0.8;
  Eigen::Matrix2d R;
  R << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  Eigen::VectorXd u(s.body->dof_count());
  for (int i = 0; i < s.mesh.node_count(); ++i) {
    const Eigen::Vector2d X = s.mesh.nodes.row(i).transpose();
    u.segment<2>(2 * i) = (R - Eigen::Matrix2d::Identity()) * X + Eigen::Vector2d(0.3, -0.1);
  }
  EXPECT_NEAR(s.body->energy(u), 0.0, 1e-12);
  Eigen::VectorXd f;
  s.body->internal_force(u, f);
  EXPECT_LT(f.norm(), 1e-6);
}

#include "mesh/tet_mesh.hpp"

TEST(SolidProblem, T10WithAFreeRigidBlockMatchesFiniteDifferences) {
  // a twisted, bent plate with a block of six free DOFs: every rotation-angle derivative checked
  fm::PlateFrame frame;
  frame.centre = Eigen::Vector3d(0.01, 0.0, 0.0);
  const auto mesh = fm::mesh_plate(0.02, -0.003, 0.003, 0.001, frame, 1, {4, 2, 2});
  const ff::SolidHyperelastic body(mesh, std::make_shared<ff::NeoHookean>(ff::lame_parameters(1e9, 0.4)));
  ff::SolidBoundary bc;
  for (int n : mesh.node_sets.at("root"))
    for (int c = 0; c < 3; ++c) bc.clamped.emplace_back(n, c);
  ff::RigidBlock3D tip;
  tip.reference = Eigen::Vector3d(0.021, 0.001, -0.0005);
  tip.nodes = mesh.node_sets.at("tip");
  tip.load = {0.5, -1.0, 0.2, 0.01, -0.02, 0.005};
  bc.blocks.push_back(tip);
  const ff::SolidProblem p(body, mesh, bc);
  check_derivatives(p, Eigen::Vector3d(0.03, -0.02, 0.05), 9);  // block angles a, b, c
}

TEST(SolidProblem, PatchTestLinearFieldGivesUniformStress) {
  // prescribe u = G X on every boundary node of a plate: interior nodes settle where F = I + G
  fm::PlateFrame frame;
  const auto mesh = fm::mesh_plate(0.02, -0.003, 0.003, 0.002, frame, 1, {4, 2, 2});
  const ff::SolidHyperelastic body(mesh, std::make_shared<ff::StVenantKirchhoff>(ff::lame_parameters(1e9, 0.3)));
  Eigen::Matrix3d G;
  G << 1e-3, 2e-4, 0, -1e-4, 5e-4, 3e-4, 0, 1e-4, -2e-4;
  Eigen::VectorXd u(body.dof_count());
  for (int i = 0; i < mesh.node_count(); ++i) u.segment<3>(3 * i) = G * mesh.nodes.row(i).transpose();
  // the internal force of a uniform state vanishes at every interior node
  Eigen::VectorXd f;
  body.internal_force(u, f);
  const double tol = 1e-9 * f.cwiseAbs().maxCoeff();
  int interior = 0;
  for (int i = 0; i < mesh.node_count(); ++i) {
    const Eigen::Vector3d X = mesh.nodes.row(i).transpose();
    const bool boundary =
        std::abs(std::abs(X.x()) - 0.01) < 1e-12 || std::abs(std::abs(X.y()) - 0.001) < 1e-12 || std::abs(std::abs(X.z()) - 0.003) < 1e-12;
    if (boundary) continue;
    ++interior;
    EXPECT_LT(f.segment<3>(3 * i).cwiseAbs().maxCoeff(), tol) << "node " << i;
  }
  EXPECT_GT(interior, 0);
}
