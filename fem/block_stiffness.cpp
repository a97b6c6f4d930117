#include "fem/block_stiffness.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <chrono>

namespace flexgrip::fem {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

template <int Dim>
BlockStiffness<Dim>::BlockStiffness(const RigidBlockProblem<Dim>& base) : free_(base.with_free_block(0)), dofs_(free_.block_unknowns(0)) {}

template <int Dim>
Condenser::Condensed BlockStiffness<Dim>::condense_free(const Eigen::VectorXd& q_free, double load) {
  const auto t0 = std::chrono::steady_clock::now();
  Condenser::Condensed c = condenser_.condense(free_, q_free, load, dofs_);
  seconds_ += seconds_since(t0);
  ++count_;
  return c;
}

template <int Dim>
Eigen::MatrixXd BlockStiffness<Dim>::operator()(const RigidBlockProblem<Dim>& p, const Eigen::VectorXd& q, double load) {
  return condense_free(free_.unknowns_from(p, q, load), load).stiffness;
}

template <int Dim>
Eigen::VectorXd BlockStiffness<Dim>::rotation_rate(const Condenser::Condensed& c, BlockSupport support) const {
  const Eigen::Index r = c.stiffness.rows() - 1;
  return support == BlockSupport::pinned ? Eigen::VectorXd(c.response * c.stiffness.col(r))
                                         : Eigen::VectorXd(c.response.col(r) / c.response(dofs_.back(), r));
}

template <int Dim>
std::pair<Eigen::MatrixXd, Eigen::VectorXd> BlockStiffness<Dim>::stiffness_and_rate(const RigidBlockProblem<Dim>& p,
                                                                                    const Eigen::VectorXd& q, double load,
                                                                                    BlockSupport support) {
  const auto c = condense_free(free_.unknowns_from(p, q, load), load);
  return {c.stiffness, p.unknowns_from(free_, rotation_rate(c, support), 1.0)};
}

template <int Dim>
std::pair<Eigen::MatrixXd, Eigen::VectorXd> BlockStiffness<Dim>::unloaded(const RigidBlockProblem<Dim>& p, BlockSupport support) {
  const auto c = condense_free(Eigen::VectorXd::Zero(free_.size()), 1.0);
  unloaded_response_ = c.response;
  return {c.stiffness, p.unknowns_from(free_, rotation_rate(c, support), 1.0)};
}

template <int Dim>
Eigen::VectorXd BlockStiffness<Dim>::curvature(const RigidBlockProblem<Dim>& p, const Eigen::VectorXd& rate) {
  const auto t0 = std::chrono::steady_clock::now();
  constexpr double h = 0.002;
  Eigen::VectorXd gp, gm;
  double scale = 0.0;
  p.gradient(h * rate, h, gp, scale);
  p.gradient(-h * rate, -h, gm, scale);
  const Eigen::VectorXd R2 = (gp + gm) / (h * h);  // ∂Π/∂q vanishes at the unloaded state
  // R₂ as a force on the free problem's unknowns: node DOFs come first and are numbered alike
  // (one mesh, one set of clamps); p's prescribed block DOFs carry none
  const std::vector<int> own = p.block_unknowns(0);
  const auto nodal = static_cast<Eigen::Index>(p.size() - std::count_if(own.begin(), own.end(), [](int d) { return d >= 0; }));
  Eigen::VectorXd r = Eigen::VectorXd::Zero(free_.size());
  r.head(nodal) = R2.head(nodal);
  for (std::size_t k = 0; k < own.size(); ++k)
    if (own[k] >= 0) r(dofs_[k]) = R2(own[k]);
  const Eigen::VectorXd q2 = -p.unknowns_from(free_, held(p, condenser_.solve(r)), 1.0);
  seconds_ += seconds_since(t0);
  return q2;
}

template <int Dim>
Eigen::VectorXd BlockStiffness<Dim>::unit_response(const RigidBlockProblem<Dim>& p, int k) const {
  return p.unknowns_from(free_, held(p, unloaded_response_.col(k)), 1.0);
}

template <int Dim>
Eigen::VectorXd BlockStiffness<Dim>::held(const RigidBlockProblem<Dim>& p, const Eigen::VectorXd& y) const {
  const std::vector<int> own = p.block_unknowns(0);
  std::vector<std::size_t> P;
  for (std::size_t k = 0; k < own.size(); ++k)
    if (own[k] < 0) P.push_back(k);
  const auto n = static_cast<Eigen::Index>(P.size());
  Eigen::MatrixXd XPP(n, n), XP(y.size(), n);
  Eigen::VectorXd yP(n);
  for (Eigen::Index a = 0; a < n; ++a) {
    const std::size_t ka = P[static_cast<std::size_t>(a)];
    XP.col(a) = unloaded_response_.col(static_cast<Eigen::Index>(ka));
    yP(a) = y(dofs_[ka]);
    for (Eigen::Index b = 0; b < n; ++b)
      XPP(a, b) = unloaded_response_(dofs_[ka], static_cast<Eigen::Index>(P[static_cast<std::size_t>(b)]));
  }
  return y - XP * XPP.partialPivLu().solve(yP);
}

template class BlockStiffness<2>;
template class BlockStiffness<3>;

}  // namespace flexgrip::fem
