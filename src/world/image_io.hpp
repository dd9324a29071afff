#pragma once
/// @file
/// Internal (not installed): reading map images (binary PGM/PPM, PNG, BMP) with stb_image, with
/// the checks stb_image does not make (truncated PNM/BMP pixel data, PNM maxval other than 255,
/// absurd sizes).

#include <cstdint>
#include <filesystem>
#include <vector>

namespace ctxsar::world::detail {

/// Largest accepted image side and cell count: larger images are rejected before allocating.
inline constexpr int kMaxImageSide = 20000;
inline constexpr long long kMaxImageCells = 100'000'000;

/// An 8-bit image as stored: `channels` is 1 (gray), 2 (gray, alpha), 3 (RGB) or 4 (RGBA);
/// pixels are row-major from the TOP-LEFT pixel (image order, not grid order).
struct RawImage {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::uint8_t> pixels;

  const std::uint8_t* pixel(int column, int row) const {
    return pixels.data() + (static_cast<std::size_t>(row) * width + column) * channels;
  }
  bool hasAlpha() const { return channels == 2 || channels == 4; }
};

/// Reads an image file. Throws ctxsar::InputError(file, 0, ...) on a missing, unreadable,
/// truncated or non-image file, an ASCII PNM, or an image larger than the limits above.
RawImage readImage(const std::filesystem::path& file);

}  // namespace ctxsar::world::detail
