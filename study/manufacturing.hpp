#pragma once
/// @file How the gripper is printed (the study's `[manufacturing]` table, docs/manufacturing.md):
/// the printer's tolerances on each hinge's leaf thickness, height and gap and on the material's
/// modulus, as a distribution a printed part is drawn from; and the design rules of the print
/// service (smallest leaf, smallest gap between crossing leaves, smallest fillet) every hinge is
/// checked against. Named presets hold published SLS PA12 rules, each cited in the docs.

#include "mesh/hinge_geometry.hpp"

#include <string>
#include <vector>

namespace flexgrip::study {

/// The smallest sizes a print service makes reliably. 0: no rule.
struct DesignRules {
  double min_thickness = 0.0;  ///< leaf thickness, m
  double min_gap = 0.0;        ///< gap between neighbouring leaves along the axis (powder must leave it), m
  double min_fillet = 0.0;     ///< fillet radius at the leaf roots, m
};

/// How a tolerance is drawn.
enum class ToleranceShape {
  uniform,  ///< U(−b, b): a ± bound as print services state it
  normal    ///< N(0, σ²), truncated at ±3σ (a 3σ process: no printed size beyond it)
};

/// Which way the leaves lie in the build: their length in the powder bed's plane (XY) or along the
/// build direction (Z, across the sintered layers).
enum class BuildOrientation { xy, z };

/// The print process: each printed gripper draws one thickness, height and gap deviation per
/// hinge (shared by its leaves), one more thickness deviation per leaf, and one modulus for the
/// whole part. SI.
struct Manufacturing {
  std::string preset;  ///< the preset it started from, or empty
  ToleranceShape shape = ToleranceShape::uniform;
  double thickness_tolerance = 0.0;  ///< per hinge: b (uniform) or σ (normal), m
  double leaf_tolerance = 0.0;       ///< per leaf, on top of its hinge's: b or σ, m
  double thickness_offset = 0.0;     ///< systematic, every leaf (sintered powder sticking: > 0), m
  double height_tolerance = 0.0;     ///< per hinge, m
  double gap_tolerance = 0.0;        ///< per hinge, m
  double modulus_scatter = 0.0;      ///< per part, relative: b or σ of E/E_nominal − 1
  /// The study's E is the XY modulus; leaves built along Z take E × z_modulus_ratio (the EOS
  /// PA2200 data sheet: 1550 MPa Z against 1600 MPa XY).
  BuildOrientation orientation = BuildOrientation::xy;
  double z_modulus_ratio = 1550.0 / 1600.0;
  DesignRules rules;

  /// The largest deviation a draw can take: b for uniform, 3σ for normal (same unit as `tolerance`).
  [[nodiscard]] double largest(double tolerance) const { return shape == ToleranceShape::uniform ? tolerance : 3.0 * tolerance; }
  /// E of the part as built over the study's E: 1 in XY, z_modulus_ratio in Z.
  [[nodiscard]] double orientation_factor() const { return orientation == BuildOrientation::z ? z_modulus_ratio : 1.0; }
};

/// A named process with its published rules (docs/manufacturing.md cites each).
struct ManufacturingPreset {
  std::string name;
  std::string source;  ///< who states the rules
  Manufacturing process;
};

[[nodiscard]] const std::vector<ManufacturingPreset>& manufacturing_presets();

/// The preset called `name`. Throws InputError naming `field` and listing the presets.
[[nodiscard]] Manufacturing manufacturing_preset(const std::string& name, const std::string& field = "manufacturing.preset");

/// Throws InputError ("manufacturing.KEY: … is not valid; …") for a negative or non-finite
/// tolerance, a tolerance of 1 mm or more (a size error, not a tolerance), a modulus scatter of
/// 50 % or more, or a rule of 10 mm or more; and, against `hinges`, a tolerance under which a
/// printed leaf could vanish or a gap turn negative (nominal + offset − largest deviation ≤ 0,
/// naming the hinge), or a rule no hinge of its length and height can meet (a leaf of L/4 or
/// more, two gaps of the height, a fillet beyond L/4).
void validate(const Manufacturing& m, const std::vector<mesh::HingeGeometry>& hinges);

/// One hinge size below a design rule.
struct RuleViolation {
  int hinge = 0;
  std::string rule;                 ///< "min_thickness", "min_gap" or "min_fillet"
  double value = 0.0, limit = 0.0;  ///< m
  /// "hinge 3: leaf 0.79 mm < min_thickness 0.8 mm"
  [[nodiscard]] std::string text() const;
};

/// Every TFCH hinge's thinnest leaf, gap and fillet against `rules`, in hinge order.
[[nodiscard]] std::vector<RuleViolation> check_design_rules(const std::vector<mesh::HingeGeometry>& hinges, const DesignRules& rules);

}  // namespace flexgrip::study
