#include "fem/condensed_hinge.hpp"

#include "fem/threads.hpp"

#include <stdexcept>

namespace flexgrip::fem {

namespace {

/// The block DOFs the mechanism sets: u_x, u_y and the rotation about the hinge's axis.
template <int Dim>
constexpr std::array<int, 3> planar_block_dofs() {
  if constexpr (Dim == 2)
    return {0, 1, 2};
  else
    return {0, 1, 5};
}

/// The hinge's boundary with the moving block's master at `reference`, its planar DOFs
/// prescribed to `pose` (or every DOF free and unloaded).
template <int Dim>
Boundary<Dim> pose_boundary(const typename HyperelasticBody<Dim>::Mesh& mesh, const Eigen::Vector2d& reference,
                            const Eigen::Vector3d* pose) {
  Boundary<Dim> bc = hinge_boundary<Dim>(mesh, BlockSupport::free, 0.0, 0.0);
  RigidBlock<Dim>& b = bc.blocks.front();
  b.prescribed.fill(std::nullopt);
  b.load.fill(0.0);
  b.reference.setZero();
  b.reference.template head<2>() = reference;
  if (pose)
    for (int k = 0; k < 3; ++k) b.prescribed[static_cast<std::size_t>(planar_block_dofs<Dim>()[static_cast<std::size_t>(k)])] = (*pose)(k);
  return bc;
}

}  // namespace

template <int Dim>
CondensedHinge<Dim>::CondensedHinge(const mesh::HingeGeometry& hinge, std::shared_ptr<const MaterialLaw> law,
                                    const HingeAnalysisOptions& options, const Eigen::Vector2d& reference, double modulus_scale)
    : hinge_(hinge), options_(options), reference_(reference), scale_(modulus_scale) {
  hinge.validate();
  if (!(modulus_scale > 0.0 && std::isfinite(modulus_scale)))
    throw std::invalid_argument("CondensedHinge: modulus_scale must be > 0 and finite");
  mesh_ = std::make_unique<Mesh>(hinge_mesh<Dim>(hinge, options));
  body_ = std::make_unique<HyperelasticBody<Dim>>(*mesh_, std::move(law), options.mode);
  free_ = std::make_unique<RigidBlockProblem<Dim>>(*body_, *mesh_, pose_boundary<Dim>(*mesh_, reference, nullptr));
  const std::vector<int> block = free_->block_unknowns(0);
  for (int k = 0; k < 3; ++k)
    pose_dofs_[static_cast<std::size_t>(k)] = block[static_cast<std::size_t>(planar_block_dofs<Dim>()[static_cast<std::size_t>(k)])];
  state_ = Eigen::VectorXd::Zero(free_->size());
  condenser_ = std::make_unique<Condenser>();
}

template <int Dim>
CondensedHinge<Dim>::CondensedHinge(CondensedHinge&&) noexcept = default;
template <int Dim>
CondensedHinge<Dim>& CondensedHinge<Dim>::operator=(CondensedHinge&&) noexcept = default;
template <int Dim>
CondensedHinge<Dim>::~CondensedHinge() = default;

template <int Dim>
SolveResult CondensedHinge<Dim>::place(const Pose& pose) {
  const SerialOpenMp serial;
  const RigidBlockProblem<Dim> held(*body_, *mesh_, pose_boundary<Dim>(*mesh_, reference_, &pose));
  NewtonSolver solver(options_.newton);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(held.size());
  const SolveResult r = solver.solve(held, q, 0.0, 1.0);
  if (r.converged) state_ = free_->unknowns_from(held, q, 1.0);
  return r;
}

template <int Dim>
SolveResult CondensedHinge<Dim>::relax() {
  const SerialOpenMp serial;
  const Pose at = pose();
  const RigidBlockProblem<Dim> held(*body_, *mesh_, pose_boundary<Dim>(*mesh_, reference_, &at));
  NewtonSolver solver(options_.newton);
  Eigen::VectorXd q = held.unknowns_from(*free_, state_, 0.0);
  const SolveResult r = solver.solve(held, q, 1.0, 1.0);
  if (r.converged) state_ = free_->unknowns_from(held, q, 1.0);
  return r;
}

template <int Dim>
typename CondensedHinge<Dim>::Linearisation CondensedHinge<Dim>::linearise() {
  const SerialOpenMp serial;
  Linearisation l;
  Eigen::VectorXd g;
  double force_scale = 0.0;
  l.energy = scale_ * free_->energy_and_gradient(state_, 0.0, g, force_scale);
  const std::vector<int> dofs(pose_dofs_.begin(), pose_dofs_.end());
  const Condenser::Condensed c = condenser_->condense(*free_, state_, 0.0, dofs);
  l.relaxation = condenser_->solve(g);
  l.response = c.response;
  Pose relaxed;
  for (int k = 0; k < 3; ++k) {
    l.force(k) = scale_ * g(pose_dofs_[static_cast<std::size_t>(k)]);
    relaxed(k) = l.relaxation(pose_dofs_[static_cast<std::size_t>(k)]);
  }
  l.stiffness = scale_ * c.stiffness;
  l.residual = l.stiffness * relaxed;
  for (int k : pose_dofs_) g(k) = 0.0;
  l.interior_residual = force_scale > 0.0 ? g.norm() / force_scale : g.norm();
  return l;
}

template <int Dim>
Eigen::VectorXd CondensedHinge<Dim>::trial(const Linearisation& l, const Pose& step, double alpha, const Pose& pose) const {
  Pose relaxed;
  for (int k = 0; k < 3; ++k) relaxed(k) = l.relaxation(pose_dofs_[static_cast<std::size_t>(k)]);
  // the unscaled K_c: H⁻¹E K_c is independent of the modulus scale
  const Pose held = (l.stiffness / scale_) * (step + relaxed);
  Eigen::VectorXd out = state_ + alpha * (l.response * held - l.relaxation);
  for (int k = 0; k < 3; ++k) out(pose_dofs_[static_cast<std::size_t>(k)]) = pose(k);
  return out;
}

template <int Dim>
double CondensedHinge<Dim>::energy(const Eigen::VectorXd& state) const {
  return scale_ * free_->energy(state, 0.0);
}

template <int Dim>
void CondensedHinge<Dim>::accept(Eigen::VectorXd state) {
  state_ = std::move(state);
}

template <int Dim>
typename CondensedHinge<Dim>::Pose CondensedHinge<Dim>::pose() const {
  Pose p;
  for (int k = 0; k < 3; ++k) p(k) = state_(pose_dofs_[static_cast<std::size_t>(k)]);
  return p;
}

template <int Dim>
Eigen::VectorXd CondensedHinge<Dim>::displacements(const Eigen::VectorXd& state) const {
  return free_->displacements(state, 0.0);
}

template <int Dim>
std::vector<ElementState> CondensedHinge<Dim>::element_states() const {
  return body_->element_states(displacements());
}

template <int Dim>
Eigen::VectorXd CondensedHinge<Dim>::response_to(const Linearisation& l, const Pose& step) const {
  return state_ + l.response * ((l.stiffness / scale_) * step);
}

template <int Dim>
double CondensedHinge<Dim>::small_angle_stiffness() {
  const SerialOpenMp serial;
  const std::vector<int> dofs(pose_dofs_.begin(), pose_dofs_.end());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(free_->size());
  const Eigen::Matrix3d K = condenser_->stiffness(*free_, zero, 0.0, dofs);
  return scale_ / K.inverse()(2, 2);
}

template class CondensedHinge<2>;
template class CondensedHinge<3>;

}  // namespace flexgrip::fem
