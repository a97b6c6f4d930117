#pragma once
/// @file Colour maps for scalar fields.

#include <array>
#include <cstdint>
#include <string>

namespace flexgrip::viz {

using Rgb = std::array<std::uint8_t, 3>;

enum class Colormap { viridis, cividis, grey };

/// Colour of t ∈ [0, 1] (clamped; NaN maps to the low end). viridis and cividis interpolate
/// their published 10-step palettes linearly in sRGB.
[[nodiscard]] Rgb map_colour(Colormap map, double t);

/// "viridis", "cividis" or "grey"; throws std::invalid_argument naming `field` otherwise.
[[nodiscard]] Colormap parse_colormap(const std::string& name, const std::string& field);

}  // namespace flexgrip::viz
