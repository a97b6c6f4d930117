#pragma once
/// @file Quantities with units at the edge of the program: "1.5 mm" → 1.5e-3 (SI).

#include <optional>
#include <string>
#include <string_view>

namespace flexgrip::study {

/// Physical dimension of an input quantity.
enum class Dimension {
  length,
  force,
  angle,
  mass,
  pressure,
  density,
  time,
  length_squared,
  force_squared,
  angle_squared,
  moment,
  stiffness
};

/// SI unit symbol of a dimension ("m", "N", "rad", ...).
[[nodiscard]] std::string si_unit(Dimension d);

/// Human name of a dimension ("length", ...), for messages.
[[nodiscard]] std::string dimension_name(Dimension d);

/// Units accepted for a dimension, comma separated, for messages.
[[nodiscard]] std::string accepted_units(Dimension d);

/// Factor that converts a value in `unit` to SI; throws std::invalid_argument when the unit is
/// unknown or of another dimension. The message starts with `field: `.
[[nodiscard]] double unit_factor(std::string_view unit, Dimension d, const std::string& field);

/// A unit symbol's dimension and factor to SI; empty when no dimension accepts it.
struct UnitInfo {
  Dimension dimension;
  double factor;
};
[[nodiscard]] std::optional<UnitInfo> find_unit(std::string_view symbol);

/// Parses "<number> <unit>" (space optional: "20N", "0.9 mm", "5 deg") into SI.
/// Throws std::invalid_argument naming `field` when the text has no number, no unit, or a unit
/// of the wrong dimension.
[[nodiscard]] double parse_quantity(std::string_view text, Dimension d, const std::string& field);

/// A pull-out direction written as an angle from the x axis ("30 deg", "0.5 rad"), rad: what
/// --direction and Python's `direction` take besides x and y. Throws InputError naming `field`.
[[nodiscard]] double direction_angle(std::string_view text, const std::string& field);

}  // namespace flexgrip::study
