#pragma once
// A PNG read back with cairo, for tests that look at the pixels of a picture ctxsar drew.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>

namespace ctxsar::testing {

struct PngImage {
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface{nullptr,
                                                                             cairo_surface_destroy};
  int width = 0;
  int height = 0;
  /// 0xRRGGBB at image pixel (column x, row y from the top).
  std::uint32_t at(int x, int y) const {
    const unsigned char* data = cairo_image_surface_get_data(surface.get());
    const int stride = cairo_image_surface_get_stride(surface.get());
    return reinterpret_cast<const std::uint32_t*>(data +
                                                  static_cast<std::ptrdiff_t>(y) * stride)[x] &
           0xffffffu;
  }
  int red(int x, int y) const { return (at(x, y) >> 16) & 0xff; }
  int green(int x, int y) const { return (at(x, y) >> 8) & 0xff; }
  int blue(int x, int y) const { return at(x, y) & 0xff; }
};

/// Reads `path`; a file cairo cannot read fails the calling test (the image is then empty).
inline PngImage readPng(const std::filesystem::path& path) {
  PngImage p;
  p.surface.reset(cairo_image_surface_create_from_png(path.string().c_str()));
  EXPECT_EQ(cairo_surface_status(p.surface.get()), CAIRO_STATUS_SUCCESS) << path;
  p.width = cairo_image_surface_get_width(p.surface.get());
  p.height = cairo_image_surface_get_height(p.surface.get());
  return p;
}

}  // namespace ctxsar::testing
