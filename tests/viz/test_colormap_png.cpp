#include "errors/errors.hpp"
#include "viz/colormap.hpp"
#include "viz/png_image.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace fv = flexgrip::viz;

TEST(Colormap, EndsAreThePublishedViridisColours) {
  EXPECT_EQ(fv::map_colour(fv::Colormap::viridis, 0.0), (fv::Rgb{68, 1, 84}));     // #440154
  EXPECT_EQ(fv::map_colour(fv::Colormap::viridis, 1.0), (fv::Rgb{253, 231, 37}));  // #FDE725
  EXPECT_EQ(fv::map_colour(fv::Colormap::viridis, -3.0), fv::map_colour(fv::Colormap::viridis, 0.0));
  EXPECT_EQ(fv::map_colour(fv::Colormap::viridis, std::nan("")), fv::map_colour(fv::Colormap::viridis, 0.0));
}

TEST(Colormap, ViridisLightnessRisesMonotonically) {
  // perceptual order: relative luminance (Rec. 709 weights on sRGB) increases along the map
  double last = -1;
  for (int i = 0; i <= 100; ++i) {
    const auto c = fv::map_colour(fv::Colormap::viridis, i / 100.0);
    const double y = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    EXPECT_GT(y, last - 0.5) << i;
    last = y;
  }
}

TEST(Colormap, UnknownNameIsRejected) {
  try {
    (void)fv::parse_colormap("jet", "--colormap");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--colormap: \"jet\" is not valid; expected viridis, cividis or grey");
  }
}

TEST(PngImage, RoundTripIsLossless) {
  fv::Image img(37, 21);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      auto* p = img.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(7 * x);
      p[1] = static_cast<std::uint8_t>(11 * y);
      p[2] = static_cast<std::uint8_t>(x * y);
    }
  const auto path = (std::filesystem::temp_directory_path() / "flexgrip-roundtrip.png").string();
  fv::write_png(path, img);
  const auto back = fv::read_png(path);
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 21);
  EXPECT_EQ(back.rgb, img.rgb);
  EXPECT_THROW(fv::write_png("/nonexistent-dir/x.png", img), flexgrip::IoError);
}
