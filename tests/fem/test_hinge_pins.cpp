// The converged hinge characterisation pinned: K0, the ±20° curve, K(±1 N) and the support
// stiffness of the 2-D table and of one 3-D hinge, against the numbers of the solver before
// issue 17's speed-ups on the same meshes (tests/fem/data/hinge_pins.json,
// scripts/make-hinge-pins.py). A faster path must land on the same equilibria: 1e-8 relative.
#include "fem/hinge_analysis.hpp"
#include "fem/material/neo_hookean.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

namespace ff = flexgrip::fem;
namespace fm = flexgrip::mesh;

namespace {

constexpr double E = 1.42e9, nu = 0.4, tol = 1e-8;

/// The options the pins were recorded with: `flexgrip hinges` before the models' stroke went from
/// ±20° in 4° steps to ±30° in 5° (the pins hold the FEM, whatever stroke the models use).
ff::HingeAnalysisOptions table_options() {
  ff::HingeAnalysisOptions o;
  o.max_angle = 20.0 * std::numbers::pi / 180.0;
  o.angle_intervals = 5;
  o.axial_loads = {-1.0, 1.0};
  o.support_angles = {0.0, 10.0 * std::numbers::pi / 180.0};
  return o;
}

const nlohmann::json& pins() {
  static const nlohmann::json j = [] {
    std::ifstream in(std::string(FLEXGRIP_FEM_TEST_DATA) + "/hinge_pins.json");
    return nlohmann::json::parse(in);
  }();
  return j;
}

/// The largest deviations from the pins, each relative to its scale in expect_pinned (printed
/// by the tests, so that a change can say how far it moved the numbers).
struct Deviation {
  double stiffness = 0.0, moment = 0.0, tangent = 0.0, shift = 0.0, strain = 0.0, axial = 0.0, support = 0.0;
  void print(const char* what) const {
    std::printf(
        "%s, largest relative deviations from the pins: K0 %.2g, moment %.2g, tangent %.2g, centre shift %.2g, strain %.2g, "
        "K(N) %.2g, support %.2g\n",
        what, stiffness, moment, tangent, shift, strain, axial, support);
  }
};

void expect_pinned(const ff::HingeResponse& r, const nlohmann::json& p, Deviation& d) {
  ASSERT_TRUE(r.converged) << r.message;
  const double K0 = p["small_angle_stiffness"];
  EXPECT_NEAR(r.small_angle_stiffness, K0, tol * K0);
  const auto worst = [](double& w, double value, double pinned, double scale) { w = std::max(w, std::abs(value - pinned) / scale); };
  worst(d.stiffness, r.small_angle_stiffness, K0, K0);
  const auto& curve = p["curve"];
  ASSERT_EQ(r.curve.size(), curve.size());
  const double M = std::abs(curve.back()[1].get<double>()), shift = curve.back()[3], strain = curve.back()[4];
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const auto& c = r.curve[i];
    EXPECT_DOUBLE_EQ(c.angle, curve[i][0].get<double>()) << i;
    EXPECT_NEAR(c.moment, curve[i][1].get<double>(), tol * M) << "moment " << i;
    EXPECT_NEAR(c.tangent_stiffness, curve[i][2].get<double>(), tol * K0) << "tangent " << i;
    EXPECT_NEAR(c.centre_shift, curve[i][3].get<double>(), tol * shift) << "centre shift " << i;
    EXPECT_NEAR(c.max_principal_strain, curve[i][4].get<double>(), tol * strain) << "strain " << i;
    worst(d.moment, c.moment, curve[i][1].get<double>(), M);
    worst(d.tangent, c.tangent_stiffness, curve[i][2].get<double>(), K0);
    worst(d.shift, c.centre_shift, curve[i][3].get<double>(), shift);
    worst(d.strain, c.max_principal_strain, curve[i][4].get<double>(), strain);
  }
  ASSERT_EQ(r.axial.size(), p["axial"].size());
  for (std::size_t i = 0; i < r.axial.size(); ++i) {
    EXPECT_NEAR(r.axial[i].stiffness, p["axial"][i][1].get<double>(), tol * K0) << i;
    worst(d.axial, r.axial[i].stiffness, p["axial"][i][1].get<double>(), K0);
  }
  ASSERT_EQ(r.support.size(), p["support"].size());
  for (std::size_t i = 0; i < r.support.size(); ++i) {
    const auto& m = p["support"][i][1];
    Eigen::MatrixXd pinned(m.size(), m.size());
    for (std::size_t a = 0; a < m.size(); ++a)
      for (std::size_t b = 0; b < m.size(); ++b) pinned(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = m[a][b];
    // the in-plane block (u_x, u_y, θ_z), as `flexgrip hinges --json` writes it
    const Eigen::MatrixXd& K = r.support[i].matrix;
    const Eigen::Index in_plane[3] = {0, 1, K.rows() - 1};
    Eigen::Matrix3d Kp;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) Kp(a, b) = K(in_plane[a], in_plane[b]);
    EXPECT_LT((Kp - pinned).norm(), tol * pinned.norm()) << "support " << i;
    d.support = std::max(d.support, (Kp - pinned).norm() / pinned.norm());
  }
}

}  // namespace

TEST(HingePins, TheTwoDimensionalTableLandsOnThePinnedEquilibria) {
  const auto law = std::make_shared<ff::NeoHookean>(ff::lame_parameters(E, nu));
  const auto& table = pins()["2d"];
  ASSERT_EQ(table.size(), 7U);
  Deviation d;
  for (std::size_t k = 0; k < table.size(); ++k) {
    SCOPED_TRACE("hinge " + std::to_string(k + 1));
    expect_pinned(ff::analyse_hinge_2d(fm::thesis_hinges()[k], law, E, nu, table_options()), table[k], d);
  }
  d.print("2-D table");
}

TEST(HingePins, TheThreeDimensionalHingeLandsOnThePinnedEquilibria) {
  const auto law = std::make_shared<ff::NeoHookean>(ff::lame_parameters(E, nu));
  auto o = table_options();
  o.mesh_3d = {5, 4, 2, 2.0};
  Deviation d;
  expect_pinned(ff::analyse_hinge<3>(fm::thesis_hinges()[0], law, E, nu, o), pins()["3d"][0], d);
  d.print("3-D hinge 1");
}
