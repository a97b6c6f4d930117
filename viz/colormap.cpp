#include "viz/colormap.hpp"
#include "errors/errors.hpp"

#include <cmath>
#include <stdexcept>

namespace flexgrip::viz {

namespace {
// Published 10-step palettes (van der Walt & Smith 2015; Nuñez et al. 2018), sRGB.
constexpr Rgb viridis[10] = {{68, 1, 84},    {72, 40, 120},  {62, 74, 137},  {49, 104, 142}, {38, 130, 142},
                             {31, 158, 137}, {53, 183, 121}, {109, 205, 89}, {180, 222, 44}, {253, 231, 37}};
constexpr Rgb cividis[10] = {{0, 32, 77},     {0, 52, 110},    {57, 72, 108},   {87, 92, 109},  {112, 113, 115},
                             {138, 135, 121}, {166, 157, 117}, {196, 180, 108}, {227, 205, 92}, {255, 234, 70}};

Rgb interpolate(const Rgb (&stops)[10], double t) {
  const double x = t * 9.0;
  const int i = std::min(8, static_cast<int>(std::floor(x)));
  const double f = x - i;
  Rgb c{};
  for (int k = 0; k < 3; ++k)
    c[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(
        std::lround((1.0 - f) * stops[i][static_cast<std::size_t>(k)] + f * stops[i + 1][static_cast<std::size_t>(k)]));
  return c;
}
}  // namespace

Rgb map_colour(Colormap map, double t) {
  if (!(t >= 0.0)) t = 0.0;
  if (t > 1.0) t = 1.0;
  switch (map) {
    case Colormap::viridis:
      return interpolate(viridis, t);
    case Colormap::cividis:
      return interpolate(cividis, t);
    case Colormap::grey: {
      const auto v = static_cast<std::uint8_t>(std::lround(255.0 * t));
      return {v, v, v};
    }
  }
  return {0, 0, 0};
}

Colormap parse_colormap(const std::string& name, const std::string& field) {
  if (name == "viridis") return Colormap::viridis;
  if (name == "cividis") return Colormap::cividis;
  if (name == "grey") return Colormap::grey;
  throw flexgrip::InputError(field + ": \"" + name + "\" is not valid; expected viridis, cividis or grey");
}

}  // namespace flexgrip::viz
