#include "mesh/hinge_geometry.hpp"

#include "mesh/input_error.hpp"

#include <cmath>

namespace flexgrip::mesh {

double HingeGeometry::equivalent_thickness() const {
  if (!uneven()) return thickness;
  // the middle leaf is half of the leaves' width, each outer leaf a quarter
  const double t1 = leaf_thickness(1), t2 = leaf_thickness(2), t3 = leaf_thickness(3);
  return std::cbrt(0.5 * t1 * t1 * t1 + 0.25 * t2 * t2 * t2 + 0.25 * t3 * t3 * t3);
}

double HingeGeometry::formula_stiffness(double youngs_modulus) const {
  const double t = equivalent_thickness();
  return youngs_modulus * height * t * t * t / (12.0 * leaf_length);
}

void HingeGeometry::validate() const {
  const std::string at = "hinges[" + std::to_string(id) + "].";
  auto positive = [&](const char* field, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) throw InputError(at + field, millimetres(v), "must be a finite length > 0 mm");
  };
  positive("length", leaf_length);
  positive("height", height);
  positive("thickness", thickness);
  if (!(leaf_gap >= 0.0) || !std::isfinite(leaf_gap))
    throw InputError(at + "gap", millimetres(leaf_gap), "must be a finite length >= 0 mm");
  if (!(fillet_radius >= 0.0) || !std::isfinite(fillet_radius))
    throw InputError(at + "fillet_radius", millimetres(fillet_radius), "must be a finite length >= 0 mm");
  // a flexure of a gripper is micrometres to a metre; beyond, the mesh degenerates in double precision
  auto within = [&](const char* field, double v, double lo, double hi) {
    if (v < lo || v > hi) throw InputError(at + field, millimetres(v), "expected " + millimetres(lo) + " to " + millimetres(hi));
  };
  within("length", leaf_length, 1e-5, 1.0);
  within("height", height, 1e-5, 1.0);
  within("thickness", thickness, 1e-6, 0.25);
  if (leaf_length > 1000.0 * thickness)
    throw InputError(at + "thickness", millimetres(thickness),
                     "a leaf more slender than L/t = 1000 is not one the continuum FEM meshes (here L/t = " +
                         std::to_string(static_cast<long long>(leaf_length / thickness)) +
                         "); expected t >= " + millimetres(leaf_length / 1000.0));
  if (thickness >= 0.25 * leaf_length)
    throw InputError(at + "thickness", millimetres(thickness),
                     "a leaf must be thinner than a quarter of its length (" + millimetres(0.25 * leaf_length) + ")");
  if (2.0 * leaf_gap >= height)
    throw InputError(at + "gap", millimetres(leaf_gap),
                     "two gaps must leave room for the leaves: gap < height/2 (" + millimetres(0.5 * height) + ")");
  if (fillet_radius > 0.25 * leaf_length)
    throw InputError(at + "fillet_radius", millimetres(fillet_radius),
                     "must not exceed a quarter of the leaf length (" + millimetres(0.25 * leaf_length) + ")");
  for (int leaf = 1; leaf <= 3; ++leaf) {
    const double o = leaf_offsets[static_cast<std::size_t>(leaf - 1)], t = leaf_thickness(leaf);
    const std::string field = at + "leaf_offsets[" + std::to_string(leaf) + "]";
    if (!std::isfinite(o)) throw InputError(field, millimetres(o), "must be a finite length");
    if (t < 1e-6)
      throw InputError(field, millimetres(o),
                       "leaves leaf " + std::to_string(leaf) + " " + millimetres(t) + " thick; expected an offset above " +
                           millimetres(1e-6 - thickness));
    if (t >= 0.25 * leaf_length)
      throw InputError(field, millimetres(o),
                       "makes leaf " + std::to_string(leaf) + " " + millimetres(t) + " thick, not thinner than a quarter of its length (" +
                           millimetres(0.25 * leaf_length) + ")");
  }
}

std::vector<HingeGeometry> thesis_hinges() {
  constexpr double mm = 1e-3;
  const double table[7][3] = {{20, 30, 0.900}, {18, 33, 0.864}, {22, 39, 0.790}, {16, 30, 0.846},
                              {24, 33, 0.979}, {18, 30, 0.799}, {14, 30, 0.750}};
  std::vector<HingeGeometry> out;
  for (int i = 0; i < 7; ++i) {
    HingeGeometry h;
    h.id = i + 1;
    h.leaf_length = table[i][0] * mm;
    h.height = table[i][1] * mm;
    h.thickness = table[i][2] * mm;
    out.push_back(h);
  }
  return out;
}

std::vector<double> thesis_table_vi_stiffness() { return {0.130, 0.140, 0.104, 0.135, 0.153, 0.101, 0.107}; }

}  // namespace flexgrip::mesh
