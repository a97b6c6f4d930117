#include "fem/element/tet10.hpp"

namespace flexgrip::fem::tet10 {

namespace {
std::array<double, 4> barycentric(double xi, double eta, double zeta) { return {1.0 - xi - eta - zeta, xi, eta, zeta}; }
const Eigen::Vector3d dL[4] = {Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)};
}  // namespace

Shape shape(double xi, double eta, double zeta) {
  const auto L = barycentric(xi, eta, zeta);
  Shape n;
  for (int c = 0; c < 4; ++c) n(c) = L[static_cast<std::size_t>(c)] * (2 * L[static_cast<std::size_t>(c)] - 1);
  for (int e = 0; e < 6; ++e)
    n(4 + e) = 4 * L[static_cast<std::size_t>(edges[static_cast<std::size_t>(e)][0])] *
               L[static_cast<std::size_t>(edges[static_cast<std::size_t>(e)][1])];
  return n;
}

ShapeGradient shape_gradient(double xi, double eta, double zeta) {
  const auto L = barycentric(xi, eta, zeta);
  ShapeGradient g;
  for (int c = 0; c < 4; ++c) g.row(c) = ((4 * L[static_cast<std::size_t>(c)] - 1) * dL[c]).transpose();
  for (int e = 0; e < 6; ++e) {
    const int a = edges[static_cast<std::size_t>(e)][0], b = edges[static_cast<std::size_t>(e)][1];
    g.row(4 + e) = (4 * (L[static_cast<std::size_t>(a)] * dL[b] + L[static_cast<std::size_t>(b)] * dL[a])).transpose();
  }
  return g;
}

const std::array<QuadraturePoint, 4>& quadrature() {
  constexpr double a = 0.5854101966249685, b = 0.1381966011250105, w = 1.0 / 24.0;
  static const std::array<QuadraturePoint, 4> q = {{{b, b, b, w}, {a, b, b, w}, {b, a, b, w}, {b, b, a, w}}};
  return q;
}

}  // namespace flexgrip::fem::tet10
