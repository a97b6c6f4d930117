#include "mesh/mesh_io.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace flexgrip::mesh {

namespace {
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

void data_array(std::ostringstream& o, const std::string& name, const Field& f) {
  o << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"" << f.components
    << "\" format=\"ascii\">\n          ";
  for (std::size_t i = 0; i < f.values.size(); ++i) o << num(f.values[i]) << (i + 1 < f.values.size() ? " " : "");
  o << "\n        </DataArray>\n";
}
}  // namespace

namespace {

template <class Mesh>
std::string vtu(const Mesh& m, int vtk_type, const std::map<std::string, Field>& point_data, const std::map<std::string, Field>& cell_data,
                const std::vector<double>& thickness) {
  const int dim = static_cast<int>(m.nodes.cols());
  const int npe = static_cast<int>(m.elements.front().size());
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
    << "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"" << m.node_count() << "\" NumberOfCells=\"" << m.element_count()
    << "\">\n      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (int i = 0; i < m.node_count(); ++i)
    o << "          " << num(m.nodes(i, 0)) << " " << num(m.nodes(i, 1)) << " " << (dim == 3 ? num(m.nodes(i, dim - 1)) : "0") << "\n";
  o << "        </DataArray>\n      </Points>\n      <Cells>\n"
    << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& e : m.elements) {
    o << "         ";
    for (int n : e) o << " " << n;
    o << "\n";
  }
  o << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n         ";
  for (int k = 1; k <= m.element_count(); ++k) o << " " << npe * k;
  o << "\n        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n         ";
  for (int k = 0; k < m.element_count(); ++k) o << " " << vtk_type;
  o << "\n        </DataArray>\n      </Cells>\n      <PointData>\n";
  for (const auto& [name, f] : point_data) data_array(o, name, f);
  for (const auto& [name, set] : m.node_sets) {
    Field f;
    f.values.assign(static_cast<std::size_t>(m.node_count()), 0.0);
    for (int n : set) f.values[static_cast<std::size_t>(n)] = 1.0;
    data_array(o, "set:" + name, f);
  }
  o << "      </PointData>\n      <CellData>\n";
  Field region;
  for (int r : m.region) region.values.push_back(r);
  data_array(o, "region", region);
  if (!thickness.empty()) data_array(o, "thickness", Field{1, thickness});
  for (const auto& [name, f] : cell_data) data_array(o, name, f);
  o << "      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return o.str();
}

}  // namespace

std::string to_vtu(const TriMesh& m, const std::map<std::string, Field>& point_data, const std::map<std::string, Field>& cell_data) {
  return vtu(m, 22, point_data, cell_data, m.thickness);
}

std::string to_vtu(const TetMesh& m, const std::map<std::string, Field>& point_data, const std::map<std::string, Field>& cell_data) {
  return vtu(m, 24, point_data, cell_data, {});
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

std::string to_ccx_deck(const TetMesh& m, const HingeDeck& d) {
  if (!(d.youngs_modulus > 0.0) || !(d.poisson_ratio > -1.0 && d.poisson_ratio < 0.5))
    throw std::invalid_argument("to_ccx_deck: expected E > 0 and −1 < ν < 0.5");
  if (!m.node_sets.count("fixed") || !m.node_sets.count("moving"))
    throw std::invalid_argument("to_ccx_deck: the mesh has no \"fixed\" and \"moving\" node sets (a hinge's mesh has)");
  std::ostringstream o;
  const int n = m.node_count(), ref = n + 1, rot = n + 2;
  o << "*HEADING\n"
    << (d.title.empty() ? "flexgrip hinge" : d.title) << ": " << n << " nodes, " << m.element_count()
    << " C3D10 elements, SI units (m, N, Pa)\n";
  o << "*NODE\n";
  for (int i = 0; i < n; ++i) o << i + 1 << ", " << num(m.nodes(i, 0)) << ", " << num(m.nodes(i, 1)) << ", " << num(m.nodes(i, 2)) << "\n";
  o << ref << ", 0, 0, 0\n" << rot << ", 0, 0, 0\n";
  const std::set<int> regions(m.region.begin(), m.region.end());
  for (int r : regions) {
    o << "*ELEMENT, TYPE=C3D10, ELSET=LEAF" << r << "\n";
    for (std::size_t e = 0; e < m.elements.size(); ++e) {
      if (m.region[e] != r) continue;
      o << e + 1;
      for (int k : m.elements[e]) o << ", " << k + 1;
      o << "\n";
    }
  }
  o << "*ELSET, ELSET=EALL\n";
  {
    std::size_t k = 0;
    for (int r : regions) o << (k++ ? ", " : "") << "LEAF" << r;
    o << "\n";
  }
  const std::string sets = inp(m, "C3D10");
  o << sets.substr(sets.find("*NSET"));  // the mesh's node sets, as to_inp writes them
  o << "*NSET, NSET=REFNODE\n" << ref << "\n*NSET, NSET=ROTNODE\n" << rot << "\n";
  o << "*MATERIAL, NAME=HINGE\n*ELASTIC\n" << num(d.youngs_modulus) << ", " << num(d.poisson_ratio) << "\n";
  o << "*SOLID SECTION, ELSET=EALL, MATERIAL=HINGE\n";
  o << "*RIGID BODY, NSET=MOVING, REF NODE=" << ref << ", ROT NODE=" << rot << "\n";
  o << "*BOUNDARY\nFIXED, 1, 3\n";
  if (d.pinned) o << "REFNODE, 1, 3\nROTNODE, 1, 2\n";
  o << "** K0: the moment at ROTNODE (RF 3) over the probe rotation\n";
  o << "*STEP\n*STATIC\n*BOUNDARY\nROTNODE, 3, 3, " << num(d.probe_angle)
    << "\n*NODE PRINT, NSET=ROTNODE\nRF\n*NODE PRINT, NSET=REFNODE\nU\n*END STEP\n";
  if (d.max_angle > 0.0) {
    const double inc = 1.0 / std::max(1, d.increments);
    for (const double to : {d.max_angle, -d.max_angle}) {
      o << "** the stroke to " << num(to) << " rad, large rotations (St Venant–Kirchhoff)\n";
      o << "*STEP, NLGEOM, INC=1000\n*STATIC, DIRECT\n"
        << num(inc) << ", 1.0\n*BOUNDARY\nROTNODE, 3, 3, " << num(to)
        << "\n*NODE PRINT, NSET=ROTNODE\nRF\n*NODE PRINT, NSET=REFNODE\nU\n*END STEP\n";
    }
  }
  return o.str();
}

}  // namespace flexgrip::mesh
