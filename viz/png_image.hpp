#pragma once
/// @file RGB images and their PNG files (libpng).

#include <cstdint>
#include <string>
#include <vector>

namespace flexgrip::viz {

/// 8-bit RGB image, rows top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width·height·3 bytes

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 255) {}
  [[nodiscard]] std::uint8_t* pixel(int x, int y) { return rgb.data() + (static_cast<std::size_t>(y) * width + x) * 3; }
  [[nodiscard]] const std::uint8_t* pixel(int x, int y) const { return rgb.data() + (static_cast<std::size_t>(y) * width + x) * 3; }
};

/// Writes an 8-bit RGB PNG; throws std::runtime_error naming the path on failure.
void write_png(const std::string& path, const Image& image);

/// Reads an 8-bit RGB or RGBA PNG (alpha dropped); throws std::runtime_error on failure.
[[nodiscard]] Image read_png(const std::string& path);

}  // namespace flexgrip::viz
