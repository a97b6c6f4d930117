#include "study/units.hpp"

#include "errors/errors.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace flexgrip::study {

namespace {

struct UnitEntry {
  std::string_view symbol;
  Dimension dimension;
  double factor;
};

constexpr double deg = std::numbers::pi / 180.0;

constexpr std::array units{
    UnitEntry{"m", Dimension::length, 1.0},
    UnitEntry{"mm", Dimension::length, 1e-3},
    UnitEntry{"cm", Dimension::length, 1e-2},
    UnitEntry{"um", Dimension::length, 1e-6},
    UnitEntry{"N", Dimension::force, 1.0},
    UnitEntry{"mN", Dimension::force, 1e-3},
    UnitEntry{"kN", Dimension::force, 1e3},
    UnitEntry{"rad", Dimension::angle, 1.0},
    UnitEntry{"mrad", Dimension::angle, 1e-3},
    UnitEntry{"deg", Dimension::angle, deg},
    UnitEntry{"kg", Dimension::mass, 1.0},
    UnitEntry{"g", Dimension::mass, 1e-3},
    UnitEntry{"Pa", Dimension::pressure, 1.0},
    UnitEntry{"kPa", Dimension::pressure, 1e3},
    UnitEntry{"MPa", Dimension::pressure, 1e6},
    UnitEntry{"GPa", Dimension::pressure, 1e9},
    UnitEntry{"kg/m^3", Dimension::density, 1.0},
    UnitEntry{"g/cm^3", Dimension::density, 1e3},
    UnitEntry{"s", Dimension::time, 1.0},
    UnitEntry{"ms", Dimension::time, 1e-3},
    UnitEntry{"min", Dimension::time, 60.0},
    UnitEntry{"h", Dimension::time, 3600.0},
    UnitEntry{"m^2", Dimension::length_squared, 1.0},
    UnitEntry{"mm^2", Dimension::length_squared, 1e-6},
    UnitEntry{"N^2", Dimension::force_squared, 1.0},
    UnitEntry{"rad^2", Dimension::angle_squared, 1.0},
    UnitEntry{"deg^2", Dimension::angle_squared, deg* deg},
    UnitEntry{"N*m", Dimension::moment, 1.0},
    UnitEntry{"N*mm", Dimension::moment, 1e-3},
    UnitEntry{"Nm", Dimension::moment, 1.0},
    UnitEntry{"Nmm", Dimension::moment, 1e-3},
    UnitEntry{"N/m", Dimension::stiffness, 1.0},
    UnitEntry{"N/mm", Dimension::stiffness, 1e3},
};

}  // namespace

std::optional<UnitInfo> find_unit(std::string_view symbol) {
  for (const auto& u : units)
    if (u.symbol == symbol) return UnitInfo{u.dimension, u.factor};
  return std::nullopt;
}

std::string si_unit(Dimension d) {
  for (const auto& u : units)
    if (u.dimension == d && u.factor == 1.0) return std::string(u.symbol);
  return "?";
}

std::string dimension_name(Dimension d) {
  switch (d) {
    case Dimension::length:
      return "length";
    case Dimension::force:
      return "force";
    case Dimension::angle:
      return "angle";
    case Dimension::mass:
      return "mass";
    case Dimension::pressure:
      return "pressure";
    case Dimension::density:
      return "density";
    case Dimension::time:
      return "time";
    case Dimension::length_squared:
      return "squared length";
    case Dimension::force_squared:
      return "squared force";
    case Dimension::angle_squared:
      return "squared angle";
    case Dimension::moment:
      return "moment";
    case Dimension::stiffness:
      return "stiffness";
  }
  return "?";
}

std::string accepted_units(Dimension d) {
  std::string s;
  for (const auto& u : units)
    if (u.dimension == d) s += (s.empty() ? "" : ", ") + std::string(u.symbol);
  return s;
}

namespace {
/// "a force", "an angle".
std::string with_article(std::string_view name) {
  const bool vowel = !name.empty() && std::string_view("aeiou").find(name.front()) != std::string_view::npos;
  return (vowel ? "an " : "a ") + std::string(name);
}
}  // namespace

double unit_factor(std::string_view unit, Dimension d, const std::string& field) {
  for (const auto& u : units)
    if (u.symbol == unit) {
      if (u.dimension != d)
        throw InputError::about(field, "unit \"" + std::string(unit) + "\" is " + with_article(dimension_name(u.dimension)) +
                                           "; expected " + with_article(dimension_name(d)) + " in " + accepted_units(d));
      return u.factor;
    }
  throw InputError::about(
      field, "unknown unit \"" + std::string(unit) + "\"; expected " + with_article(dimension_name(d)) + " in " + accepted_units(d));
}

double parse_quantity(std::string_view text, Dimension d, const std::string& field) {
  auto trim = [](std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
  };
  const std::string_view t = trim(text);
  double value = 0.0;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (!t.empty() && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  const std::string example = "e.g. \"1 " + si_unit(d) + "\"";
  if (ec != std::errc() || ptr == first)
    throw InputError::about(field,
                            "\"" + std::string(text) + "\" is not a " + dimension_name(d) + "; write a number and a unit, " + example);
  if (!std::isfinite(value)) throw InputError::about(field, "\"" + std::string(text) + "\" is not finite; " + example);
  const std::string_view unit = trim(std::string_view(ptr, static_cast<std::size_t>(last - ptr)));
  if (unit.empty())
    throw InputError::about(field, "\"" + std::string(text) + "\" has no unit; write " + example + " (units: " + accepted_units(d) + ")");
  const double si = value * unit_factor(unit, d, field);
  if (!std::isfinite(si)) throw InputError::about(field, "\"" + std::string(text) + "\" is beyond the range of a double in SI units");
  return si;
}

double direction_angle(std::string_view text, const std::string& field) {
  try {
    return parse_quantity(text, Dimension::angle, field);
  } catch (const InputError&) {
    throw InputError(field, "\"" + std::string(text) + "\"", "expected x, y or an angle from the x axis such as \"30 deg\"");
  }
}

}  // namespace flexgrip::study
