#include "fem/element/tri6.hpp"

namespace flexgrip::fem::tri6 {

Shape shape(double xi, double eta) {
  const double l0 = 1.0 - xi - eta;
  Shape n;
  n << l0 * (2 * l0 - 1), xi * (2 * xi - 1), eta * (2 * eta - 1), 4 * l0 * xi, 4 * xi * eta, 4 * eta * l0;
  return n;
}

ShapeGradient shape_gradient(double xi, double eta) {
  const double l0 = 1.0 - xi - eta;
  ShapeGradient g;
  g << -(4 * l0 - 1), -(4 * l0 - 1),  //
      4 * xi - 1, 0,                  //
      0, 4 * eta - 1,                 //
      4 * (l0 - xi), -4 * xi,         //
      4 * eta, 4 * xi,                //
      -4 * eta, 4 * (l0 - eta);
  return g;
}

const std::array<QuadraturePoint, 6>& quadrature() {
  constexpr double a = 0.445948490915965, wa = 0.223381589678011 / 2;
  constexpr double b = 0.091576213509771, wb = 0.109951743655322 / 2;
  static const std::array<QuadraturePoint, 6> q = {
      {{a, a, wa}, {1 - 2 * a, a, wa}, {a, 1 - 2 * a, wa}, {b, b, wb}, {1 - 2 * b, b, wb}, {b, 1 - 2 * b, wb}}};
  return q;
}

}  // namespace flexgrip::fem::tri6
