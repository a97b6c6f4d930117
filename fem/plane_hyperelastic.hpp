#pragma once
/// @file Total-Lagrangian hyperelasticity on T6 meshes (plane stress or plane strain).
///
/// DOF ordering, used throughout fem/: u = (u_x0, u_y0, u_x1, u_y1, ...), node-major.

#include "fem/material/material_response.hpp"
#include "fem/material/plane_law.hpp"
#include "mesh/tri_mesh.hpp"

#include <Eigen/Sparse>
#include <memory>
#include <vector>

namespace flexgrip::fem {

/// Strain and stress measures of one element (the worst quadrature point).
struct ElementState {
  double max_principal_strain = 0.0;  ///< largest principal Biot strain (stretch − 1), 3-D
  double von_mises = 0.0;             ///< largest von Mises Cauchy stress, Pa
};

/// Internal energy, forces and tangent of a T6 mesh. The mesh's geometry is copied into
/// quadrature data at construction; the object never reaches back into the mesh.
class PlaneHyperelastic {
public:
  PlaneHyperelastic(const mesh::TriMesh& mesh, std::shared_ptr<const MaterialLaw> law, PlaneMode mode);

  [[nodiscard]] int dof_count() const { return 2 * node_count_; }
  /// Strain energy, J (per the out-of-plane thickness of each element). +∞ if an element inverts.
  /// @param u  nodal displacements, 2N, m
  [[nodiscard]] double energy(const Eigen::VectorXd& u) const;
  /// Internal nodal forces f = ∂W/∂u, N.
  void internal_force(const Eigen::VectorXd& u, Eigen::VectorXd& f) const;
  /// Tangent K = ∂²W/∂u², N/m, as triplets appended to `out` (pattern independent of u).
  void tangent_triplets(const Eigen::VectorXd& u, std::vector<Eigen::Triplet<double>>& out) const;
  /// Strain and stress per element.
  [[nodiscard]] std::vector<ElementState> element_states(const Eigen::VectorXd& u) const;

private:
  struct Qp {
    Eigen::Matrix<double, 6, 2> grad;  // ∂N_a/∂X
    double weight;                     // w · det J · thickness, m³
  };
  template <class Visit>
  void for_each_qp(const Eigen::VectorXd& u, Visit&& visit) const;

  int node_count_;
  std::vector<std::array<int, 6>> elements_;
  std::vector<std::array<Qp, 6>> qps_;
  std::shared_ptr<const MaterialLaw> law_;
  PlaneMode mode_;
};

}  // namespace flexgrip::fem
