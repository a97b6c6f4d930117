#pragma once
/// @file Parametric geometry of a TFCH (three-flexure cross hinge), thesis Fig. 18 / Table VI.
///
/// Three leaves of length L and thickness t cross at their midpoints at ±45° to the hinge
/// bisector (an X seen along the hinge axis). Along the axis (total height h) they are stacked
/// outer–middle–outer with a gap g between neighbours: the middle leaf is (h − 2g)/2 wide and
/// leans one way, the two outer leaves (h − 2g)/4 each lean the other way, so both crossing
/// directions carry the same width (h − 2g)/2.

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

  /// Width of the middle leaf, (h − 2g)/2, m.
  [[nodiscard]] double middle_leaf_width() const { return 0.5 * (height - 2.0 * leaf_gap); }
  /// Width of each outer leaf, (h − 2g)/4, m.
  [[nodiscard]] double outer_leaf_width() const { return 0.25 * (height - 2.0 * leaf_gap); }

  /// Small-angle rotational stiffness of the thesis's formula, K = E·h·t³/(12 L), N·m/rad
  /// (thesis Table VI with the gap ignored; a cross hinge crossing at its midpoints has
  /// K = Σ E I_i / L, and the leaves' widths add up to h).
  /// @param youngs_modulus  E, Pa
  [[nodiscard]] double formula_stiffness(double youngs_modulus) const;

  /// Throws InputError (naming hinges[id].field) for non-positive or non-finite sizes, sizes
  /// beyond 10 µm..1 m (thickness 1 µm..0.25 m), leaves more slender than L/t = 1000 or that do
  /// not fit (t ≥ L/4), gaps that leave no leaf (2g ≥ h) or fillets too large for the
  /// leaf (r > L/4).
  void validate() const;
};

/// The seven hinges of thesis Table VI.
[[nodiscard]] std::vector<HingeGeometry> thesis_hinges();

/// The stiffness column of thesis Table VI as printed (header "k [n/degree]"; the values are
/// N·m/rad, see thesis-notes §4).
[[nodiscard]] std::vector<double> thesis_table_vi_stiffness();

}  // namespace flexgrip::mesh
