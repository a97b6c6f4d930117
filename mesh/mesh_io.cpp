#include "mesh/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <set>
#include <sstream>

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

template <class Mesh>
std::string msh(const Mesh& m, int dim, int gmsh_type, const std::vector<int>& order) {
  std::ostringstream o;
  const std::set<int> regions(m.region.begin(), m.region.end());
  o << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  o << "$Nodes\n1 " << m.node_count() << " 1 " << m.node_count() << "\n" << dim << " 1 0 " << m.node_count() << "\n";
  for (int i = 1; i <= m.node_count(); ++i) o << i << "\n";
  for (int i = 0; i < m.node_count(); ++i) o << coordinates(m, i) << "\n";
  o << "$EndNodes\n$Elements\n" << regions.size() << " " << m.element_count() << " 1 " << m.element_count() << "\n";
  int tag = 1;
  for (int r : regions) {
    const auto count = std::count(m.region.begin(), m.region.end(), r);
    o << dim << " " << r << " " << gmsh_type << " " << count << "\n";
    for (std::size_t e = 0; e < m.elements.size(); ++e) {
      if (m.region[e] != r) continue;
      o << tag++;
      for (int k : order) o << " " << m.elements[e][static_cast<std::size_t>(k)] + 1;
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

std::string to_msh(const TriMesh& m) { return msh(m, 2, 9, {0, 1, 2, 3, 4, 5}); }
std::string to_msh(const TetMesh& m) { return msh(m, 3, 11, {0, 1, 2, 3, 4, 5, 6, 7, 9, 8}); }
std::string to_inp(const TriMesh& m, bool plane_strain) { return inp(m, plane_strain ? "CPE6" : "CPS6"); }
std::string to_inp(const TetMesh& m) { return inp(m, "C3D10"); }

}  // namespace flexgrip::mesh
