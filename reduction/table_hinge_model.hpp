#pragma once
/// @file Table-driven hinge models: the thesis's Table VI stiffnesses, for comparison with
/// the FEM-derived models.

#include "mesh/hinge_geometry.hpp"

#include <vector>

namespace flexgrip::reduction {

/// A hinge as a linear rotational spring.
struct TableHingeModel {
  int id = 0;
  double stiffness = 0.0;  ///< K, N·m/rad
};

/// Thesis Table VI as printed ("k [n/degree]", really N·m/rad: thesis-notes §4).
[[nodiscard]] std::vector<TableHingeModel> thesis_table_vi_models();

/// Least-squares modulus E that makes K_i = E·h_i·t_i³/(12 L_i) fit the given stiffnesses,
/// minimising Σ (K_i/K_formula,i(E) − 1)² (relative error), Pa.
struct ModulusFit {
  double youngs_modulus = 0.0;      ///< Pa
  double max_relative_error = 0.0;  ///< max_i |K_formula,i/K_i − 1|
};

/// @param hinges  geometries, paired by position with `models`
[[nodiscard]] ModulusFit fit_modulus(const std::vector<mesh::HingeGeometry>& hinges, const std::vector<TableHingeModel>& models);

}  // namespace flexgrip::reduction
