#include "fem/rigid_block_problem.hpp"
#include "errors/errors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace flexgrip::fem {

namespace {

/// Rotation of a block and its derivatives in the block's angle DOFs.
template <int Dim>
struct Rotation;

template <>
struct Rotation<2> {
  static constexpr int count = 1;
  using Angles = Eigen::Matrix<double, 1, 1>;
  /// ∂^n R/∂θ^n
  static Eigen::Matrix2d derivative(const Angles& a, int n) {
    const double t = a(0) + n * 0.5 * std::numbers::pi;  // each derivative advances the angle by π/2
    Eigen::Matrix2d R;
    R << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
    return R;
  }
  static Eigen::Matrix2d R(const Angles& a) { return derivative(a, 0); }
  static Eigen::Matrix2d dR(const Angles& a, int) { return derivative(a, 1); }
  static Eigen::Matrix2d d2R(const Angles& a, int, int) { return derivative(a, 2); }
};

template <>
struct Rotation<3> {
  static constexpr int count = 3;
  using Angles = Eigen::Vector3d;
  /// n-th derivative of the elementary rotation about `axis` (0 x, 1 y, 2 z) by `t`
  static Eigen::Matrix3d elementary(int axis, double t, int n) {
    const double s = t + n * 0.5 * std::numbers::pi;  // d/dt (cos t, sin t) = (cos, sin)(t + π/2)
    const double c = std::cos(s), si = std::sin(s);
    Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    E(i, i) = c;
    E(i, j) = -si;
    E(j, i) = si;
    E(j, j) = c;
    if (n == 0) E(axis, axis) = 1.0;
    return E;
  }
  /// R = R_z(c) R_y(b) R_x(a) differentiated n_a, n_b, n_c times
  static Eigen::Matrix3d derivative(const Angles& a, int na, int nb, int nc) {
    return elementary(2, a(2), nc) * elementary(1, a(1), nb) * elementary(0, a(0), na);
  }
  static Eigen::Matrix3d R(const Angles& a) { return derivative(a, 0, 0, 0); }
  static Eigen::Matrix3d dR(const Angles& a, int k) { return derivative(a, k == 0, k == 1, k == 2); }
  static Eigen::Matrix3d d2R(const Angles& a, int k, int l) {
    return derivative(a, (k == 0) + (l == 0), (k == 1) + (l == 1), (k == 2) + (l == 2));
  }
};

template <int Dim>
typename Rotation<Dim>::Angles angles_of(const Eigen::Matrix<double, block_dofs<Dim>, 1>& v) {
  return v.template tail<Rotation<Dim>::count>();
}

}  // namespace

template <int Dim>
RigidBlockProblem<Dim>::RigidBlockProblem(const Body& body, const Mesh& mesh, Boundary<Dim> boundary)
    : body_(body), X_(mesh.nodes), boundary_(std::move(boundary)) {
  build_map();
}

template <int Dim>
void RigidBlockProblem<Dim>::set_block(int b, const RigidBlock<Dim>& block) {
  RigidBlock<Dim>& old = boundary_.blocks[static_cast<std::size_t>(b)];
  bool same_unknowns = old.nodes == block.nodes;
  for (int k = 0; k < nb; ++k)
    same_unknowns = same_unknowns &&
                    old.prescribed[static_cast<std::size_t>(k)].has_value() == block.prescribed[static_cast<std::size_t>(k)].has_value();
  old = block;
  if (same_unknowns) return;  // new values or loads only: the unknowns and the tangent's pattern stay
  build_map();
  slot_.clear();
}

template <int Dim>
void RigidBlockProblem<Dim>::build_map() {
  const int n = static_cast<int>(X_.rows());
  constexpr int free_dof = -3;
  node_dof_.assign(static_cast<std::size_t>(Dim * n), free_dof);
  slave_block_.assign(static_cast<std::size_t>(n), -1);
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b)
    for (int s : boundary_.blocks[b].nodes) {
      if (slave_block_[static_cast<std::size_t>(s)] >= 0)
        throw flexgrip::InputError("boundary: node " + std::to_string(s) + " is not valid; it belongs to two rigid blocks");
      slave_block_[static_cast<std::size_t>(s)] = static_cast<int>(b);
      for (int c = 0; c < Dim; ++c) node_dof_[static_cast<std::size_t>(Dim * s + c)] = -2;
    }
  for (const auto& [node, comp] : boundary_.clamped) {
    if (slave_block_[static_cast<std::size_t>(node)] >= 0)
      throw flexgrip::InputError("boundary: node " + std::to_string(node) + " is not valid; it is clamped and on a rigid block");
    node_dof_[static_cast<std::size_t>(Dim * node + comp)] = -1;
  }
  unknowns_ = 0;
  for (int& d : node_dof_)
    if (d == free_dof) d = unknowns_++;
  block_dof_.assign(boundary_.blocks.size(), {});
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b)
    for (int k = 0; k < nb; ++k)
      block_dof_[b][static_cast<std::size_t>(k)] = boundary_.blocks[b].prescribed[static_cast<std::size_t>(k)] ? -1 : unknowns_++;
}

template <int Dim>
typename RigidBlockProblem<Dim>::BlockVector RigidBlockProblem<Dim>::block_values(int b, const Eigen::VectorXd& q, double load) const {
  BlockVector d;
  const auto& blk = boundary_.blocks[static_cast<std::size_t>(b)];
  for (int k = 0; k < nb; ++k) {
    const int idx = block_dof_[static_cast<std::size_t>(b)][static_cast<std::size_t>(k)];
    d(k) = idx >= 0 ? q(idx) : load * *blk.prescribed[static_cast<std::size_t>(k)];
  }
  return d;
}

template <int Dim>
Eigen::VectorXd RigidBlockProblem<Dim>::displacements(const Eigen::VectorXd& q, double load) const {
  const int n = static_cast<int>(X_.rows());
  Eigen::VectorXd u = Eigen::VectorXd::Zero(Dim * n);
  std::vector<BlockVector> bv;
  std::vector<Eigen::Matrix<double, Dim, Dim>> R;
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b) {
    bv.push_back(block_values(static_cast<int>(b), q, load));
    R.push_back(Rotation<Dim>::R(angles_of<Dim>(bv.back())));
  }
  for (int i = 0; i < n; ++i) {
    const int b = slave_block_[static_cast<std::size_t>(i)];
    if (b >= 0) {
      const Vec r = X_.row(i).transpose() - boundary_.blocks[static_cast<std::size_t>(b)].reference;
      u.template segment<Dim>(Dim * i) = bv[static_cast<std::size_t>(b)].template head<Dim>() +
                                         (R[static_cast<std::size_t>(b)] - Eigen::Matrix<double, Dim, Dim>::Identity()) * r;
    } else {
      for (int c = 0; c < Dim; ++c) {
        const int d = node_dof_[static_cast<std::size_t>(Dim * i + c)];
        u(Dim * i + c) = d >= 0 ? q(d) : 0.0;
      }
    }
  }
  return u;
}

template <int Dim>
double RigidBlockProblem<Dim>::minus_load_work(double w, const Eigen::VectorXd& q, double load) const {
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b)
    for (int k = 0; k < nb; ++k)
      if (const int idx = block_dof_[b][static_cast<std::size_t>(k)]; idx >= 0)
        w -= load * boundary_.blocks[b].load[static_cast<std::size_t>(k)] * q(idx);
  return w;
}

template <int Dim>
double RigidBlockProblem<Dim>::energy(const Eigen::VectorXd& q, double load) const {
  return minus_load_work(body_.energy(displacements(q, load)), q, load);
}

template <int Dim>
void RigidBlockProblem<Dim>::gradient(const Eigen::VectorXd& q, double load, Eigen::VectorXd& g, double& force_scale) const {
  Eigen::VectorXd f;
  body_.internal_force(displacements(q, load), f);
  gather_gradient(q, load, f, g, force_scale);
}

template <int Dim>
double RigidBlockProblem<Dim>::energy_and_gradient(const Eigen::VectorXd& q, double load, Eigen::VectorXd& g, double& force_scale) const {
  Eigen::VectorXd f;
  const double w = body_.energy_and_internal_force(displacements(q, load), f);
  gather_gradient(q, load, f, g, force_scale);
  return minus_load_work(w, q, load);
}

template <int Dim>
void RigidBlockProblem<Dim>::gather_gradient(const Eigen::VectorXd& q, double load, const Eigen::VectorXd& f, Eigen::VectorXd& g,
                                             double& force_scale) const {
  force_scale = f.norm();
  g.setZero(unknowns_);
  const int n = static_cast<int>(X_.rows());
  std::vector<BlockVector> bv;
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b) bv.push_back(block_values(static_cast<int>(b), q, load));
  for (int i = 0; i < n; ++i) {
    const int b = slave_block_[static_cast<std::size_t>(i)];
    const Vec fi = f.template segment<Dim>(Dim * i);
    if (b < 0) {
      for (int c = 0; c < Dim; ++c)
        if (const int d = node_dof_[static_cast<std::size_t>(Dim * i + c)]; d >= 0) g(d) += fi(c);
      continue;
    }
    const auto& blk = boundary_.blocks[static_cast<std::size_t>(b)];
    const Vec r = X_.row(i).transpose() - blk.reference;
    const auto& idx = block_dof_[static_cast<std::size_t>(b)];
    for (int c = 0; c < Dim; ++c)
      if (idx[static_cast<std::size_t>(c)] >= 0) g(idx[static_cast<std::size_t>(c)]) += fi(c);
    for (int k = 0; k < Rotation<Dim>::count; ++k)
      if (const int d = idx[static_cast<std::size_t>(Dim + k)]; d >= 0)
        g(d) += fi.dot(Rotation<Dim>::dR(angles_of<Dim>(bv[static_cast<std::size_t>(b)]), k) * r);
  }
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b)
    for (int k = 0; k < nb; ++k)
      if (const int idx = block_dof_[b][static_cast<std::size_t>(k)]; idx >= 0) {
        const double applied = load * boundary_.blocks[b].load[static_cast<std::size_t>(k)];
        g(idx) -= applied;
        force_scale = std::max(force_scale, std::abs(applied));
      }
}

template <int Dim>
void RigidBlockProblem<Dim>::hessian(const Eigen::VectorXd& q, double load, SparseMatrix& H) const {
  SparseMatrix lower;
  hessian_lower(q, load, lower);
  H = lower.selfadjointView<Eigen::Lower>();
}

template <int Dim>
void RigidBlockProblem<Dim>::hessian_lower(const Eigen::VectorXd& q, double load, SparseMatrix& H) const {
  constexpr int nrot = Rotation<Dim>::count;
  const Eigen::VectorXd u = displacements(q, load);
  std::vector<BlockVector> bv;
  std::vector<std::array<Eigen::Matrix<double, Dim, Dim>, nrot>> dR(boundary_.blocks.size());
  std::vector<std::array<std::array<Eigen::Matrix<double, Dim, Dim>, nrot>, nrot>> d2R(boundary_.blocks.size());
  for (std::size_t b = 0; b < boundary_.blocks.size(); ++b) {
    bv.push_back(block_values(static_cast<int>(b), q, load));
    for (int p = 0; p < nrot; ++p) {
      dR[b][static_cast<std::size_t>(p)] = Rotation<Dim>::dR(angles_of<Dim>(bv[b]), p);
      for (int s = 0; s < nrot; ++s)
        d2R[b][static_cast<std::size_t>(p)][static_cast<std::size_t>(s)] = Rotation<Dim>::d2R(angles_of<Dim>(bv[b]), p, s);
    }
  }
  // each node DOF as a combination Σ c·q_idx of unknowns (slaves: translation and rotations)
  struct Term {
    int idx;
    double c;
  };
  using Terms = std::array<Term, 1 + nrot>;
  auto terms = [&](int node, int comp, Terms& out) -> int {
    const int b = slave_block_[static_cast<std::size_t>(node)];
    if (b < 0) {
      const int d = node_dof_[static_cast<std::size_t>(Dim * node + comp)];
      if (d < 0) return 0;
      out[0] = {d, 1.0};
      return 1;
    }
    const auto& blk = boundary_.blocks[static_cast<std::size_t>(b)];
    const auto& idx = block_dof_[static_cast<std::size_t>(b)];
    int n = 0;
    if (idx[static_cast<std::size_t>(comp)] >= 0) out[static_cast<std::size_t>(n++)] = {idx[static_cast<std::size_t>(comp)], 1.0};
    const Vec r = X_.row(node).transpose() - blk.reference;
    for (int k = 0; k < nrot; ++k)
      if (const int d = idx[static_cast<std::size_t>(Dim + k)]; d >= 0) {
        const Vec dr = dR[static_cast<std::size_t>(b)][static_cast<std::size_t>(k)] * r;
        out[static_cast<std::size_t>(n++)] = {d, dr(comp)};
      }
    return n;
  };
  constexpr int ned = Body::element_dofs;
  std::array<Terms, ned> t{};
  std::array<int, ned> nt{};
  // One element's contributions in their fixed order, emit(P, R, i, j, c) with P ≥ R: c·K_e(i, j)
  // lands on the stored lower-triangle entry (P, R).
  const auto element_pairs = [&](const typename Body::Connectivity& nodes, const auto& emit) {
    bool slaves = false;
    for (int a = 0; a < Body::nodes_per_element; ++a) {
      slaves = slaves || slave_block_[static_cast<std::size_t>(nodes[static_cast<std::size_t>(a)])] >= 0;
      for (int c = 0; c < Dim; ++c)
        nt[static_cast<std::size_t>(Dim * a + c)] = terms(nodes[static_cast<std::size_t>(a)], c, t[static_cast<std::size_t>(Dim * a + c)]);
    }
    if (!slaves) {
      // each element DOF is one unknown or none, distinct DOFs distinct unknowns: the pair
      // (i, j ≤ i) is the one contribution to the stored entry (max, min) of its unknowns
      for (int i = 0; i < ned; ++i) {
        if (nt[static_cast<std::size_t>(i)] == 0) continue;
        const int P = t[static_cast<std::size_t>(i)][0].idx;
        for (int j = 0; j <= i; ++j) {
          if (nt[static_cast<std::size_t>(j)] == 0) continue;
          const int R = t[static_cast<std::size_t>(j)][0].idx;
          emit(std::max(P, R), std::min(P, R), i, j, 1.0);
        }
      }
      return;
    }
    // a block's slaves share its unknowns: every ordered pair, the lower triangle kept
    for (int i = 0; i < ned; ++i)
      for (int ti = 0; ti < nt[static_cast<std::size_t>(i)]; ++ti)
        for (int j = 0; j < ned; ++j)
          for (int tj = 0; tj < nt[static_cast<std::size_t>(j)]; ++tj) {
            const Term& p = t[static_cast<std::size_t>(i)][static_cast<std::size_t>(ti)];
            const Term& r = t[static_cast<std::size_t>(j)][static_cast<std::size_t>(tj)];
            if (p.idx >= r.idx) emit(p.idx, r.idx, i, j, p.c * r.c);
          }
  };
  // the blocks' rotation-rotation entries (their geometric terms), emit(P, R, b, p, s)
  const auto block_pairs = [&](const auto& emit) {
    for (std::size_t b = 0; b < boundary_.blocks.size(); ++b)
      for (int p = 0; p < nrot; ++p)
        for (int s = 0; s < nrot; ++s) {
          const int ip = block_dof_[b][static_cast<std::size_t>(Dim + p)], is = block_dof_[b][static_cast<std::size_t>(Dim + s)];
          if (ip >= 0 && is >= 0 && ip >= is) emit(ip, is, b, p, s);
        }
  };

  const bool first = slot_.empty();
  if (first) {
    // the pattern from the connectivity alone: rows per column counted, filled, sorted, unique
    std::vector<int> start(static_cast<std::size_t>(unknowns_) + 1, 0);
    const auto count = [&](int, int R, auto...) { ++start[static_cast<std::size_t>(R) + 1]; };
    for (const auto& nodes : body_.elements()) element_pairs(nodes, count);
    block_pairs(count);
    for (int c = 0; c < unknowns_; ++c) start[static_cast<std::size_t>(c) + 1] += start[static_cast<std::size_t>(c)];
    std::vector<int> rows(static_cast<std::size_t>(start.back()));
    std::vector<int> fill(start.begin(), start.end() - 1);
    const auto place = [&](int P, int R, auto...) { rows[static_cast<std::size_t>(fill[static_cast<std::size_t>(R)]++)] = P; };
    for (const auto& nodes : body_.elements()) element_pairs(nodes, place);
    block_pairs(place);
    pattern_.resize(unknowns_, unknowns_);
    std::vector<int> outer(static_cast<std::size_t>(unknowns_) + 1, 0);
    std::size_t nnz = 0;
    for (int c = 0; c < unknowns_; ++c) {
      const auto begin = rows.begin() + start[static_cast<std::size_t>(c)], end = rows.begin() + start[static_cast<std::size_t>(c) + 1];
      std::sort(begin, end);
      const auto last = std::unique(begin, end);
      std::copy(begin, last, rows.begin() + static_cast<std::ptrdiff_t>(nnz));
      nnz += static_cast<std::size_t>(last - begin);
      outer[static_cast<std::size_t>(c) + 1] = static_cast<int>(nnz);
    }
    pattern_.resizeNonZeros(static_cast<Eigen::Index>(nnz));
    std::copy(outer.begin(), outer.end(), pattern_.outerIndexPtr());
    std::copy(rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(nnz), pattern_.innerIndexPtr());
    std::fill(pattern_.valuePtr(), pattern_.valuePtr() + nnz, 0.0);
    slot_.reserve(static_cast<std::size_t>(start.back()));
  }
  // reuse H's storage when it already holds this pattern (a 3-D tangent is tens of MB)
  const bool same = H.rows() == unknowns_ && H.cols() == unknowns_ && H.isCompressed() && H.nonZeros() == pattern_.nonZeros() &&
                    std::equal(H.outerIndexPtr(), H.outerIndexPtr() + unknowns_ + 1, pattern_.outerIndexPtr());
  if (!same) H = pattern_;
  double* values = H.valuePtr();
  std::fill(values, values + H.nonZeros(), 0.0);
  std::size_t k = 0;
  auto add = [&](int r, int c, double v) {  // r ≥ c; the first call finds each contribution's slot
    if (first) {
      const int* begin = H.innerIndexPtr() + H.outerIndexPtr()[c];
      const int* end = H.innerIndexPtr() + H.outerIndexPtr()[c + 1];
      slot_.push_back(static_cast<int>(std::lower_bound(begin, end, r) - H.innerIndexPtr()));
    }
    values[slot_[k++]] += v;
  };
  // geometric term of the block rotations: ∂²u_s/∂a_k∂a_l = (∂²R/∂a_k∂a_l) r, weighted by the
  // slave's internal force
  std::vector<Eigen::Matrix<double, nrot, nrot>> geometric(boundary_.blocks.size(), Eigen::Matrix<double, nrot, nrot>::Zero());
  body_.for_each_element(u, [&](std::size_t, const typename Body::Connectivity& nodes, const typename Body::ElementMatrix& ke,
                                const typename Body::ElementVector& fe) {
    element_pairs(nodes, [&](int P, int R, int i, int j, double c) { add(P, R, c * ke(i, j)); });
    for (int a = 0; a < Body::nodes_per_element; ++a) {
      const int node = nodes[static_cast<std::size_t>(a)];
      const int b = slave_block_[static_cast<std::size_t>(node)];
      if (b < 0) continue;
      const Vec r = X_.row(node).transpose() - boundary_.blocks[static_cast<std::size_t>(b)].reference;
      const Vec fa = fe.template segment<Dim>(Dim * a);
      for (int p = 0; p < nrot; ++p)
        for (int s = 0; s < nrot; ++s)
          geometric[static_cast<std::size_t>(b)](p, s) +=
              fa.dot(d2R[static_cast<std::size_t>(b)][static_cast<std::size_t>(p)][static_cast<std::size_t>(s)] * r);
    }
  });
  block_pairs([&](int P, int R, std::size_t b, int p, int s) { add(P, R, geometric[b](p, s)); });
}

template <int Dim>
RigidBlockProblem<Dim> RigidBlockProblem<Dim>::with_free_block(int b) const {
  RigidBlockProblem p = *this;
  RigidBlock<Dim> blk = boundary_.blocks[static_cast<std::size_t>(b)];
  for (int k = 0; k < nb; ++k) {
    blk.prescribed[static_cast<std::size_t>(k)].reset();
    blk.load[static_cast<std::size_t>(k)] = 0.0;
  }
  p.set_block(b, blk);
  return p;
}

template <int Dim>
Eigen::VectorXd RigidBlockProblem<Dim>::unknowns_from(const RigidBlockProblem& other, const Eigen::VectorXd& q, double load) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(unknowns_);
  for (std::size_t i = 0; i < node_dof_.size(); ++i)
    if (node_dof_[i] >= 0 && other.node_dof_[i] >= 0) out(node_dof_[i]) = q(other.node_dof_[i]);
  for (std::size_t c = 0; c < boundary_.blocks.size(); ++c) {
    const BlockVector v = other.block_values(static_cast<int>(c), q, load);
    for (int k = 0; k < nb; ++k)
      if (const int idx = block_dof_[c][static_cast<std::size_t>(k)]; idx >= 0) out(idx) = v(k);
  }
  return out;
}

template <int Dim>
std::vector<int> RigidBlockProblem<Dim>::block_unknowns(int b) const {
  const auto& d = block_dof_[static_cast<std::size_t>(b)];
  return {d.begin(), d.end()};
}

template <int Dim>
BlockReaction<Dim> RigidBlockProblem<Dim>::block(int b, const Eigen::VectorXd& q, double load) const {
  Eigen::VectorXd f;
  body_.internal_force(displacements(q, load), f);
  const auto& blk = boundary_.blocks[static_cast<std::size_t>(b)];
  BlockReaction<Dim> r;
  r.displacement = block_values(b, q, load);
  r.force.setZero();
  const auto angles = angles_of<Dim>(r.displacement);
  for (int s : blk.nodes) {
    const Vec fs = f.template segment<Dim>(Dim * s);
    const Vec rs = X_.row(s).transpose() - blk.reference;
    r.force.template head<Dim>() += fs;
    for (int k = 0; k < Rotation<Dim>::count; ++k) r.force(Dim + k) += fs.dot(Rotation<Dim>::dR(angles, k) * rs);
  }
  return r;
}

template class RigidBlockProblem<2>;
template class RigidBlockProblem<3>;

}  // namespace flexgrip::fem
