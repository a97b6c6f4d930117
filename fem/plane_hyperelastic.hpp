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
  using ElementMatrix = Eigen::Matrix<double, 12, 12>;
  using ElementVector = Eigen::Matrix<double, 12, 1>;
  /// Calls visit(e, nodes, K_e, f_e) for every element with its tangent (N/m) and internal force
  /// (N), element DOFs ordered (u_x0, u_y0, ..., u_x5, u_y5).
  template <class Visit>
  void for_each_element(const Eigen::VectorXd& u, Visit&& visit) const;
  /// Element connectivity.
  [[nodiscard]] const std::vector<std::array<int, 6>>& elements() const { return elements_; }
  /// Strain and stress per element.
  [[nodiscard]] std::vector<ElementState> element_states(const Eigen::VectorXd& u) const;

private:
  void element_matrix(std::size_t e, const Eigen::VectorXd& u, ElementMatrix& ke, ElementVector& fe) const;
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

template <class Visit>
void PlaneHyperelastic::for_each_element(const Eigen::VectorXd& u, Visit&& visit) const {
  ElementMatrix ke;
  ElementVector fe;
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    element_matrix(e, u, ke, fe);
    visit(e, elements_[e], ke, fe);
  }
}

}  // namespace flexgrip::fem
