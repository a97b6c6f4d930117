#include "fem/leaf_spring.hpp"
#include "errors/errors.hpp"

#include "fem/rigid_block_problem.hpp"

#include <algorithm>

namespace flexgrip::fem {

template <int Dim>
LeafSpringResult solve_leaf_spring(const LeafSpring& leaf, std::shared_ptr<const MaterialLaw> law, const Eigen::Vector2d& tip_force,
                                   double tip_moment, const LeafSpringOptions& o) {
  if (!(leaf.length > 0.0) || !(leaf.width > 0.0) || !(leaf.thickness > 0.0))
    throw flexgrip::InputError("leaf: length, width and thickness must all be > 0");
  if (leaf.thickness >= 0.25 * leaf.length)
    throw flexgrip::InputError("leaf.thickness: must be below a quarter of the length for a leaf spring");
  typename HyperelasticBody<Dim>::Mesh m;
  if constexpr (Dim == 2) {
    m = mesh::mesh_strip(leaf.length, leaf.thickness, Eigen::Vector2d(0.5 * leaf.length, 0.0), 0.0, leaf.width, 1, o.mesh);
  } else {
    mesh::PlateFrame f;
    f.centre = Eigen::Vector3d(0.5 * leaf.length, 0.0, 0.0);
    m = mesh::mesh_plate(leaf.length, -0.5 * leaf.width, 0.5 * leaf.width, leaf.thickness, f, 1, o.mesh_3d);
  }
  const HyperelasticBody<Dim> body(m, law, o.mode);
  Boundary<Dim> bc;
  const auto& root = m.node_sets.at("root");
  if (o.root == RootSupport::clamped) {
    for (int n : root)
      for (int c = 0; c < Dim; ++c) bc.clamped.emplace_back(n, c);
  } else {
    // plane sections with free lateral contraction: the axial DOF on the whole root face, the
    // transverse one on the mid-surface only, and (3-D) the width direction at its centre
    for (int n : root) bc.clamped.emplace_back(n, 0);
    const auto mid = m.node_sets.find("root_mid");
    if (mid == m.node_sets.end())
      throw flexgrip::InputError("leaf mesh: an even number of elements through the thickness is needed for a beam-like root");
    if constexpr (Dim == 2) {
      bc.clamped.emplace_back(mid->second.front(), 1);
    } else {
      for (int n : mid->second) bc.clamped.emplace_back(n, 1);
      const auto centre = m.node_sets.find("root_centre");
      if (centre == m.node_sets.end())
        throw flexgrip::InputError("leaf mesh: an even number of elements across the width is needed for a beam-like root");
      bc.clamped.emplace_back(centre->second.front(), 2);
    }
  }
  RigidBlock<Dim> tip;
  tip.reference.setZero();
  tip.reference(0) = leaf.length;
  tip.nodes = m.node_sets.at("tip");
  tip.load[0] = tip_force.x();
  tip.load[1] = tip_force.y();
  tip.load[static_cast<std::size_t>(block_dofs<Dim> - 1)] = tip_moment;  // about z
  bc.blocks.push_back(tip);
  const RigidBlockProblem<Dim> problem(body, m, bc);

  NewtonSolver solver(o.newton, o.steps);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(problem.size());
  const SolveResult s = solver.solve(problem, q, 0.0, 1.0);
  LeafSpringResult r;
  r.converged = s.converged;
  r.load_reached = s.load_reached;
  r.message = s.message;
  const BlockReaction<Dim> b = problem.block(0, q, s.load_reached);
  r.tip_displacement.head<Dim>() = b.displacement.template head<Dim>();
  r.tip_rotation = b.displacement(block_dofs<Dim> - 1);
  if constexpr (Dim == 3) r.tip_angles = b.displacement.template tail<3>();
  for (const auto& e : body.element_states(problem.displacements(q, s.load_reached))) {
    r.max_principal_strain = std::max(r.max_principal_strain, e.max_principal_strain);
    r.max_von_mises = std::max(r.max_von_mises, e.von_mises);
  }
  r.dofs = problem.size();
  r.stats = solver.stats();
  return r;
}

template LeafSpringResult solve_leaf_spring<2>(const LeafSpring&, std::shared_ptr<const MaterialLaw>, const Eigen::Vector2d&, double,
                                               const LeafSpringOptions&);
template LeafSpringResult solve_leaf_spring<3>(const LeafSpring&, std::shared_ptr<const MaterialLaw>, const Eigen::Vector2d&, double,
                                               const LeafSpringOptions&);

}  // namespace flexgrip::fem
