#include "fem/block_image.hpp"

#include <Eigen/LU>
#include <unsupported/Eigen/AutoDiff>

#include <cmath>
#include <vector>

namespace flexgrip::fem {

namespace {

/// σ(p) in any scalar (the automatic differentiation's too).
template <int Dim, class T>
Eigen::Matrix<T, block_dofs<Dim>, 1> sigma(const Eigen::Matrix<T, block_dofs<Dim>, 1>& p) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  Eigen::Matrix<T, block_dofs<Dim>, 1> out;
  if constexpr (Dim == 2) {
    // rotation −θ, translation R(−θ) t
    const T c = cos(p(2)), s = sin(p(2));
    out(0) = c * p(0) + s * p(1);
    out(1) = c * p(1) - s * p(0);
    out(2) = -p(2);
  } else {
    const T ca = cos(p(3)), sa = sin(p(3)), cb = cos(p(4)), sb = sin(p(4)), cc = cos(p(5)), sc = sin(p(5));
    Eigen::Matrix<T, 3, 3> R;  // R_z(c) R_y(b) R_x(a)
    R(0, 0) = cc * cb;
    R(0, 1) = cc * sb * sa - sc * ca;
    R(0, 2) = cc * sb * ca + sc * sa;
    R(1, 0) = sc * cb;
    R(1, 1) = sc * sb * sa + cc * ca;
    R(1, 2) = sc * sb * ca - cc * sa;
    R(2, 0) = -sb;
    R(2, 1) = cb * sa;
    R(2, 2) = cb * ca;
    const Eigen::Matrix<T, 3, 3> Q = R.transpose();
    const Eigen::Matrix<T, 3, 1> t = Q * p.template head<3>();
    out.template head<3>() = t;
    // the angles of Q = R_z(c') R_y(b') R_x(a') (|b'| < π/2)
    out(3) = atan2(Q(2, 1), Q(2, 2));
    out(4) = atan2(T(-Q(2, 0)), sqrt(Q(2, 1) * Q(2, 1) + Q(2, 2) * Q(2, 2)));
    out(5) = atan2(Q(1, 0), Q(0, 0));
  }
  return out;
}

}  // namespace

template <int Dim>
BlockImage<Dim> reflected_block(const typename BlockImage<Dim>::Vector& pose, const typename BlockImage<Dim>::Vector& force,
                                const Eigen::Matrix<double, block_dofs<Dim>, block_dofs<Dim>>& stiffness) {
  constexpr int N = block_dofs<Dim>;
  using Inner = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;
  using Outer = Eigen::AutoDiffScalar<Eigen::Matrix<Inner, N, 1>>;
  // forward over forward: σ, J and every ∇²σ_i in one evaluation
  Eigen::Matrix<Outer, N, 1> p;
  for (int i = 0; i < N; ++i) {
    p(i).value() = Inner(pose(i), Eigen::Matrix<double, N, 1>::Unit(i));
    p(i).derivatives().resize(N);
    for (int j = 0; j < N; ++j) p(i).derivatives()(j) = Inner(i == j ? 1.0 : 0.0, Eigen::Matrix<double, N, 1>::Zero());
  }
  const Eigen::Matrix<Outer, N, 1> s = sigma<Dim>(p);
  BlockImage<Dim> out;
  Eigen::Matrix<double, N, N> J;
  for (int i = 0; i < N; ++i) {
    out.pose(i) = s(i).value().value();
    for (int j = 0; j < N; ++j) J(i, j) = s(i).derivatives()(j).value();
  }
  const Eigen::PartialPivLU<Eigen::Matrix<double, N, N>> lu(J);
  out.force = lu.transpose().solve(force);
  Eigen::Matrix<double, N, N> curvature = Eigen::Matrix<double, N, N>::Zero();  // Σ_i f'_i ∇²σ_i
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      for (int k = 0; k < N; ++k) curvature(j, k) += out.force(i) * s(i).derivatives()(j).derivatives()(k);
  const Eigen::Matrix<double, N, N> Jinv = lu.inverse();
  out.stiffness = Jinv.transpose() * (stiffness - curvature) * Jinv;
  out.stiffness = 0.5 * (out.stiffness + out.stiffness.transpose()).eval();
  return out;
}

template <int Dim>
BlockImage<Dim> onto_constraints(const BlockImage<Dim>& image, const RigidBlock<Dim>& block) {
  constexpr int N = block_dofs<Dim>;
  std::vector<int> free, fixed;
  for (int i = 0; i < N; ++i) (block.prescribed[static_cast<std::size_t>(i)] ? fixed : free).push_back(i);
  Eigen::Matrix<double, N, 1> step = Eigen::Matrix<double, N, 1>::Zero();
  for (int i : fixed) step(i) = *block.prescribed[static_cast<std::size_t>(i)] - image.pose(i);
  if (!free.empty()) {
    // K_FF δp_F = load_F − f_F − K_FP δp_P
    const auto nf = static_cast<Eigen::Index>(free.size());
    Eigen::MatrixXd Kff(nf, nf);
    Eigen::VectorXd rhs(nf);
    for (Eigen::Index a = 0; a < nf; ++a) {
      const int i = free[static_cast<std::size_t>(a)];
      rhs(a) = block.load[static_cast<std::size_t>(i)] - image.force(i);
      for (int j : fixed) rhs(a) -= image.stiffness(i, j) * step(j);
      for (Eigen::Index b = 0; b < nf; ++b) Kff(a, b) = image.stiffness(i, free[static_cast<std::size_t>(b)]);
    }
    const Eigen::VectorXd d = Kff.partialPivLu().solve(rhs);
    for (Eigen::Index a = 0; a < nf; ++a) step(free[static_cast<std::size_t>(a)]) = d(a);
  }
  BlockImage<Dim> out = image;
  out.pose += step;
  out.force += image.stiffness * step;
  for (int i : free) out.force(i) = block.load[static_cast<std::size_t>(i)];  // (to the rounding)
  for (int i : fixed) out.pose(i) = *block.prescribed[static_cast<std::size_t>(i)];
  return out;
}

template BlockImage<2> onto_constraints<2>(const BlockImage<2>&, const RigidBlock<2>&);
template BlockImage<3> onto_constraints<3>(const BlockImage<3>&, const RigidBlock<3>&);
template BlockImage<2> reflected_block<2>(const BlockImage<2>::Vector&, const BlockImage<2>::Vector&, const Eigen::Matrix<double, 3, 3>&);
template BlockImage<3> reflected_block<3>(const BlockImage<3>::Vector&, const BlockImage<3>::Vector&, const Eigen::Matrix<double, 6, 6>&);

}  // namespace flexgrip::fem
