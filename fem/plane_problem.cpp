#include "fem/plane_problem.hpp"

#include <algorithm>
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
  slot_.clear();  // the set of unknowns may have changed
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
  std::vector<Eigen::Vector3d> bd;
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b) bd.push_back(block_dofs(static_cast<int>(b), q, load));
  // each node DOF as a combination Σ c·q_idx of unknowns (slaves: translation and rotation)
  struct Term {
    int idx;
    double c;
  };
  auto terms = [&](int node, int comp, std::array<Term, 2>& out) -> int {
    const int b = slave_block_[static_cast<std::size_t>(node)];
    if (b < 0) {
      const int d = node_dof_[static_cast<std::size_t>(2 * node + comp)];
      if (d < 0) return 0;
      out[0] = {d, 1.0};
      return 1;
    }
    const auto& blk = boundary_.blocks[static_cast<std::size_t>(b)];
    const auto& idx = block_dof_[static_cast<std::size_t>(b)];
    int n = 0;
    if (idx[static_cast<std::size_t>(comp)] >= 0) out[static_cast<std::size_t>(n++)] = {idx[static_cast<std::size_t>(comp)], 1.0};
    if (idx[2] >= 0) {
      const Eigen::Vector2d dr = rotation_derivative(bd[static_cast<std::size_t>(b)](2)) * (X_.row(node).transpose() - blk.reference);
      out[static_cast<std::size_t>(n++)] = {idx[2], dr(comp)};
    }
    return n;
  };
  const bool first = slot_.empty();
  std::vector<Eigen::Triplet<double>> trip;
  double* values = nullptr;
  if (first) {
    trip.reserve(body_.elements().size() * 144 * 2);
  } else {
    H = pattern_;
    values = H.valuePtr();
    std::fill(values, values + H.nonZeros(), 0.0);
  }
  std::size_t k = 0;
  auto add = [&](int r, int c, double v) {
    if (first)
      trip.emplace_back(r, c, v);
    else
      values[slot_[k]] += v;
    ++k;
  };
  std::vector<double> geometric(boundary_.blocks.size(), 0.0);
  std::array<std::array<Term, 2>, 12> t{};
  std::array<int, 12> nt{};
  body_.for_each_element(u, [&](std::size_t, const std::array<int, 6>& nodes, const PlaneHyperelastic::ElementMatrix& ke,
                                const PlaneHyperelastic::ElementVector& fe) {
    for (int a = 0; a < 6; ++a)
      for (int c = 0; c < 2; ++c) nt[static_cast<std::size_t>(2 * a + c)] = terms(nodes[static_cast<std::size_t>(a)], c, t[static_cast<std::size_t>(2 * a + c)]);
    for (int i = 0; i < 12; ++i)
      for (int ti = 0; ti < nt[static_cast<std::size_t>(i)]; ++ti)
        for (int j = 0; j < 12; ++j)
          for (int tj = 0; tj < nt[static_cast<std::size_t>(j)]; ++tj) {
            const Term& p = t[static_cast<std::size_t>(i)][static_cast<std::size_t>(ti)];
            const Term& r = t[static_cast<std::size_t>(j)][static_cast<std::size_t>(tj)];
            add(p.idx, r.idx, p.c * r.c * ke(i, j));
          }
    // geometric term of a block rotation: ∂²u_s/∂θ² = −R(θ) r, weighted by the slave's force
    for (int a = 0; a < 6; ++a) {
      const int node = nodes[static_cast<std::size_t>(a)];
      const int b = slave_block_[static_cast<std::size_t>(node)];
      if (b < 0 || block_dof_[static_cast<std::size_t>(b)][2] < 0) continue;
      const auto& blk = boundary_.blocks[static_cast<std::size_t>(b)];
      const Eigen::Vector2d Rr = rotation(bd[static_cast<std::size_t>(b)](2)) * (X_.row(node).transpose() - blk.reference);
      geometric[static_cast<std::size_t>(b)] -= fe.segment<2>(2 * a).dot(Rr);
    }
  });
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b)
    if (const int it = block_dof_[b][2]; it >= 0) add(it, it, geometric[b]);
  if (first) {
    H.resize(unknowns_, unknowns_);
    H.setFromTriplets(trip.begin(), trip.end());
    H.makeCompressed();
    slot_.resize(trip.size());
    for (std::size_t m = 0; m < trip.size(); ++m) {
      const int col = trip[m].col();
      const int* begin = H.innerIndexPtr() + H.outerIndexPtr()[col];
      const int* end = H.innerIndexPtr() + H.outerIndexPtr()[col + 1];
      slot_[m] = static_cast<int>(std::lower_bound(begin, end, trip[m].row()) - H.innerIndexPtr());
    }
    pattern_ = H;
  }
}

PlaneProblem PlaneProblem::with_free_block(int b, const Eigen::VectorXd& q, double load, Eigen::VectorXd& q_out,
                                           std::vector<int>& dofs) const {
  PlaneProblem p = *this;
  RigidBlock2D blk = boundary_.blocks[static_cast<std::size_t>(b)];
  const Eigen::Vector3d at = block_dofs(b, q, load);
  for (int k = 0; k < 3; ++k) {
    blk.prescribed[static_cast<std::size_t>(k)].reset();
    blk.load[static_cast<std::size_t>(k)] = 0.0;
  }
  p.set_block(b, blk);
  q_out.setZero(p.unknowns_);
  for (std::size_t i = 0; i < node_dof_.size(); ++i)
    if (node_dof_[i] >= 0) q_out(p.node_dof_[i]) = q(node_dof_[i]);
  for (std::size_t c = 0; c < boundary_.blocks.size(); ++c) {
    const Eigen::Vector3d v = static_cast<int>(c) == b ? at : block_dofs(static_cast<int>(c), q, load);
    for (int k = 0; k < 3; ++k)
      if (const int idx = p.block_dof_[c][static_cast<std::size_t>(k)]; idx >= 0) q_out(idx) = v(k);
  }
  dofs = {p.block_dof_[static_cast<std::size_t>(b)][0], p.block_dof_[static_cast<std::size_t>(b)][1],
          p.block_dof_[static_cast<std::size_t>(b)][2]};
  return p;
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
