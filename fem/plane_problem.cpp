#include "fem/plane_problem.hpp"

#include <cmath>
#include <stdexcept>

namespace flexgrip::fem {

namespace {
Eigen::Matrix2d rotation(double t) {
  Eigen::Matrix2d R;
  R << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  return R;
}
Eigen::Matrix2d rotation_derivative(double t) {
  Eigen::Matrix2d R;
  R << -std::sin(t), -std::cos(t), std::cos(t), -std::sin(t);
  return R;
}
}  // namespace

PlaneProblem::PlaneProblem(const PlaneHyperelastic& body, const mesh::TriMesh& mesh, PlaneBoundary boundary)
    : body_(body), X_(mesh.nodes), boundary_(std::move(boundary)) {
  build_map();
}

void PlaneProblem::set_block(int b, const RigidBlock2D& block) {
  boundary_.blocks[static_cast<std::size_t>(b)] = block;
  build_map();
}

void PlaneProblem::build_map() {
  const int n = static_cast<int>(X_.rows());
  constexpr int free_dof = -3;
  node_dof_.assign(static_cast<std::size_t>(2 * n), free_dof);
  slave_block_.assign(static_cast<std::size_t>(n), -1);
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b)
    for (int s : boundary_.blocks[b].nodes) {
      if (slave_block_[static_cast<std::size_t>(s)] >= 0)
        throw std::invalid_argument("boundary: node " + std::to_string(s) + " is not valid; it belongs to two rigid blocks");
      slave_block_[static_cast<std::size_t>(s)] = static_cast<int>(b);
      node_dof_[static_cast<std::size_t>(2 * s)] = node_dof_[static_cast<std::size_t>(2 * s + 1)] = -2;
    }
  for (const auto& [node, comp] : boundary_.clamped) {
    if (slave_block_[static_cast<std::size_t>(node)] >= 0)
      throw std::invalid_argument("boundary: node " + std::to_string(node) + " is not valid; it is clamped and on a rigid block");
    node_dof_[static_cast<std::size_t>(2 * node + comp)] = -1;
  }
  unknowns_ = 0;
  for (int& d : node_dof_)
    if (d == free_dof) d = unknowns_++;
  block_dof_.assign(boundary_.blocks.size(), {-1, -1, -1});
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b)
    for (int k = 0; k < 3; ++k)
      if (!boundary_.blocks[b].prescribed[static_cast<std::size_t>(k)]) block_dof_[b][static_cast<std::size_t>(k)] = unknowns_++;
}

Eigen::Vector3d PlaneProblem::block_dofs(int b, const Eigen::VectorXd& q, double load) const {
  Eigen::Vector3d d;
  const auto& blk = boundary_.blocks[static_cast<std::size_t>(b)];
  for (int k = 0; k < 3; ++k) {
    const int idx = block_dof_[static_cast<std::size_t>(b)][static_cast<std::size_t>(k)];
    d(k) = idx >= 0 ? q(idx) : load * *blk.prescribed[static_cast<std::size_t>(k)];
  }
  return d;
}

Eigen::VectorXd PlaneProblem::displacements(const Eigen::VectorXd& q, double load) const {
  const int n = static_cast<int>(X_.rows());
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2 * n);
  std::vector<Eigen::Vector3d> bd;
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b) bd.push_back(block_dofs(static_cast<int>(b), q, load));
  for (int i = 0; i < n; ++i) {
    const int b = slave_block_[static_cast<std::size_t>(i)];
    if (b >= 0) {
      const auto& blk = boundary_.blocks[static_cast<std::size_t>(b)];
      const Eigen::Vector2d r = X_.row(i).transpose() - blk.reference;
      const Eigen::Vector3d& m = bd[static_cast<std::size_t>(b)];
      u.segment<2>(2 * i) = m.head<2>() + (rotation(m(2)) - Eigen::Matrix2d::Identity()) * r;
    } else {
      for (int c = 0; c < 2; ++c) {
        const int d = node_dof_[static_cast<std::size_t>(2 * i + c)];
        u(2 * i + c) = d >= 0 ? q(d) : 0.0;
      }
    }
  }
  return u;
}

double PlaneProblem::energy(const Eigen::VectorXd& q, double load) const {
  double w = body_.energy(displacements(q, load));
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b)
    for (int k = 0; k < 3; ++k) {
      const int idx = block_dof_[b][static_cast<std::size_t>(k)];
      if (idx >= 0) w -= load * boundary_.blocks[b].load[static_cast<std::size_t>(k)] * q(idx);
    }
  return w;
}

void PlaneProblem::gradient(const Eigen::VectorXd& q, double load, Eigen::VectorXd& g, double& force_scale) const {
  Eigen::VectorXd f;
  body_.internal_force(displacements(q, load), f);
  force_scale = f.norm();
  g.setZero(unknowns_);
  const int n = static_cast<int>(X_.rows());
  std::vector<Eigen::Vector3d> bd;
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b) bd.push_back(block_dofs(static_cast<int>(b), q, load));
  for (int i = 0; i < n; ++i) {
    const int b = slave_block_[static_cast<std::size_t>(i)];
    const Eigen::Vector2d fi = f.segment<2>(2 * i);
    if (b < 0) {
      for (int c = 0; c < 2; ++c)
        if (const int d = node_dof_[static_cast<std::size_t>(2 * i + c)]; d >= 0) g(d) += fi(c);
      continue;
    }
    const auto& blk = boundary_.blocks[static_cast<std::size_t>(b)];
    const Eigen::Vector2d r = X_.row(i).transpose() - blk.reference;
    const auto& idx = block_dof_[static_cast<std::size_t>(b)];
    if (idx[0] >= 0) g(idx[0]) += fi(0);
    if (idx[1] >= 0) g(idx[1]) += fi(1);
    if (idx[2] >= 0) g(idx[2]) += fi.dot(rotation_derivative(bd[static_cast<std::size_t>(b)](2)) * r);
  }
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b)
    for (int k = 0; k < 3; ++k)
      if (const int idx = block_dof_[b][static_cast<std::size_t>(k)]; idx >= 0) {
        g(idx) -= load * boundary_.blocks[b].load[static_cast<std::size_t>(k)];
        force_scale = std::max(force_scale, std::abs(load * boundary_.blocks[b].load[static_cast<std::size_t>(k)]));
      }
}

void PlaneProblem::hessian(const Eigen::VectorXd& q, double load, SparseMatrix& H) const {
  const Eigen::VectorXd u = displacements(q, load);
  std::vector<Eigen::Triplet<double>> kt;
  body_.tangent_triplets(u, kt);
  SparseMatrix K(body_.dof_count(), body_.dof_count());
  K.setFromTriplets(kt.begin(), kt.end());
  // T = ∂u/∂q (entries written even when zero, so that the pattern is fixed)
  const int n = static_cast<int>(X_.rows());
  std::vector<Eigen::Triplet<double>> tt;
  std::vector<Eigen::Vector3d> bd;
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b) bd.push_back(block_dofs(static_cast<int>(b), q, load));
  for (int i = 0; i < n; ++i) {
    const int b = slave_block_[static_cast<std::size_t>(i)];
    if (b < 0) {
      for (int c = 0; c < 2; ++c)
        if (const int d = node_dof_[static_cast<std::size_t>(2 * i + c)]; d >= 0) tt.emplace_back(2 * i + c, d, 1.0);
      continue;
    }
    const auto& blk = boundary_.blocks[static_cast<std::size_t>(b)];
    const auto& idx = block_dof_[static_cast<std::size_t>(b)];
    const Eigen::Vector2d dr = rotation_derivative(bd[static_cast<std::size_t>(b)](2)) * (X_.row(i).transpose() - blk.reference);
    if (idx[0] >= 0) tt.emplace_back(2 * i, idx[0], 1.0);
    if (idx[1] >= 0) tt.emplace_back(2 * i + 1, idx[1], 1.0);
    if (idx[2] >= 0) {
      tt.emplace_back(2 * i, idx[2], dr(0));
      tt.emplace_back(2 * i + 1, idx[2], dr(1));
    }
  }
  SparseMatrix T(body_.dof_count(), unknowns_);
  T.setFromTriplets(tt.begin(), tt.end());
  H = SparseMatrix(T.transpose() * (K * T));
  // geometric term of the rotation: ∂²u_s/∂θ² = −R(θ) r, weighted by the slave's internal force
  Eigen::VectorXd f;
  body_.internal_force(u, f);
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b) {
    const int it = block_dof_[b][2];
    if (it < 0) continue;
    double g = 0.0;
    const Eigen::Matrix2d R = rotation(bd[b](2));
    for (int s : boundary_.blocks[b].nodes)
      g -= f.segment<2>(2 * s).dot(R * (X_.row(s).transpose() - boundary_.blocks[b].reference));
    H.coeffRef(it, it) += g;
  }
}

BlockReaction PlaneProblem::block(int b, const Eigen::VectorXd& q, double load) const {
  Eigen::VectorXd f;
  body_.internal_force(displacements(q, load), f);
  const auto& blk = boundary_.blocks[static_cast<std::size_t>(b)];
  BlockReaction r;
  r.displacement = block_dofs(b, q, load);
  r.force.setZero();
  const Eigen::Matrix2d dR = rotation_derivative(r.displacement(2));
  for (int s : blk.nodes) {
    const Eigen::Vector2d fs = f.segment<2>(2 * s);
    r.force.head<2>() += fs;
    r.force(2) += fs.dot(dR * (X_.row(s).transpose() - blk.reference));
  }
  return r;
}

}  // namespace flexgrip::fem
