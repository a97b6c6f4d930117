#pragma once
/// @file Quadratic tetrahedron meshes (T10), plain data; node order as fem::tet10.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <map>
#include <string>
#include <vector>

namespace flexgrip::mesh {

struct TetMesh {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> nodes;  ///< reference positions, m
  std::vector<std::array<int, 10>> elements;
  std::vector<int> region;
  std::map<std::string, std::vector<int>> node_sets;

  [[nodiscard]] int node_count() const { return static_cast<int>(nodes.rows()); }
  [[nodiscard]] int element_count() const { return static_cast<int>(elements.size()); }
  /// Appends another mesh (no nodes merged); its node sets are renamed prefix + name.
  void append(const TetMesh& other, const std::string& prefix);
};

struct TetMeshQuality {
  int nodes = 0;
  int elements = 0;
  double min_dihedral_deg = 0.0;  ///< smallest dihedral angle of the corner tetrahedra
  double max_dihedral_deg = 0.0;
  double max_aspect_ratio = 0.0;  ///< longest edge / smallest height
  double min_volume = 0.0;        ///< m³, > 0 when every element is positively oriented
};

[[nodiscard]] TetMeshQuality quality(const TetMesh& mesh);

/// Position and orientation of a plate: the plate spans s ∈ [−L/2, L/2] along `along`,
/// w ∈ [w0, w1] along `across` and n ∈ [−t/2, t/2] along `normal` (a right-handed frame).
struct PlateFrame {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d along = Eigen::Vector3d::UnitX();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitY();
  Eigen::Vector3d across = Eigen::Vector3d::UnitZ();
};

struct PlateMeshOptions {
  int divisions_along = 20;
  int divisions_across = 4;    ///< across the width
  int layers = 2;              ///< through the thickness (≥ 2 by default)
  double grading = 1.0;        ///< toward both ends and both width edges, as StripMeshOptions
  double fillet_radius = 0.0;  ///< root fillets through the thickness at both ends, m (as StripMeshOptions)
};

/// A rectangular plate: its (s, w) planform triangulated by CGAL (constrained Delaunay of a grid
/// of points), extruded through the thickness in `layers` layers of prisms, each prism split into
/// three tetrahedra with the diagonal of every quadrilateral face chosen from the smaller planform
/// vertex index (so neighbouring prisms agree), then made quadratic. Node sets "root" (s = −L/2),
/// "tip" (s = +L/2), "root_mid" / "tip_mid" (root/tip nodes on the mid-surface n = 0),
/// "root_centre" (root node at n = 0 and mid-width, if the grid has one).
[[nodiscard]] TetMesh mesh_plate(double length, double width_from, double width_to, double thickness, const PlateFrame& frame, int region,
                                 const PlateMeshOptions& options);

}  // namespace flexgrip::mesh
