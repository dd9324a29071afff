#include "png_writer.hpp"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

namespace ctxsar::mission {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

bool writeRgb24Png(cairo_surface_t* surface, const std::filesystem::path& png) {
  if (cairo_image_surface_get_format(surface) != CAIRO_FORMAT_RGB24) return false;
  cairo_surface_flush(surface);
  const int width = cairo_image_surface_get_width(surface);
  const int height = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  if (data == nullptr || width <= 0 || height <= 0) return false;
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(png.string().c_str(), "wb"));
  if (!file) return false;
  png_structp writer = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (writer == nullptr) return false;
  png_infop info = png_create_info_struct(writer);
  std::vector<unsigned char> row(static_cast<std::size_t>(width) * 3);
  // libpng reports errors by longjmp; nothing with a destructor is created after this point.
  if (info == nullptr || setjmp(png_jmpbuf(writer))) {
    png_destroy_write_struct(&writer, &info);
    return false;
  }
  png_init_io(writer, file.get());
  png_set_IHDR(writer, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  // One cheap filter and zlib's fastest level: the pictures are large flat areas, which
  // compress well either way (the files stay within ~1.5x of cairo's).
  png_set_filter(writer, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(writer, Z_BEST_SPEED);
  png_write_info(writer, info);
  for (int y = 0; y < height; ++y) {
    // RGB24: one native-endian 32-bit word per pixel, 0x00RRGGBB.
    const auto* px =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    for (int x = 0; x < width; ++x) {
      const std::uint32_t v = px[x];
      row[3 * static_cast<std::size_t>(x)] = static_cast<unsigned char>(v >> 16);
      row[3 * static_cast<std::size_t>(x) + 1] = static_cast<unsigned char>(v >> 8);
      row[3 * static_cast<std::size_t>(x) + 2] = static_cast<unsigned char>(v);
    }
    png_write_row(writer, row.data());
  }
  png_write_end(writer, nullptr);
  png_destroy_write_struct(&writer, &info);
  return std::fflush(file.get()) == 0;
}

}  // namespace ctxsar::mission
