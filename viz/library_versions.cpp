#include "viz/library_versions.hpp"

#include <GL/osmesa.h>
#include <plplot.h>
#include <png.h>

#include <fmt/format.h>

namespace flexgrip::viz {

std::vector<std::pair<std::string, std::string>> library_versions() {
  char plplot[80] = {0};
  c_plgver(plplot);  // run time
  return {{"OSMesa API", fmt::format("{}.{}.{}", OSMESA_MAJOR_VERSION, OSMESA_MINOR_VERSION, OSMESA_PATCH_VERSION)},
          {"PLplot", plplot},
          {"libpng", png_get_libpng_ver(nullptr)}};
}

}  // namespace flexgrip::viz
