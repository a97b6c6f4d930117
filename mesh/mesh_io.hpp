#pragma once
/// @file Mesh export: VTK .vtu (ParaView), Gmsh .msh 4.1, Abaqus/CalculiX .inp.

#include "mesh/tet_mesh.hpp"
#include "mesh/tri_mesh.hpp"

#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace flexgrip::mesh {

/// A field on nodes or cells: `components` values per entry, entry-major.
struct Field {
  int components = 1;
  std::vector<double> values;
};

/// How a .vtu holds its arrays: inline as text, or as raw little-endian bytes in one appended
/// block after the XML (`<AppendedData encoding="raw">`, UInt64 size headers: what ParaView
/// itself writes uncompressed), smaller and exact to the bit.
enum class VtuEncoding { ascii, binary };

/// VTK XML unstructured grid, quadratic triangles (VTK type 22), z = 0. Node sets are written as
/// 0/1 point fields named "set:NAME"; cell fields "region" and "thickness" (m) come first.
[[nodiscard]] std::string to_vtu(const TriMesh& mesh, const std::map<std::string, Field>& point_data = {},
                                 const std::map<std::string, Field>& cell_data = {}, VtuEncoding encoding = VtuEncoding::ascii);

/// The same for a T10 mesh (VTK type 24).
[[nodiscard]] std::string to_vtu(const TetMesh& mesh, const std::map<std::string, Field>& point_data = {},
                                 const std::map<std::string, Field>& cell_data = {}, VtuEncoding encoding = VtuEncoding::ascii);

/// One step of a time series: its time (s) and its .vtu file, relative to the .pvd's folder.
struct SeriesStep {
  double time = 0.0;
  std::string file;
};

/// A ParaView collection (.pvd) of .vtu files over time: ParaView's time slider steps through them.
[[nodiscard]] std::string to_pvd(const std::vector<SeriesStep>& steps);

/// Gmsh MSH 4.1 ASCII, element type 9 (6-node triangle). Its entities are declared: one surface
/// per mesh region (physical group "leaf R"), and a curve of 3-node lines (type 8) for each of the
/// node sets "fixed" and "moving" where a mesh has them (physical groups "fixed block" and
/// "moving block": the edges where the leaves meet the rigid blocks). Gmsh 4.8 loads it.
[[nodiscard]] std::string to_msh(const TriMesh& mesh);

/// Gmsh MSH 4.1 ASCII of a T10 mesh, element type 11 (Gmsh orders the last two mid-edge nodes
/// 2–3, 1–3; the export swaps them): a volume per region, the block faces as 6-node triangles
/// (type 9), physical groups as for the 2-D mesh.
[[nodiscard]] std::string to_msh(const TetMesh& mesh);

/// Abaqus/CalculiX input: *NODE, *ELEMENT TYPE=CPS6 (or CPE6 for plane strain), one *NSET per
/// node set (upper case, '/' replaced by '_'), 1-based ids.
[[nodiscard]] std::string to_inp(const TriMesh& mesh, bool plane_strain = false);

/// The same for a T10 mesh, *ELEMENT TYPE=C3D10 (same node order as flexgrip).
[[nodiscard]] std::string to_inp(const TetMesh& mesh);

/// What a CalculiX deck of a hinge computes (to_ccx_deck).
struct HingeDeck {
  double youngs_modulus = 0.0;  ///< Pa
  double poisson_ratio = 0.0;
  bool pinned = false;        ///< the moving block's axis held at the crossing point; else the block finds its own centre
  double probe_angle = 1e-3;  ///< rad: the linear step's rotation, K0 = M/θ
  double max_angle = 0.0;     ///< rad: > 0 adds NLGEOM steps to +θ_max and then −θ_max
  int increments = 10;        ///< fixed increments of each NLGEOM step
  std::string title;
  /// The polymer's relaxation as Prony terms (g_i, τ_i in s), written as *VISCOELASTIC,
  /// TIME=PRONY after *ELASTIC (Abaqus; CalculiX 2.20 skips it with a warning). Empty: none.
  std::vector<std::pair<double, double>> prony;
};

/// A CalculiX (ccx 2.20) deck of a 3-D hinge that runs as written: the T10 mesh (C3D10), one
/// *ELSET per leaf (LEAF1, …) and EALL, the node sets, the material (*ELASTIC: linear in the
/// first step, St Venant–Kirchhoff under NLGEOM), one *SOLID SECTION, the fixed block's nodes
/// clamped, the moving block's nodes a *RIGID BODY on a reference node at the crossing point
/// (REFNODE) and a rotation node (ROTNODE, its DOF 3 the rotation about z), then a linear
/// *STATIC step to `probe_angle` (the moment over it is K0) and, with `max_angle`, NLGEOM steps
/// to ±θ_max. The reaction forces of ROTNODE (the moments) are printed to the .dat file each
/// increment. Node numbers: the mesh's 1..n, then REFNODE n+1 and ROTNODE n+2.
[[nodiscard]] std::string to_ccx_deck(const TetMesh& mesh, const HingeDeck& deck);

/// The same deck for the 2-D profile: CPS6 (CPE6 in plane strain) elements, one *SOLID SECTION
/// per leaf with its out-of-plane thickness, the fixed block clamped and the moving block's
/// nodes displaced by the exact rigid rotation about the crossing point (the origin) in each
/// step, their reactions printed: the moment is Σ (x + u) × RF over them. CalculiX 2.20 ties no
/// *RIGID BODY to the 3-D elements it expands plane elements into (the block's rotation moves
/// nothing), so the 2-D deck is pinned only. Throws std::invalid_argument for deck.pinned false or
/// a leaf whose elements differ in thickness.
[[nodiscard]] std::string to_ccx_deck(const TriMesh& mesh, const HingeDeck& deck, bool plane_strain = false);

/// What a hinge deck's steps printed, read back from ccx's .dat: the block's prescribed rotation
/// of each step (rad, from the deck's "** the block at" lines; the first is the linear K0 probe)
/// and the moment about the crossing point at each step's end (N·m): 3-D, the rotation node's
/// RF 3; 2-D, Σ (R(θ) X) × RF over the moving nodes, the block rigidly at its angle (the linear
/// step on the reference positions). K0 = moments[0] / angles[0].
struct DeckMoments {
  std::vector<double> angles, moments;
};
/// The reference positions (x, y) of a deck's *NODE block, by node id (m): what a reader of
/// ccx's displacements adds them to.
[[nodiscard]] std::map<long, std::array<double, 2>> deck_node_positions(const std::string& deck);

/// Throws std::invalid_argument when the .dat has steps the deck does not.
[[nodiscard]] DeckMoments read_ccx_moments(const std::string& deck, const std::string& dat);

}  // namespace flexgrip::mesh
