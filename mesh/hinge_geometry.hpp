#pragma once
/// @file Parametric geometry of a TFCH (three-flexure cross hinge), thesis Fig. 18 / Table VI.
///
/// Three leaves of length L and thickness t cross at their midpoints at ±45° to the hinge
/// bisector (an X seen along the hinge axis). Along the axis (total height h) they are stacked
/// outer–middle–outer with a gap g between neighbours: the middle leaf is (h − 2g)/2 wide and
/// leans one way, the two outer leaves (h − 2g)/4 each lean the other way, so both crossing
/// directions carry the same width (h − 2g)/2.
///
/// A part as printed may have leaves of different thickness: `leaf_offsets` are each leaf's
/// deviation from t (measured, or drawn by a tolerance study).

#include <array>
#include <string>
#include <vector>

namespace flexgrip::mesh {

/// One TFCH; every length in metres.
struct HingeGeometry {
  int id = 0;                  ///< hinge number (thesis Table VI: 1..7)
  double leaf_length = 0.0;    ///< L, m
  double height = 0.0;         ///< h, total width along the hinge axis, m
  double thickness = 0.0;      ///< t, leaf thickness, m
  double leaf_gap = 0.0;       ///< g, gap between neighbouring leaves along the axis, m
  double fillet_radius = 0.0;  ///< fillet at the leaf roots, m (0 = sharp)
  /// Each leaf's thickness less t, m: the middle leaf (1), the outer leaf at +z (2), the outer
  /// leaf at −z (3). Zero for a hinge as drawn.
  std::array<double, 3> leaf_offsets{0.0, 0.0, 0.0};

  /// Thickness of leaf 1..3, t + its offset, m.
  [[nodiscard]] double leaf_thickness(int leaf) const { return thickness + leaf_offsets.at(static_cast<std::size_t>(leaf - 1)); }
  /// Whether the leaves differ in thickness (the profile then meshes both outer leaves).
  [[nodiscard]] bool uneven() const { return leaf_offsets[0] != 0.0 || leaf_offsets[1] != 0.0 || leaf_offsets[2] != 0.0; }
  /// The thickness of a hinge of even leaves with the same small-angle bending stiffness,
  /// (Σ wᵢ tᵢ³ / Σ wᵢ)^(1/3), m: t for a hinge as drawn.
  [[nodiscard]] double equivalent_thickness() const;

  /// Every size, m: L, h, t, g, r and the three leaf offsets (what a model of the hinge depends
  /// on, for cache keys).
  [[nodiscard]] std::array<double, 8> sizes() const {
    return {leaf_length, height, thickness, leaf_gap, fillet_radius, leaf_offsets[0], leaf_offsets[1], leaf_offsets[2]};
  }
  [[nodiscard]] bool operator==(const HingeGeometry&) const = default;

  /// Width of the middle leaf, (h − 2g)/2, m.
  [[nodiscard]] double middle_leaf_width() const { return 0.5 * (height - 2.0 * leaf_gap); }
  /// Width of each outer leaf, (h − 2g)/4, m.
  [[nodiscard]] double outer_leaf_width() const { return 0.25 * (height - 2.0 * leaf_gap); }

  /// Small-angle rotational stiffness of the thesis's formula, K = E·h·t³/(12 L), N·m/rad
  /// (thesis Table VI with the gap ignored; a cross hinge crossing at its midpoints has
  /// K = Σ E I_i / L, and the leaves' widths add up to h), with t the equivalent thickness.
  /// @param youngs_modulus  E, Pa
  [[nodiscard]] double formula_stiffness(double youngs_modulus) const;

  /// Throws InputError (naming hinges[id].field) for non-positive or non-finite sizes, sizes
  /// beyond 10 µm..1 m (thickness 1 µm..0.25 m), leaves more slender than L/t = 1000 or that do
  /// not fit (t ≥ L/4), gaps that leave no leaf (2g ≥ h) or fillets too large for the
  /// leaf (r > L/4), and leaf offsets that leave a leaf thinner than 1 µm or thicker than L/4.
  void validate() const;
};

/// The seven hinges of thesis Table VI.
[[nodiscard]] std::vector<HingeGeometry> thesis_hinges();

/// The stiffness column of thesis Table VI as printed (header "k [n/degree]"; the values are
/// N·m/rad, see thesis-notes §4).
[[nodiscard]] std::vector<double> thesis_table_vi_stiffness();

}  // namespace flexgrip::mesh
