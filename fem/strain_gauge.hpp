#pragma once
/// @file A strain gauge on a leaf of a TFCH, read from the 2-D profile model's displacement field.
///
/// In the profile (mesh/tfch_profile.hpp) leaf k runs along d_1 = (sin 45°, cos 45°) or
/// d_2 = (−sin 45°, cos 45°) from its root at −L/2·d (on the fixed block) to its tip at +L/2·d,
/// thickness t. A gauge sits on a face of a leaf at a fraction s of its length from the root; its
/// reading is the engineering strain along the leaf there, ε = |F·d| − 1 (F from the T6 field).

#include "mesh/hinge_geometry.hpp"
#include "mesh/tri_mesh.hpp"

#include <Eigen/Core>

namespace flexgrip::fem {

struct StrainGauge {
  int leaf = 1;            ///< 1 (along d_1) or 2 (along d_2)
  double position = 0.25;  ///< fraction of the leaf's length from its root, in (0, 1)
  int side = 1;            ///< +1: the face on the side of n = (−d_y, d_x); −1: the other face

  /// Throws InputError naming `field` for a leaf other than 1 or 2, a side other than ±1, or a
  /// position off the leaf (outside (0, 1), or on a root fillet of the hinge).
  void validate(const mesh::HingeGeometry& hinge, const std::string& field) const;
  /// The same gauge seen in the mirror image x ↦ −x of the hinge: the other leaf, the other face.
  [[nodiscard]] StrainGauge mirrored() const { return {3 - leaf, position, -side}; }
  [[nodiscard]] bool operator==(const StrainGauge& o) const = default;
};

/// Where the gauge sits in the hinge's profile, reference configuration, m.
[[nodiscard]] Eigen::Vector2d gauge_point(const mesh::HingeGeometry& hinge, const StrainGauge& gauge);

/// The gauge's reading for the displacement field u (two per node, m) of the profile mesh.
/// Throws InputError when no element of the gauge's leaf holds its point.
[[nodiscard]] double gauge_strain(const mesh::TriMesh& mesh, const Eigen::VectorXd& u, const mesh::HingeGeometry& hinge,
                                  const StrainGauge& gauge);

/// The structural strain at the leaf ends, the beam's surface strain there: on each face of each
/// leaf, at both ends, the surface strain along the leaf read at 1.5 t and 3 t from the end (from
/// the end of a root fillet; nearer for leaves too thick to reach 3 t short of L/4) and
/// extrapolated linearly to it, ε = 2 ε(1.5 t) − ε(3 t); the largest tension of the eight. A sharp
/// root is a re-entrant corner whose peak strain grows without bound as the mesh is refined; its
/// perturbation of the beam's field decays within about a thickness (Saint-Venant), so this
/// measure does not see it and converges (docs/solver.md). Pure bending at curvature κ gives κ t/2.
[[nodiscard]] double root_strain(const mesh::TriMesh& mesh, const Eigen::VectorXd& u, const mesh::HingeGeometry& hinge);

}  // namespace flexgrip::fem
