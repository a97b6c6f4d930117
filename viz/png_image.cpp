#include "viz/png_image.hpp"
#include "errors/errors.hpp"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace flexgrip::viz {

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

/// libpng's errors end in the caller's setjmp with nothing printed: libpng's own handler writes
/// "libpng error: ..." to stderr, a second line beside the one error flexgrip reports.
[[noreturn]] void png_error_quietly(png_structp png, png_const_charp) { png_longjmp(png, 1); }
void png_warning_quietly(png_structp, png_const_charp) {}
}  // namespace

void write_png(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw flexgrip::IoError(path + ": image has inconsistent size");
  File f(std::fopen(path.c_str(), "wb"));
  if (!f) throw flexgrip::IoError(path + ": cannot open for writing");
  errno = 0;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, png_error_quietly, png_warning_quietly);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw flexgrip::IoError(path + ": libpng could not start");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    const int error = errno;  // a failed fwrite's reason (a full disk, a file-size limit)
    throw flexgrip::IoError(path + ": libpng failed while writing" + (error != 0 ? std::string(" (") + std::strerror(error) + ")" : ""));
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) png_write_row(png, image.pixel(0, y));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(f.get()) != 0 || std::fclose(f.release()) != 0) throw flexgrip::IoError(path + ": write failed (the disk may be full)");
}

Image read_png(const std::string& path) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw flexgrip::IoError(path + ": cannot open for reading");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, png_error_quietly, png_warning_quietly);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw flexgrip::IoError(path + ": libpng could not start");
  }
  Image img;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw flexgrip::IoError(path + ": not a readable PNG");
  }
  png_init_io(png, f.get());
  png_read_info(png, info);
  png_set_strip_16(png);
  png_set_palette_to_rgb(png);
  png_set_strip_alpha(png);
  png_read_update_info(png, info);
  if (png_get_channels(png, info) != 3) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw flexgrip::IoError(path + ": expected an RGB PNG");
  }
  img = Image(static_cast<int>(png_get_image_width(png, info)), static_cast<int>(png_get_image_height(png, info)));
  for (int y = 0; y < img.height; ++y) png_read_row(png, img.pixel(0, y), nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return img;
}

}  // namespace flexgrip::viz
