#include "mesh/mesh_io.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <type_traits>

namespace flexgrip::mesh {

namespace {
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

/// Writes a .vtu's DataArrays: inline text (ascii), or a reference into one appended block of
/// raw bytes, each array preceded by its byte count as a UInt64 (binary).
class VtuArrays {
 public:
  explicit VtuArrays(VtuEncoding encoding) : encoding_(encoding) {}

  /// `values` as `type` (Float64, Int32 or UInt8); in text, `per_line` values a line (0: one line).
  void write(std::ostringstream& o, const char* type, const std::string& name, int components, const std::vector<double>& values,
             int per_line = 0) {
    o << "        <DataArray type=\"" << type << "\"";
    if (!name.empty()) o << " Name=\"" << name << "\"";
    o << " NumberOfComponents=\"" << components << "\"";
    if (encoding_ == VtuEncoding::binary) {
      o << " format=\"appended\" offset=\"" << appended_.size() << "\"/>\n";
      const std::string t(type);
      const std::uint64_t bytes = values.size() * (t == "Float64" ? 8 : t == "Int32" ? 4 : 1);
      append(&bytes, sizeof bytes);
      for (double v : values) {
        if (t == "Float64") {
          append(&v, sizeof v);
        } else if (t == "Int32") {
          const auto i = static_cast<std::int32_t>(v);
          append(&i, sizeof i);
        } else {
          const auto u = static_cast<std::uint8_t>(v);
          append(&u, sizeof u);
        }
      }
      return;
    }
    o << " format=\"ascii\">\n";
    const std::size_t line = per_line > 0 ? static_cast<std::size_t>(per_line) : std::max<std::size_t>(values.size(), 1);
    for (std::size_t i = 0; i < values.size(); i += line) {
      o << "         ";
      for (std::size_t k = i; k < std::min(values.size(), i + line); ++k) o << " " << num(values[k]);
      o << "\n";
    }
    o << "        </DataArray>\n";
  }
  void write(std::ostringstream& o, const std::string& name, const Field& f) { write(o, "Float64", name, f.components, f.values); }

  /// The appended block (binary) after </UnstructuredGrid>; nothing in text.
  void finish(std::ostringstream& o) const {
    if (encoding_ == VtuEncoding::binary) o << "  <AppendedData encoding=\"raw\">\n   _" << appended_ << "\n  </AppendedData>\n";
  }
  /// The attributes of <VTKFile> this encoding needs.
  [[nodiscard]] std::string header_attributes() const { return encoding_ == VtuEncoding::binary ? " header_type=\"UInt64\"" : ""; }

 private:
  void append(const void* data, std::size_t size) { appended_.append(static_cast<const char*>(data), size); }  // x86-64: little-endian
  VtuEncoding encoding_;
  std::string appended_;
};
}  // namespace

namespace {

template <class Mesh>
std::string vtu(const Mesh& m, int vtk_type, const std::map<std::string, Field>& point_data, const std::map<std::string, Field>& cell_data,
                const std::vector<double>& thickness, VtuEncoding encoding) {
  static_assert(std::endian::native == std::endian::little, "the binary .vtu is written little-endian");
  const int dim = static_cast<int>(m.nodes.cols());
  const int npe = static_cast<int>(m.elements.front().size());
  VtuArrays arrays(encoding);
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\""
    << arrays.header_attributes() << ">\n"
    << "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"" << m.node_count() << "\" NumberOfCells=\"" << m.element_count()
    << "\">\n      <Points>\n";
  std::vector<double> points;
  for (int i = 0; i < m.node_count(); ++i)
    for (int c = 0; c < 3; ++c) points.push_back(c < dim ? m.nodes(i, c) : 0.0);
  arrays.write(o, "Float64", "", 3, points, 3);
  o << "      </Points>\n      <Cells>\n";
  std::vector<double> connectivity, offsets, types;
  for (const auto& e : m.elements)
    for (int n : e) connectivity.push_back(n);
  for (int k = 1; k <= m.element_count(); ++k) offsets.push_back(npe * k);
  types.assign(static_cast<std::size_t>(m.element_count()), vtk_type);
  arrays.write(o, "Int32", "connectivity", 1, connectivity, npe);
  arrays.write(o, "Int32", "offsets", 1, offsets);
  arrays.write(o, "UInt8", "types", 1, types);
  o << "      </Cells>\n      <PointData>\n";
  for (const auto& [name, f] : point_data) arrays.write(o, name, f);
  for (const auto& [name, set] : m.node_sets) {
    Field f;
    f.values.assign(static_cast<std::size_t>(m.node_count()), 0.0);
    for (int n : set) f.values[static_cast<std::size_t>(n)] = 1.0;
    arrays.write(o, "UInt8", "set:" + name, 1, f.values);
  }
  o << "      </PointData>\n      <CellData>\n";
  Field region;
  for (int r : m.region) region.values.push_back(r);
  arrays.write(o, "Int32", "region", 1, region.values);
  if (!thickness.empty()) arrays.write(o, "thickness", Field{1, thickness});
  for (const auto& [name, f] : cell_data) arrays.write(o, name, f);
  o << "      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n";
  arrays.finish(o);
  o << "</VTKFile>\n";
  return o.str();
}

}  // namespace

std::string to_vtu(const TriMesh& m, const std::map<std::string, Field>& point_data, const std::map<std::string, Field>& cell_data,
                   VtuEncoding encoding) {
  return vtu(m, 22, point_data, cell_data, m.thickness, encoding);
}

std::string to_vtu(const TetMesh& m, const std::map<std::string, Field>& point_data, const std::map<std::string, Field>& cell_data,
                   VtuEncoding encoding) {
  return vtu(m, 24, point_data, cell_data, {}, encoding);
}

std::string to_pvd(const std::vector<SeriesStep>& steps) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (const auto& s : steps) o << "    <DataSet timestep=\"" << num(s.time) << "\" group=\"\" part=\"0\" file=\"" << s.file << "\"/>\n";
  o << "  </Collection>\n</VTKFile>\n";
  return o.str();
}

namespace {

std::string coordinates(const TriMesh& m, int i) { return num(m.nodes(i, 0)) + " " + num(m.nodes(i, 1)) + " 0"; }
std::string coordinates(const TetMesh& m, int i) { return num(m.nodes(i, 0)) + " " + num(m.nodes(i, 1)) + " " + num(m.nodes(i, 2)); }

/// The faces of an element on a node set (every node of the face in it), as Gmsh orders the
/// face's element: a T6's 3-node edges (type 8), a T10's 6-node triangles (type 9).
std::vector<std::vector<int>> faces_on(const TriMesh& m, const std::set<int>& nodes) {
  static const int edges[3][3] = {{0, 1, 3}, {1, 2, 4}, {2, 0, 5}};
  std::vector<std::vector<int>> out;
  for (const auto& e : m.elements)
    for (const auto& f : edges)
      if (nodes.count(e[f[0]]) && nodes.count(e[f[1]]) && nodes.count(e[f[2]])) out.push_back({e[f[0]], e[f[1]], e[f[2]]});
  return out;
}
std::vector<std::vector<int>> faces_on(const TetMesh& m, const std::set<int>& nodes) {
  // corners, then the mid-edge nodes 0-1, 1-2, 2-0 of the face (flexgrip's T10: 4 = 01, 5 = 12,
  // 6 = 20, 7 = 03, 8 = 13, 9 = 23)
  static const int faces[4][6] = {{0, 1, 2, 4, 5, 6}, {0, 1, 3, 4, 8, 7}, {1, 2, 3, 5, 9, 8}, {0, 2, 3, 6, 9, 7}};
  std::vector<std::vector<int>> out;
  for (const auto& e : m.elements)
    for (const auto& f : faces) {
      bool all = true;
      for (int k : f) all = all && nodes.count(e[static_cast<std::size_t>(k)]) > 0;
      if (!all) continue;
      std::vector<int> face;
      for (int k : f) face.push_back(e[static_cast<std::size_t>(k)]);
      out.push_back(face);
    }
  return out;
}

/// MSH 4.1 with its entities declared: one `dim` entity per region (physical group "leaf R"),
/// and a `dim − 1` entity for each of the node sets "fixed" and "moving" (physical groups "fixed
/// block" and "moving block": the faces where the leaves meet the rigid blocks). Each node is
/// classified on the entity of the first region whose elements use it.
template <class Mesh>
std::string msh(const Mesh& m, int dim, int gmsh_type, const std::vector<int>& order, int face_type) {
  std::ostringstream o;
  const std::vector<int> regions = [&] {
    const std::set<int> r(m.region.begin(), m.region.end());
    return std::vector<int>(r.begin(), r.end());
  }();
  struct Boundary {
    std::string name;
    std::vector<std::vector<int>> faces;
  };
  std::vector<Boundary> boundaries;
  for (const char* set : {"fixed", "moving"})
    if (const auto it = m.node_sets.find(set); it != m.node_sets.end()) {
      Boundary b{std::string(set) + " block", faces_on(m, std::set<int>(it->second.begin(), it->second.end()))};
      if (!b.faces.empty()) boundaries.push_back(std::move(b));
    }
  // entity tags: regions 1.. (in order), boundaries 1..; physical tags: regions their own
  // number + 1 (a region may be 0), boundaries after them
  const int physical_base = regions.empty() ? 1 : regions.back() + 2;
  std::vector<int> node_entity(static_cast<std::size_t>(m.node_count()), 0);
  for (std::size_t r = 0; r < regions.size(); ++r)
    for (std::size_t e = 0; e < m.elements.size(); ++e)
      if (m.region[e] == regions[r])
        for (int n : m.elements[e])
          if (node_entity[static_cast<std::size_t>(n)] == 0) node_entity[static_cast<std::size_t>(n)] = static_cast<int>(r) + 1;
  auto box = [&](const auto& node_lists) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
    for (const auto& list : node_lists)
      for (int n : list)
        for (int k = 0; k < static_cast<int>(m.nodes.cols()); ++k) {
          lo(k) = std::min(lo(k), m.nodes(n, k));
          hi(k) = std::max(hi(k), m.nodes(n, k));
        }
    if (m.nodes.cols() == 2) lo(2) = hi(2) = 0.0;
    return num(lo(0)) + " " + num(lo(1)) + " " + num(lo(2)) + " " + num(hi(0)) + " " + num(hi(1)) + " " + num(hi(2));
  };

  o << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  o << "$PhysicalNames\n" << regions.size() + boundaries.size() << "\n";
  for (int r : regions) o << dim << " " << r + 1 << " \"leaf " << r << "\"\n";
  for (std::size_t b = 0; b < boundaries.size(); ++b)
    o << dim - 1 << " " << physical_base + static_cast<int>(b) << " \"" << boundaries[b].name << "\"\n";
  o << "$EndPhysicalNames\n";

  o << "$Entities\n";
  const std::size_t curves = dim == 2 ? boundaries.size() : 0, surfaces = dim == 2 ? regions.size() : boundaries.size(),
                    volumes = dim == 3 ? regions.size() : 0;
  o << "0 " << curves << " " << surfaces << " " << volumes << "\n";
  auto boundary_entities = [&] {
    for (std::size_t b = 0; b < boundaries.size(); ++b)
      o << b + 1 << " " << box(boundaries[b].faces) << " 1 " << physical_base + static_cast<int>(b) << " 0\n";
  };
  auto region_entities = [&] {
    for (std::size_t r = 0; r < regions.size(); ++r) {
      std::vector<std::array<int, std::tuple_size_v<typename decltype(m.elements)::value_type>>> own;
      for (std::size_t e = 0; e < m.elements.size(); ++e)
        if (m.region[e] == regions[r]) own.push_back(m.elements[e]);
      o << r + 1 << " " << box(own) << " 1 " << regions[r] + 1 << " 0\n";
    }
  };
  boundary_entities();  // curves (2-D) or surfaces (3-D) come before the regions' surfaces or volumes
  region_entities();
  o << "$EndEntities\n";

  o << "$Nodes\n" << regions.size() << " " << m.node_count() << " 1 " << m.node_count() << "\n";
  for (std::size_t r = 0; r < regions.size(); ++r) {
    std::vector<int> own;
    for (int n = 0; n < m.node_count(); ++n)
      if (node_entity[static_cast<std::size_t>(n)] == static_cast<int>(r) + 1) own.push_back(n);
    o << dim << " " << r + 1 << " 0 " << own.size() << "\n";
    for (int n : own) o << n + 1 << "\n";
    for (int n : own) o << coordinates(m, n) << "\n";
  }
  o << "$EndNodes\n";

  std::size_t face_count = 0;
  for (const auto& b : boundaries) face_count += b.faces.size();
  const std::size_t total = static_cast<std::size_t>(m.element_count()) + face_count;
  o << "$Elements\n" << regions.size() + boundaries.size() << " " << total << " 1 " << total << "\n";
  int tag = 1;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const auto count = std::count(m.region.begin(), m.region.end(), regions[r]);
    o << dim << " " << r + 1 << " " << gmsh_type << " " << count << "\n";
    for (std::size_t e = 0; e < m.elements.size(); ++e) {
      if (m.region[e] != regions[r]) continue;
      o << tag++;
      for (int k : order) o << " " << m.elements[e][static_cast<std::size_t>(k)] + 1;
      o << "\n";
    }
  }
  for (std::size_t b = 0; b < boundaries.size(); ++b) {
    o << dim - 1 << " " << b + 1 << " " << face_type << " " << boundaries[b].faces.size() << "\n";
    for (const auto& f : boundaries[b].faces) {
      o << tag++;
      for (int n : f) o << " " << n + 1;
      o << "\n";
    }
  }
  o << "$EndElements\n";
  return o.str();
}

template <class Mesh>
std::string inp(const Mesh& m, const std::string& type) {
  std::ostringstream o;
  o << "*HEADING\nflexgrip mesh: " << m.node_count() << " nodes, " << m.element_count() << " elements, SI units (m)\n*NODE\n";
  for (int i = 0; i < m.node_count(); ++i) {
    std::string c = coordinates(m, i);
    std::replace(c.begin(), c.end(), ' ', ',');
    if (m.nodes.cols() == 2) c = c.substr(0, c.rfind(','));
    std::string spaced;
    for (char ch : c) spaced += ch == ',' ? std::string(", ") : std::string(1, ch);
    o << i + 1 << ", " << spaced << "\n";
  }
  o << "*ELEMENT, TYPE=" << type << ", ELSET=ALL\n";
  for (std::size_t e = 0; e < m.elements.size(); ++e) {
    o << e + 1;
    for (int n : m.elements[e]) o << ", " << n + 1;
    o << "\n";
  }
  for (const auto& [name, set] : m.node_sets) {
    std::string upper;
    for (char c : name) upper += c == '/' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    o << "*NSET, NSET=" << upper << "\n";
    for (std::size_t k = 0; k < set.size(); ++k) o << set[k] + 1 << ((k + 1) % 16 == 0 || k + 1 == set.size() ? "\n" : ", ");
  }
  return o.str();
}

}  // namespace

std::string to_msh(const TriMesh& m) { return msh(m, 2, 9, {0, 1, 2, 3, 4, 5}, 8); }
std::string to_msh(const TetMesh& m) { return msh(m, 3, 11, {0, 1, 2, 3, 4, 5, 6, 7, 9, 8}, 9); }
std::string to_inp(const TriMesh& m, bool plane_strain) { return inp(m, plane_strain ? "CPE6" : "CPS6"); }
std::string to_inp(const TetMesh& m) { return inp(m, "C3D10"); }

namespace {

/// The deck of to_ccx_deck for either mesh: `type` its element type; a 2-D mesh gets one section
/// per leaf with that leaf's out-of-plane thickness, and its reference nodes' out-of-plane
/// freedoms held (ccx expands plane elements into a layer of 3-D ones).
template <class Mesh>
std::string ccx_deck(const Mesh& m, const HingeDeck& d, const std::string& type) {
  if (!(d.youngs_modulus > 0.0) || !(d.poisson_ratio > -1.0 && d.poisson_ratio < 0.5))
    throw std::invalid_argument("to_ccx_deck: expected E > 0 and −1 < ν < 0.5");
  if (!m.node_sets.count("fixed") || !m.node_sets.count("moving"))
    throw std::invalid_argument("to_ccx_deck: the mesh has no \"fixed\" and \"moving\" node sets (a hinge's mesh has)");
  for (const auto& [g, tau] : d.prony)
    if (!(g > 0.0 && g < 1.0) || !(tau > 0.0)) throw std::invalid_argument("to_ccx_deck: Prony terms need 0 < g < 1 and τ > 0");
  constexpr bool plane = std::is_same_v<Mesh, TriMesh>;
  if (plane && !d.pinned)
    throw std::invalid_argument(
        "to_ccx_deck: a 2-D deck holds the block's axis (pinned): CalculiX 2.20 ties no rigid body to the 3-D elements it expands "
        "plane elements into");
  std::ostringstream o;
  const int n = m.node_count(), ref = n + 1, rot = n + 2;
  o << "*HEADING\n"
    << (d.title.empty() ? "flexgrip hinge" : d.title) << ": " << n << " nodes, " << m.element_count() << " " << type
    << " elements, SI units (m, N, Pa)\n";
  o << "*NODE\n";
  for (int i = 0; i < n; ++i)
    o << i + 1 << ", " << num(m.nodes(i, 0)) << ", " << num(m.nodes(i, 1)) << ", " << (plane ? std::string("0") : num(m.nodes(i, 2)))
      << "\n";
  if (!plane) o << ref << ", 0, 0, 0\n" << rot << ", 0, 0, 0\n";
  const std::set<int> regions(m.region.begin(), m.region.end());
  std::map<int, double> thickness;  // 2-D: per leaf
  for (int r : regions) {
    o << "*ELEMENT, TYPE=" << type << ", ELSET=LEAF" << r << "\n";
    for (std::size_t e = 0; e < m.elements.size(); ++e) {
      if (m.region[e] != r) continue;
      o << e + 1;
      for (int k : m.elements[e]) o << ", " << k + 1;
      o << "\n";
      if constexpr (plane) {
        const auto [it, fresh] = thickness.emplace(r, m.thickness[e]);
        if (!fresh && it->second != m.thickness[e])
          throw std::invalid_argument("to_ccx_deck: leaf " + std::to_string(r) + " has more than one thickness");
      }
    }
  }
  o << "*ELSET, ELSET=EALL\n";
  {
    std::size_t k = 0;
    for (int r : regions) o << (k++ ? ", " : "") << "LEAF" << r;
    o << "\n";
  }
  const std::string sets = inp(m, type);
  o << sets.substr(sets.find("*NSET"));  // the mesh's node sets, as to_inp writes them
  if (!plane) o << "*NSET, NSET=REFNODE\n" << ref << "\n*NSET, NSET=ROTNODE\n" << rot << "\n";
  o << "*MATERIAL, NAME=HINGE\n*ELASTIC\n" << num(d.youngs_modulus) << ", " << num(d.poisson_ratio) << "\n";
  if (!d.prony.empty()) {
    // Abaqus's keyword: the same relaxation in shear and bulk (g_i = k_i), as flexgrip's PronySeries
    o << "** the polymer's relaxation, G(t)/G0 = 1 - sum g_i (1 - exp(-t/tau_i)): Abaqus reads it in a *VISCO step;\n"
         "** CalculiX 2.20 has no linear viscoelasticity and skips the keyword with a warning\n";
    o << "*VISCOELASTIC, TIME=PRONY\n";
    for (const auto& [g, tau] : d.prony) o << num(g) << ", " << num(g) << ", " << num(tau) << "\n";
  }
  if constexpr (plane) {
    for (int r : regions) o << "*SOLID SECTION, ELSET=LEAF" << r << ", MATERIAL=HINGE\n" << num(thickness.at(r)) << "\n";
  } else {
    o << "*SOLID SECTION, ELSET=EALL, MATERIAL=HINGE\n";
  }
  // the block's motion in a step and what the step prints: 3-D, the rotation of the rigid body's
  // rotation node (its RF 3 is the moment); 2-D, the moving nodes displaced by the rigid rotation
  // about the crossing point (the origin), their reactions printed (the moment is Σ x × RF)
  const auto step = [&](double angle) {
    std::ostringstream b;
    b << "** the block at " << num(angle) << " rad\n*BOUNDARY\n";
    if constexpr (plane) {
      const double c = std::cos(angle), s = std::sin(angle);
      for (int k : m.node_sets.at("moving")) {
        const double x = m.nodes(k, 0), y = m.nodes(k, 1);
        b << k + 1 << ", 1, 1, " << num((c - 1.0) * x - s * y) << "\n" << k + 1 << ", 2, 2, " << num(s * x + (c - 1.0) * y) << "\n";
      }
      b << "*NODE PRINT, NSET=MOVING\nRF\n*END STEP\n";
    } else {
      b << "ROTNODE, 3, 3, " << num(angle) << "\n*NODE PRINT, NSET=ROTNODE\nRF\n*NODE PRINT, NSET=REFNODE\nU\n*END STEP\n";
    }
    return b.str();
  };
  if (!plane) o << "*RIGID BODY, NSET=MOVING, REF NODE=" << ref << ", ROT NODE=" << rot << "\n";
  o << "*BOUNDARY\nFIXED, 1, 3\n";
  if (!plane && d.pinned) o << "REFNODE, 1, 3\nROTNODE, 1, 2\n";
  o << (plane ? "** K0: the moment of the moving nodes' reactions about the origin over the probe rotation\n"
              : "** K0: the moment at ROTNODE (RF 3) over the probe rotation\n");
  o << "*STEP\n*STATIC\n" << step(d.probe_angle);
  if (d.max_angle > 0.0) {
    const int n = std::max(1, d.increments);
    if constexpr (plane) {
      // prescribed displacements move along the chord within a step: one step per 1/n of the
      // stroke keeps the block's path within (1 − cos(θ_max/n)) of rigid, exactly rigid at each end
      std::vector<int> path;  // in steps of θ_max/n: up to +θ_max, then down to −θ_max
      for (int k = 1; k <= n; ++k) path.push_back(k);
      for (int k = n - 1; k >= -n; --k) path.push_back(k);
      for (int k : path) {
        const double angle = d.max_angle * k / n;
        o << "** the stroke at " << num(angle) << " rad, large rotations (St Venant–Kirchhoff)\n";
        o << "*STEP, NLGEOM, INC=1000\n*STATIC\n0.5, 1.0\n" << step(angle);
      }
    } else {
      const double inc = 1.0 / n;
      for (const double to : {d.max_angle, -d.max_angle}) {
        o << "** the stroke to " << num(to) << " rad, large rotations (St Venant–Kirchhoff)\n";
        o << "*STEP, NLGEOM, INC=1000\n*STATIC, DIRECT\n" << num(inc) << ", 1.0\n" << step(to);
      }
    }
  }
  return o.str();
}

}  // namespace

std::string to_ccx_deck(const TetMesh& m, const HingeDeck& d) { return ccx_deck(m, d, "C3D10"); }

std::map<long, std::array<double, 2>> deck_node_positions(const std::string& deck) {
  std::map<long, std::array<double, 2>> xy;
  const std::size_t at = deck.find("*NODE\n");
  if (at == std::string::npos) return xy;
  std::istringstream nodes(deck.substr(at + 6));
  for (std::string line; std::getline(nodes, line) && !line.empty() && line[0] != '*';) {
    long id = 0;
    double x = 0.0, y = 0.0;
    char comma = 0;
    std::istringstream(line) >> id >> comma >> x >> comma >> y;
    xy[id] = {x, y};
  }
  return xy;
}

DeckMoments read_ccx_moments(const std::string& deck, const std::string& dat) {
  DeckMoments out;
  for (std::size_t at = deck.find("** the block at "); at != std::string::npos; at = deck.find("** the block at ", at + 1))
    out.angles.push_back(std::stod(deck.substr(at + 16, deck.find(' ', at + 16) - at - 16)));
  const bool plane = deck.find("*RIGID BODY") == std::string::npos;
  const std::map<long, std::array<double, 2>> xy = plane ? deck_node_positions(deck) : std::map<long, std::array<double, 2>>{};
  const std::string head = plane ? "forces (fx,fy,fz) for set MOVING and time  " : "forces (fx,fy,fz) for set ROTNODE and time  ";
  for (std::size_t at = dat.find(head); at != std::string::npos; at = dat.find(head, at + 1)) {
    const double time = std::stod(dat.substr(at + head.size(), 14));
    if (std::abs(time - std::round(time)) > 1e-6) continue;  // an increment inside a step
    const std::size_t step = static_cast<std::size_t>(std::lround(time)) - 1;
    if (step >= out.angles.size()) throw std::invalid_argument("read_ccx_moments: the .dat has more steps than the deck");
    std::istringstream in(dat.substr(dat.find('\n', at) + 1));
    double m = 0.0;
    if (!plane) {
      long node = 0;
      double mx = 0.0, my = 0.0;
      in >> node >> mx >> my >> m;
    } else {
      // the moment about the origin at the step's end, where the block sits rigidly turned by its
      // angle (the first, linear, step on the reference positions)
      const double th = step == 0 ? 0.0 : out.angles[step], c = std::cos(th), s = std::sin(th);
      bool any = false;
      for (std::string line; std::getline(in, line);) {
        long id = 0;
        double fx = 0.0, fy = 0.0;
        if (!(std::istringstream(line) >> id >> fx >> fy)) {
          if (any) break;
          continue;
        }
        any = true;
        const auto [x0, y0] = xy.at(id);
        m += (c * x0 - s * y0) * fy - (s * x0 + c * y0) * fx;
      }
    }
    out.moments.resize(std::max(out.moments.size(), step + 1));
    out.moments[step] = m;
  }
  return out;
}
std::string to_ccx_deck(const TriMesh& m, const HingeDeck& d, bool plane_strain) { return ccx_deck(m, d, plane_strain ? "CPE6" : "CPS6"); }

}  // namespace flexgrip::mesh
