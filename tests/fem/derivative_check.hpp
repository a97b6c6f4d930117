#pragma once
// Finite-difference checks of a NonlinearProblem, shared by the fem tests: the gradient against
// central differences of the energy, every tangent column against central differences of the
// gradient, and the tangent's symmetry.
#include "fem/nonlinear_problem.hpp"

#include <gtest/gtest.h>

#include <random>

namespace flexgrip::fem::testing {

/// At a random small state (2 µm displacements) whose last unknowns (block angles) are set to
/// `angles`, and load factor `load`.
inline void check_derivatives(const NonlinearProblem& p, const Eigen::VectorXd& angles, unsigned seed, double load) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> n01;
  Eigen::VectorXd q(p.size());
  for (int i = 0; i < q.size(); ++i) q(i) = 2e-6 * n01(gen);
  const auto na = angles.size();
  q.tail(na) = angles;
  Eigen::VectorXd g;
  double scale;
  p.gradient(q, load, g, scale);
  SparseMatrix H;
  p.hessian(q, load, H);
  const Eigen::MatrixXd Hd(H);
  for (int i = 0; i < q.size(); ++i) {
    const double h = i >= q.size() - na ? 1e-7 : 1e-9;  // angles in rad, displacements in m
    Eigen::VectorXd qp = q, qm = q;
    qp(i) += h;
    qm(i) -= h;
    EXPECT_NEAR((p.energy(qp, load) - p.energy(qm, load)) / (2 * h), g(i), 1e-5 * g.cwiseAbs().maxCoeff()) << "gradient " << i;
    Eigen::VectorXd gp, gm;
    p.gradient(qp, load, gp, scale);
    p.gradient(qm, load, gm, scale);
    EXPECT_LT(((gp - gm) / (2 * h) - Hd.col(i)).cwiseAbs().maxCoeff(), 1e-5 * Hd.cwiseAbs().maxCoeff()) << "tangent column " << i;
  }
  EXPECT_LT((Hd - Hd.transpose()).cwiseAbs().maxCoeff(), 1e-9 * Hd.cwiseAbs().maxCoeff());
}

}  // namespace flexgrip::fem::testing
