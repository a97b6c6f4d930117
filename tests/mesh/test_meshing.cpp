#include "mesh/mesh_io.hpp"
#include "mesh/strip_mesher.hpp"
#include "mesh/tfch_profile.hpp"
#include "mesh/tfch_solid.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <regex>
#include <set>
#include <sstream>

namespace fm = flexgrip::mesh;

TEST(StripMesher, AreaNodeCountsAndSetsFollowTheGrid) {
  const auto m = fm::mesh_strip(0.02, 0.001, Eigen::Vector2d(1.0, 2.0), 0.3, 0.005, 1, {10, 4});
  // (n_x + 1)(n_y + 1) corners + mid-sides; 2 n_x n_y triangles
  EXPECT_EQ(m.element_count(), 80);
  EXPECT_EQ(m.node_count(), (2 * 10 + 1) * (2 * 4 + 1));
  const auto q = fm::quality(m);
  EXPECT_GT(q.min_area, 0.0);  // counter-clockwise, none degenerate
  double area = 0.0;
  for (const auto& e : m.elements) {
    const Eigen::Vector2d a = m.nodes.row(e[1]) - m.nodes.row(e[0]), b = m.nodes.row(e[2]) - m.nodes.row(e[0]);
    area += 0.5 * (a.x() * b.y() - a.y() * b.x());
  }
  EXPECT_NEAR(area, 0.02 * 0.001, 1e-15);
  EXPECT_EQ(m.node_sets.at("root").size(), 9u);
  EXPECT_EQ(m.node_sets.at("tip").size(), 9u);
  EXPECT_EQ(m.node_sets.at("root_mid").size(), 1u);
  EXPECT_NEAR(q.min_angle_deg, std::atan(0.25 / 2.0) * 180 / std::numbers::pi, 1e-6);  // cell 2 mm × 0.25 mm
}

TEST(StripMesher, GradingKeepsTheOutlineAndRefinesTheEnds) {
  const auto m = fm::mesh_strip(0.02, 0.001, Eigen::Vector2d::Zero(), 0.0, 0.005, 1, {10, 4, 2.0});
  double xmin = 1, xmax = -1, first = 1;
  for (int i = 0; i < m.node_count(); ++i) {
    xmin = std::min(xmin, m.nodes(i, 0));
    xmax = std::max(xmax, m.nodes(i, 0));
    if (m.nodes(i, 0) > -0.01 + 1e-12) first = std::min(first, m.nodes(i, 0) + 0.01);
  }
  EXPECT_NEAR(xmin, -0.01, 1e-15);
  EXPECT_NEAR(xmax, 0.01, 1e-15);
  // first corner spacing ½(2/10)² L = 0.4 mm, mid-side node at half of it
  EXPECT_NEAR(first, 0.5 * 0.02 * 0.5 * 0.04, 1e-12);
}

TEST(TfchProfile, TwoSeparateStripsCrossingAtTheOrigin) {
  const auto h = fm::thesis_hinges()[0];
  const auto m = fm::mesh_tfch_profile(h, {20, 4});
  EXPECT_EQ(m.element_count(), 2 * 2 * 20 * 4);
  EXPECT_EQ(m.node_sets.at("fixed").size(), 2 * 9u);
  for (int n : m.node_sets.at("fixed")) EXPECT_LT(m.nodes(n, 1), 0.0);
  for (int n : m.node_sets.at("moving")) EXPECT_GT(m.nodes(n, 1), 0.0);
  // each leaf carries half the hinge height out of plane
  EXPECT_DOUBLE_EQ(m.thickness.front(), 0.5 * h.height);
}

TEST(MeshIo, ExportsCarryEveryNodeElementAndSet) {
  const auto m = fm::mesh_tfch_profile(fm::thesis_hinges()[2], {8, 2});
  const std::string vtu = fm::to_vtu(m, {{"displacement", {3, std::vector<double>(3 * static_cast<std::size_t>(m.node_count()), 0.0)}}});
  EXPECT_NE(
      vtu.find("NumberOfPoints=\"" + std::to_string(m.node_count()) + "\" NumberOfCells=\"" + std::to_string(m.element_count()) + "\""),
      std::string::npos);
  EXPECT_NE(vtu.find("Name=\"set:fixed\""), std::string::npos);
  EXPECT_NE(vtu.find("Name=\"displacement\" NumberOfComponents=\"3\""), std::string::npos);

  const std::string msh = fm::to_msh(m);
  EXPECT_EQ(msh.rfind("$MeshFormat\n4.1 0 8\n", 0), 0u);
  // two leaf surfaces and the two block curves declared, each a named physical group
  EXPECT_NE(msh.find("$Entities\n0 2 2 0\n"), std::string::npos);
  for (const char* name : {"\"leaf 1\"", "\"leaf 2\"", "\"fixed block\"", "\"moving block\""})
    EXPECT_NE(msh.find(name), std::string::npos) << name;
  // every node once, in the blocks of the two leaves; the elements: the T6s and the block edges
  EXPECT_NE(msh.find("$Nodes\n2 " + std::to_string(m.node_count()) + " 1 " + std::to_string(m.node_count())), std::string::npos);
  EXPECT_NE(msh.find("2 1 9 " + std::to_string(m.element_count() / 2) + "\n"), std::string::npos);
  // the fixed block's edges: the two leaf roots, each 2 elements across (8 × 2 mesh), 3-node lines
  EXPECT_NE(msh.find("\n1 1 8 4\n"), std::string::npos);

  const std::string inp = fm::to_inp(m);
  std::istringstream in(inp);
  int nodes = 0, elements = 0, fixed = 0;
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.rfind('*', 0) == 0) {
      section = line;
      continue;
    }
    if (section == "*NODE") ++nodes;
    if (section.rfind("*ELEMENT, TYPE=CPS6", 0) == 0) ++elements;
    if (section == "*NSET, NSET=FIXED") fixed += static_cast<int>(std::count(line.begin(), line.end(), ',')) + 1;
  }
  EXPECT_EQ(nodes, m.node_count());
  EXPECT_EQ(elements, m.element_count());
  EXPECT_EQ(fixed, static_cast<int>(m.node_sets.at("fixed").size()));
}

#include "mesh/tet_mesh.hpp"

TEST(PlateMesher, ExtrudedTetrahedraFillThePlateConsistently) {
  fm::PlateFrame f;
  f.centre = Eigen::Vector3d(0.01, 0.0, 0.0);
  const auto m = fm::mesh_plate(0.02, -0.002, 0.002, 0.001, f, 1, {8, 4, 2});
  // 2·n_s·n_w triangles × layers × 3 tetrahedra
  EXPECT_EQ(m.element_count(), 2 * 8 * 4 * 2 * 3);
  const auto q = fm::quality(m);
  EXPECT_GT(q.min_volume, 0.0);
  double volume = 0.0;
  for (const auto& e : m.elements) {
    Eigen::Vector3d p[4];
    for (int k = 0; k < 4; ++k) p[k] = m.nodes.row(e[static_cast<std::size_t>(k)]).transpose();
    volume += (p[1] - p[0]).cross(p[2] - p[0]).dot(p[3] - p[0]) / 6.0;
  }
  EXPECT_NEAR(volume, 0.02 * 0.004 * 0.001, 1e-16);
  // a conforming T10 mesh: every element face is shared by at most two elements and every
  // mid-edge node is shared by all elements around its edge, so the node count is exactly the
  // corner grid plus one node per distinct edge
  const int corners = 9 * 5 * 3;
  std::set<std::pair<int, int>> edges;
  for (const auto& e : m.elements)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) edges.insert(std::minmax(e[static_cast<std::size_t>(a)], e[static_cast<std::size_t>(b)]));
  EXPECT_EQ(m.node_count(), corners + static_cast<int>(edges.size()));
  std::map<std::array<int, 3>, int> faces;
  for (const auto& e : m.elements)
    for (const auto& fc : {std::array<int, 3>{e[0], e[1], e[2]}, {e[0], e[1], e[3]}, {e[0], e[2], e[3]}, {e[1], e[2], e[3]}}) {
      auto s = fc;
      std::sort(s.begin(), s.end());
      ++faces[s];
    }
  for (const auto& [face, count] : faces) EXPECT_LE(count, 2);
  EXPECT_EQ(m.node_sets.at("root_centre").size(), 1u);
}

TEST(StripMesher, FilletedRootsAddTheirArea) {
  // each of the four fillets (two ends, two faces) adds r² (1 − π/4)
  const double L = 0.02, t = 0.001, r = 0.001;
  for (const auto& opt : {fm::StripMeshOptions{20, 4, 2.0, r}, fm::StripMeshOptions{40, 8, 2.0, r}}) {
    const auto m = fm::mesh_strip(L, t, Eigen::Vector2d::Zero(), 0.0, 0.005, 1, opt);
    EXPECT_GT(fm::quality(m).min_area, 0.0);
    // area with curved (quadratic) edges: Σ over elements of the 6-point rule of det J
    double area = 0.0;
    for (const auto& e : m.elements) {
      // the mid-side nodes carry the curvature; use the T6 area formula (exact for quadratic maps)
      const Eigen::Vector2d p[6] = {m.nodes.row(e[0]), m.nodes.row(e[1]), m.nodes.row(e[2]),
                                    m.nodes.row(e[3]), m.nodes.row(e[4]), m.nodes.row(e[5])};
      auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
      // area of the quadratic triangle: the corners' triangle plus, per edge a→b with mid-side
      // node c, the parabolic segment −(2/3)·(b − a) × (c − (a + b)/2)
      area += 0.5 * cross(p[1] - p[0], p[2] - p[0]);
      const int edges[3][3] = {{0, 1, 3}, {1, 2, 4}, {2, 0, 5}};
      for (const auto& ed : edges) {
        const Eigen::Vector2d a = p[ed[0]], b = p[ed[1]], c = p[ed[2]];
        area -= (2.0 / 3.0) * cross(b - a, c - 0.5 * (a + b));
      }
    }
    EXPECT_NEAR(area / (L * t + 4 * r * r * (1 - std::numbers::pi / 4)), 1.0, 2e-3) << opt.divisions_along;
    // the root face widens to t + 2r
    double ymin = 1, ymax = -1;
    for (int n : m.node_sets.at("root")) ymin = std::min(ymin, m.nodes(n, 1)), ymax = std::max(ymax, m.nodes(n, 1));
    EXPECT_NEAR(ymax - ymin, t + 2 * r, 1e-12);
  }
}

TEST(MeshIo, GmshTet10ListsEdgeTwoThreeBeforeOneThree) {
  // Gmsh's 10-node tetrahedron: mid-edge nodes 0–1, 1–2, 2–0, 3–0, 3–2, 3–1
  fm::PlateFrame f;
  const auto m = fm::mesh_plate(0.01, -0.001, 0.001, 0.001, f, 1, {2, 1, 2});
  std::istringstream in(fm::to_msh(m));
  std::string line;
  while (std::getline(in, line) && line != "$Elements") {
  }
  std::getline(in, line);  // block counts
  std::getline(in, line);  // entity header
  std::getline(in, line);  // first element
  std::istringstream el(line);
  int tag;
  std::array<int, 10> n{};
  el >> tag;
  for (int& k : n) el >> k, --k;
  auto mid = [&](int a, int b) { return 0.5 * (m.nodes.row(n[a]) + m.nodes.row(n[b])); };
  EXPECT_LT((m.nodes.row(n[8]) - mid(3, 2)).norm(), 1e-15);
  EXPECT_LT((m.nodes.row(n[9]) - mid(3, 1)).norm(), 1e-15);
  EXPECT_LT((m.nodes.row(n[7]) - mid(3, 0)).norm(), 1e-15);
}

namespace {

/// Σ area·out-of-plane thickness of a straight-sided T6 mesh, m³.
double profile_volume(const fm::TriMesh& m) {
  double v = 0.0;
  for (std::size_t e = 0; e < m.elements.size(); ++e) {
    const auto& c = m.elements[e];
    const Eigen::Vector2d a = m.nodes.row(c[0]).transpose(), b = m.nodes.row(c[1]).transpose(), d = m.nodes.row(c[2]).transpose();
    v += 0.5 * ((b - a).x() * (d - a).y() - (b - a).y() * (d - a).x()) * m.thickness[e];
  }
  return v;
}

double solid_volume(const fm::TetMesh& m) {
  double v = 0.0;
  for (const auto& e : m.elements) {
    Eigen::Vector3d p[4];
    for (int k = 0; k < 4; ++k) p[k] = m.nodes.row(e[static_cast<std::size_t>(k)]).transpose();
    v += (p[1] - p[0]).cross(p[2] - p[0]).dot(p[3] - p[0]) / 6.0;
  }
  return v;
}

}  // namespace

TEST(TfchProfile, UnevenLeavesAreStripsOfTheirOwnThicknessAndTheSolidsPlatesToo) {
  // each leaf's volume L·tᵢ·wᵢ, in the profile (the outer leaves apart when they differ, one
  // strip of their joint width when they do not) and in the solid
  auto h = fm::thesis_hinges()[2];
  h.leaf_gap = 1e-3;
  const double L = h.leaf_length, wm = h.middle_leaf_width(), wo = h.outer_leaf_width();
  for (const std::array<double, 3> o : {std::array{0.1e-3, -0.2e-3, 0.3e-3}, std::array{0.1e-3, -0.2e-3, -0.2e-3}}) {
    h.leaf_offsets = o;
    const double volume = L * (wm * h.leaf_thickness(1) + wo * h.leaf_thickness(2) + wo * h.leaf_thickness(3));
    const auto p = fm::mesh_tfch_profile(h, {20, 4});
    const bool apart = o[1] != o[2];
    EXPECT_EQ(p.element_count(), (apart ? 3 : 2) * 2 * 20 * 4);
    EXPECT_EQ(p.node_sets.count("leaf3/root"), apart ? 1u : 0u);
    EXPECT_EQ(p.node_sets.at("fixed").size(), (apart ? 3 : 2) * 9u);
    EXPECT_NEAR(profile_volume(p), volume, 1e-12 * volume);
    const auto s = fm::mesh_tfch_solid(h, {8, 4, 2});
    EXPECT_NEAR(solid_volume(s), volume, 1e-12 * volume);
  }
}
