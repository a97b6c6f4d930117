#include "fem/leaf_spring.hpp"

#include "fem/rigid_block_problem.hpp"

#include <algorithm>

namespace flexgrip::fem {

LeafSpringResult solve_leaf_spring(const LeafSpring& leaf, std::shared_ptr<const MaterialLaw> law,
                                   const Eigen::Vector2d& tip_force, double tip_moment,
                                   const LeafSpringOptions& o) {
  if (!(leaf.length > 0.0) || !(leaf.width > 0.0) || !(leaf.thickness > 0.0))
    throw std::invalid_argument("leaf: length, width and thickness must all be > 0");
  if (leaf.thickness >= 0.25 * leaf.length)
    throw std::invalid_argument("leaf.thickness: must be below a quarter of the length for a leaf spring");
  const mesh::TriMesh m = mesh::mesh_strip(leaf.length, leaf.thickness, Eigen::Vector2d(0.5 * leaf.length, 0.0), 0.0,
                                           leaf.width, 1, o.mesh);
  const PlaneHyperelastic body(m, law, o.mode);
  PlaneBoundary bc;
  const auto& root = m.node_sets.at("root");
  if (o.root == RootSupport::clamped) {
    for (int n : root) bc.clamped.emplace_back(n, 0), bc.clamped.emplace_back(n, 1);
  } else {
    for (int n : root) bc.clamped.emplace_back(n, 0);
    const auto it = m.node_sets.find("root_mid");
    if (it == m.node_sets.end())
      throw std::invalid_argument("leaf mesh: divisions_across must be even for a beam-like root (a node on the axis)");
    bc.clamped.emplace_back(it->second.front(), 1);
  }
  RigidBlock2D tip;
  tip.reference = Eigen::Vector2d(leaf.length, 0.0);
  tip.nodes = m.node_sets.at("tip");
  tip.load = {tip_force.x(), tip_force.y(), tip_moment};
  bc.blocks.push_back(tip);
  const PlaneProblem problem(body, m, bc);

  NewtonSolver solver(o.newton, o.steps);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(problem.size());
  const SolveResult s = solver.solve(problem, q, 0.0, 1.0);
  LeafSpringResult r;
  r.status = s.status;
  r.load_reached = s.load_reached;
  r.message = s.message;
  const BlockReaction b = problem.block(0, q, s.load_reached);
  r.tip_displacement = b.displacement.head<2>();
  r.tip_rotation = b.displacement(2);
  for (const auto& e : body.element_states(problem.displacements(q, s.load_reached))) {
    r.max_principal_strain = std::max(r.max_principal_strain, e.max_principal_strain);
    r.max_von_mises = std::max(r.max_von_mises, e.von_mises);
  }
  r.dofs = problem.size();
  r.stats = solver.stats();
  return r;
}

}  // namespace flexgrip::fem
