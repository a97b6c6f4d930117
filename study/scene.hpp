#pragma once
/// @file The geometry of flexgrip's 3-D figures (`flexgrip render`, the run's figures): a deformed
/// T10 hinge's surface with its blocks, axis and angle; the gripper at an equilibrium, each TFCH
/// hinge its 2-D FEM profile deformed to the PRBM's rotation of it and coloured by strain. Plain
/// surfaces in mm for viz::render_scene; the caller picks the view, colours and the file.

#include "blm/blm_model.hpp"
#include "mesh/hinge_geometry.hpp"
#include "mesh/tet_mesh.hpp"
#include "reduction/planar_mechanism.hpp"
#include "study/study.hpp"
#include "viz/renderer.hpp"
#include "viz/schematic.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace flexgrip::study {

/// Surfaces and labels of a figure, and the largest value of its field.
struct Scene {
  std::vector<viz::SurfaceMesh> meshes;
  std::vector<viz::Label> labels;
  double field_peak = 0.0;
};

/// The boundary of a T10 mesh as linear triangles (each quadratic face split in four), with
/// per-node values `nodal`, positions displaced by u (m; empty: none) and shown in mm.
[[nodiscard]] viz::SurfaceMesh boundary_surface(const mesh::TetMesh& m, const Eigen::VectorXd& u, const std::vector<double>& nodal,
                                                bool edges);

/// Per-element values averaged at the nodes of `elements` (each element's value to each of its
/// nodes, a node the mean of its elements'), `nodes` values.
template <class Elements, class Value>
std::vector<double> nodal_average(const Elements& elements, int nodes, Value value) {
  std::vector<double> sum(static_cast<std::size_t>(nodes), 0.0), count(sum.size(), 0.0);
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const double v = value(e);
    for (int n : elements[e]) sum[static_cast<std::size_t>(n)] += v, count[static_cast<std::size_t>(n)] += 1.0;
  }
  for (std::size_t n = 0; n < sum.size(); ++n) sum[n] /= std::max(1.0, count[n]);
  return sum;
}

/// A box [lo, hi] (mm) moved by the rigid motion x ↦ R x + t, as a flat-coloured surface with
/// its twelve edges.
[[nodiscard]] viz::SurfaceMesh box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Matrix3d& R,
                                        const Eigen::Vector3d& t, const std::array<float, 4>& colour);

/// The rigid motion (R, t) that best maps points `from` onto `to` (least squares, Kabsch).
[[nodiscard]] std::pair<Eigen::Matrix3d, Eigen::Vector3d> rigid_fit(const std::vector<Eigen::Vector3d>& from,
                                                                    const std::vector<Eigen::Vector3d>& to);

/// Polyline through `points` (mm) as a lines-only mesh in `colour`.
[[nodiscard]] viz::SurfaceMesh polyline(const std::vector<Eigen::Vector3d>& points, const std::array<float, 4>& colour,
                                        bool closed = false);

/// The hinge's rigid blocks (mm, translucent grey boxes behind the leaf roots, the moving one
/// carried by the block's fitted rigid motion), its axis through the crossing point and the
/// angle's arc from the bisector, with its label (into `labels`), on the front face.
[[nodiscard]] std::vector<viz::SurfaceMesh> hinge_furniture(const mesh::TetMesh& m, const Eigen::VectorXd& u, double angle,
                                                            std::vector<viz::Label>& labels);

/// A 2-D profile (mm, T6) extruded from z0 to z1 as a closed surface: both faces (each T6 in four
/// triangles) and the walls along the boundary edges, `nodal` the vertex field of both faces.
[[nodiscard]] viz::SurfaceMesh extruded_profile(const std::vector<Eigen::Vector2d>& xy, const std::vector<std::array<int, 6>>& elements,
                                                const std::vector<float>& nodal, float z0, float z1);

/// The outline of a union of circles (an object of overlapping circles, the thesis's apple): per
/// closed or open run of its boundary, the points of each circle no other circle covers, in mm as
/// given, `samples` per circle.
[[nodiscard]] std::vector<std::vector<Eigen::Vector2d>> union_outline(const std::vector<Eigen::Vector2d>& centres,
                                                                      const std::vector<double>& radii, int samples = 180);

/// The gripper in the plane at a pose, to scale in mm: each body as a line through its pins
/// (blue; the unloaded pose `unloaded` dashed grey when given), the ground's contact surfaces
/// with hatching on their solid side, the hinges, the object's outline and the contact forces as
/// labelled arrows (3 mm per N). The thesis gripper's frame is the smallest window.
[[nodiscard]] viz::Schematic gripper_schematic(const reduction::Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u,
                                               const reduction::Equilibrium& e, const reduction::Equilibrium* unloaded);

/// The gripper in 3-D at the equilibrium `e` of object `x`: each body a slab between its pins,
/// extruded to the hinges' height; each TFCH hinge its 2-D FEM profile deformed to the PRBM's
/// rotation of that hinge, its field the max principal strain (%); a spring hinge a pin; the
/// object's circles and the contact forces as arrows (3 mm per N) with
/// their labels, on the front face. mm. Throws NoConvergence when a hinge's FEM does not reach
/// its angle.
/// A TFCH hinge's 2-D field from elsewhere (the whole-gripper continuum): mechanism hinge
/// `hinge`, its profile mesh's nodal displacements in its design's frame (m) and each element's
/// max principal strain.
struct HingeProfileField {
  int hinge = 0;
  Eigen::VectorXd displacement;
  std::vector<double> strain;
};

/// With `fields`, the hinges they cover are drawn as those fields say (mirrored hinges in their
/// mechanism's frame) instead of by the FEM at the PRBM's angles.
[[nodiscard]] Scene gripper_scene(const Study& study, const reduction::Mechanism& m, const blm::ParamVector& x,
                                  const reduction::Equilibrium& e, const std::vector<HingeProfileField>* fields = nullptr);

/// The value that colours a deformed hinge: von Mises stress (MPa), max principal strain (%) or
/// the displacement's magnitude (mm).
enum class HingeField { von_mises, strain, displacement };

/// A T10 hinge turned to `angle` (rad) by the 3-D FEM (deformed_hinge), as a figure's scene: the
/// deformed surface with `field` at the nodes (element values averaged), with its edges when
/// `edges`; the blocks, axis and angle arc (hinge_furniture); with `ghost`, the undeformed surface
/// as a translucent grey shell. The sweep runs to |angle|: a negative angle mirrors its sense.
/// Throws NoConvergence with the solver's message when the hinge does not reach the angle.
struct HingeScene {
  Scene scene;             ///< scene.field_peak: the field's largest value
  double field_min = 0.0;  ///< its smallest
  int elements = 0;        ///< of the T10 mesh
};
[[nodiscard]] HingeScene hinge_scene(const Study& study, const mesh::HingeGeometry& hinge, double angle, HingeField field, bool edges,
                                     bool ghost);

}  // namespace flexgrip::study
