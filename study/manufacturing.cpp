#include "study/manufacturing.hpp"

#include "errors/errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace flexgrip::study {

namespace {

constexpr double mm = 1e-3;

std::string in_mm(double metres) { return fmt::format("{:g} mm", metres / mm); }

double thinnest_leaf(const mesh::HingeGeometry& h) { return std::min({h.leaf_thickness(1), h.leaf_thickness(2), h.leaf_thickness(3)}); }

/// A print service's SLS PA12 process: every leaf and height ±0.3 mm (uniform), no scatter of E
/// stated, and its rules.
ManufacturingPreset sls(std::string name, std::string source, double min_thickness, double min_gap) {
  ManufacturingPreset p;
  p.name = std::move(name);
  p.source = std::move(source);
  p.process.preset = p.name;
  p.process.shape = ToleranceShape::uniform;
  p.process.thickness_tolerance = 0.3 * mm;
  p.process.height_tolerance = 0.3 * mm;
  p.process.rules.min_thickness = min_thickness;
  p.process.rules.min_gap = min_gap;
  return p;
}

/// `v` in [0, below), else refused by its key (a length shown in mm).
void tolerance(const std::string& key, double v, double below, const std::string& valid, bool length = true) {
  if (!(v >= 0.0 && v < below && std::isfinite(v)))
    throw InputError("manufacturing." + key, length ? in_mm(v) : fmt::format("{:g}", v), valid);
}

}  // namespace

const std::vector<ManufacturingPreset>& manufacturing_presets() {
  static const std::vector<ManufacturingPreset> presets{
      sls("sls-pa12-feature", "addema and HLH SLS design guides: features and pins >= 0.8 mm, ±0.3 mm, moving clearance 0.5 mm", 0.8 * mm,
          0.5 * mm),
      sls("sls-pa12-wall", "HLH SLS design tips: walls >= 0.7 mm (1 mm preferred), ±0.3 mm, mating clearance 0.5 mm", 0.7 * mm, 0.5 * mm),
      sls("sls-pa12-structural", "Layer X PA12 SLS rules and IAM Rapid: structural walls >= 1.0 mm, moving parts 0.5 mm, ±0.3 mm", 1.0 * mm,
          0.5 * mm),
  };
  return presets;
}

Manufacturing manufacturing_preset(const std::string& name, const std::string& field) {
  std::string names;
  for (const auto& p : manufacturing_presets()) {
    if (p.name == name) return p.process;
    names += (names.empty() ? "\"" : ", \"") + p.name + "\"";
  }
  throw InputError(field, "\"" + name + "\"", "expected one of the presets " + names + " (docs/manufacturing.md)");
}

void validate(const Manufacturing& m, const std::vector<mesh::HingeGeometry>& hinges) {
  const std::string tol = "expected a tolerance of 0 mm up to below 1 mm";
  tolerance("thickness_tolerance", m.thickness_tolerance, 1 * mm, tol);
  tolerance("leaf_tolerance", m.leaf_tolerance, 1 * mm, tol);
  tolerance("height_tolerance", m.height_tolerance, 1 * mm, tol);
  tolerance("gap_tolerance", m.gap_tolerance, 1 * mm, tol);
  if (!(std::abs(m.thickness_offset) < 1 * mm))
    throw InputError("manufacturing.thickness_offset", in_mm(m.thickness_offset), "expected an offset within ±1 mm (thicker leaves: > 0)");
  tolerance("modulus_scatter", m.modulus_scatter, 0.5, "expected a relative scatter of 0 up to below 0.5 (50 %)", false);
  if (!(m.z_modulus_ratio >= 0.5 && m.z_modulus_ratio <= 1.5))
    throw InputError("manufacturing.z_modulus_ratio", fmt::format("{:g}", m.z_modulus_ratio),
                     "expected E_Z/E_XY of 0.5 to 1.5 (PA2200's data sheet: 1550/1600 = 0.969)");
  const std::string rule = "expected a size of 0 mm (no rule) up to below 10 mm";
  tolerance("min_thickness", m.rules.min_thickness, 10 * mm, rule);
  tolerance("min_gap", m.rules.min_gap, 10 * mm, rule);
  tolerance("min_fillet", m.rules.min_fillet, 10 * mm, rule);
  const std::string kind = m.shape == ToleranceShape::uniform ? "bound" : "3σ";
  for (const auto& h : hinges) {
    // a rule no hinge of these outer sizes can meet (mesh::HingeGeometry's own limits)
    if (m.rules.min_thickness >= 0.25 * h.leaf_length)
      throw InputError("manufacturing.min_thickness", in_mm(m.rules.min_thickness),
                       fmt::format("hinge {} cannot meet it: its {} leaves take at most {} (a quarter of their length)", h.id,
                                   in_mm(h.leaf_length), in_mm(0.25 * h.leaf_length)));
    if (2.0 * m.rules.min_gap >= h.height)
      throw InputError("manufacturing.min_gap", in_mm(m.rules.min_gap),
                       fmt::format("hinge {} cannot meet it: two such gaps leave no leaf of its {} height", h.id, in_mm(h.height)));
    if (m.rules.min_fillet > 0.25 * h.leaf_length)
      throw InputError("manufacturing.min_fillet", in_mm(m.rules.min_fillet),
                       fmt::format("hinge {} cannot meet it: its fillets take at most {} (a quarter of the leaf length)", h.id,
                                   in_mm(0.25 * h.leaf_length)));
    const double leaf = thinnest_leaf(h),
                 thinnest = leaf + m.thickness_offset - m.largest(m.thickness_tolerance) - m.largest(m.leaf_tolerance);
    if (!(thinnest > 0.0)) {
      const bool by_leaf = m.leaf_tolerance > m.thickness_tolerance;
      throw InputError(by_leaf ? "manufacturing.leaf_tolerance" : "manufacturing.thickness_tolerance",
                       in_mm(by_leaf ? m.leaf_tolerance : m.thickness_tolerance),
                       fmt::format("hinge {}'s {} leaf would print {} thick at the {}; expected a tolerance that leaves every leaf", h.id,
                                   in_mm(leaf), in_mm(thinnest), kind));
    }
    if (h.leaf_gap - m.largest(m.gap_tolerance) < 0.0)
      throw InputError(
          "manufacturing.gap_tolerance", in_mm(m.gap_tolerance),
          fmt::format("hinge {}'s gap is {}; expected a tolerance ({}) no larger than every hinge's gap", h.id, in_mm(h.leaf_gap), kind));
    if (!(h.height - 2.0 * (h.leaf_gap + m.largest(m.gap_tolerance)) - m.largest(m.height_tolerance) > 0.0))
      throw InputError("manufacturing.height_tolerance", in_mm(m.height_tolerance),
                       fmt::format("hinge {}'s leaves ({} high) would vanish; expected a smaller tolerance", h.id, in_mm(h.height)));
  }
}

std::string RuleViolation::text() const {
  const char* what = rule == "min_thickness" ? "leaf" : rule == "min_gap" ? "gap" : "fillet";
  return fmt::format("hinge {}: {} {} < {} {}", hinge, what, in_mm(value), rule, in_mm(limit));
}

std::vector<RuleViolation> check_design_rules(const std::vector<mesh::HingeGeometry>& hinges, const DesignRules& rules) {
  std::vector<RuleViolation> out;
  for (const auto& h : hinges) {
    if (const double t = thinnest_leaf(h); t < rules.min_thickness) out.push_back({h.id, "min_thickness", t, rules.min_thickness});
    if (h.leaf_gap < rules.min_gap) out.push_back({h.id, "min_gap", h.leaf_gap, rules.min_gap});
    if (h.fillet_radius < rules.min_fillet) out.push_back({h.id, "min_fillet", h.fillet_radius, rules.min_fillet});
  }
  return out;
}

}  // namespace flexgrip::study
