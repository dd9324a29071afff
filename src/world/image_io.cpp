#include "image_io.hpp"

#include <stb/stb_image.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <ctxsar/core/error.hpp>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

namespace ctxsar::world::detail {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& message) {
  throw InputError(file.string(), 0, message);
}

std::vector<std::uint8_t> readAll(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) fail(file, "image file does not exist");
  if (!std::filesystem::is_regular_file(file, ec)) fail(file, "image path is not a regular file");
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) fail(file, "cannot read the image file size: " + ec.message());
  // A map image of kMaxImageCells RGBA pixels, with generous headroom for headers.
  if (size > static_cast<std::uintmax_t>(kMaxImageCells) * 4 + (1u << 20)) {
    fail(file,
         "image file is " + std::to_string(size) + " bytes; larger than any accepted map image");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open the image file for reading");
  std::vector<std::uint8_t> bytes(size);
  if (size > 0 &&
      !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) {
    fail(file, "cannot read the image file");
  }
  return bytes;
}

void checkSize(const std::filesystem::path& file, long long w, long long h) {
  if (w <= 0 || h <= 0)
    fail(file, "image has no pixels (" + std::to_string(w) + " x " + std::to_string(h) + ")");
  if (w > kMaxImageSide || h > kMaxImageSide || w * h > kMaxImageCells) {
    fail(file, "image is " + std::to_string(w) + " x " + std::to_string(h) +
                   " pixels; the limit is " + std::to_string(kMaxImageSide) +
                   " pixels a side and " + std::to_string(kMaxImageCells) + " pixels in all");
  }
}

/// Header of a binary PNM (P5 gray or P6 RGB), as netpbm defines it: magic, width, height,
/// maxval separated by whitespace and '#' comments, then one whitespace byte, then the pixels.
struct PnmHeader {
  int channels = 1;
  long long width = 0, height = 0, maxval = 0;
  std::size_t data_offset = 0;
};

PnmHeader parsePnmHeader(const std::filesystem::path& file, const std::vector<std::uint8_t>& b) {
  PnmHeader h;
  h.channels = b[1] == '6' ? 3 : 1;
  std::size_t i = 2;
  auto next_number = [&](const char* what) {
    for (;;) {
      while (i < b.size() && std::isspace(b[i])) ++i;
      if (i < b.size() && b[i] == '#') {
        while (i < b.size() && b[i] != '\n' && b[i] != '\r') ++i;
        continue;
      }
      break;
    }
    if (i >= b.size() || !std::isdigit(b[i]))
      fail(file, std::string("PNM header: expected the ") + what);
    long long v = 0;
    while (i < b.size() && std::isdigit(b[i])) {
      v = v * 10 + (b[i] - '0');
      if (v > 1'000'000'000)
        fail(file, std::string("PNM header: the ") + what + " is absurdly large");
      ++i;
    }
    return v;
  };
  h.width = next_number("width");
  h.height = next_number("height");
  h.maxval = next_number("maximum gray value");
  if (i >= b.size() || !std::isspace(b[i]))
    fail(file, "PNM header: expected one whitespace byte before the pixels");
  h.data_offset = i + 1;
  if (h.maxval < 1 || h.maxval > 65535) {
    fail(file, "PNM maximum gray value is " + std::to_string(h.maxval) + "; expected 1..65535");
  }
  return h;
}

std::uint32_t le32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return b[at] | (b[at + 1] << 8) | (b[at + 2] << 16) |
         (static_cast<std::uint32_t>(b[at + 3]) << 24);
}
std::uint16_t le16(const std::vector<std::uint8_t>& b, std::size_t at) {
  return static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8));
}

/// stb_image reads past the end of an uncompressed BMP as zeros; check the size instead.
void checkBmpLength(const std::filesystem::path& file, const std::vector<std::uint8_t>& b) {
  if (b.size() < 26) fail(file, "truncated BMP: the header is incomplete");
  const std::uint32_t offset = le32(b, 10);
  const std::uint32_t info_size = le32(b, 14);
  long long w = 0, h = 0;
  std::uint32_t bpp = 0, compression = 0;
  if (info_size == 12) {
    w = le16(b, 18);
    h = le16(b, 20);
    bpp = le16(b, 24);
  } else {
    if (b.size() < 34) fail(file, "truncated BMP: the header is incomplete");
    w = static_cast<std::int32_t>(le32(b, 18));
    h = static_cast<std::int32_t>(le32(b, 22));
    bpp = le16(b, 28);
    compression = le32(b, 30);
  }
  h = std::llabs(h);
  checkSize(file, w, h);
  // stb_image decodes BI_RGB (0) and BI_BITFIELDS (3). It refuses the other values it knows,
  // but reads the field as a signed int, so a "compression" of 0x80000000 or more passes its
  // `>= 4` test and is decoded as uncompressed pixels (the fuzzer found one that declared
  // 11011 x 4098 pixels in 98 bytes). Anything but 0 and 3 is refused here.
  if (compression != 0 && compression != 3) {
    fail(file, "BMP compression " + std::to_string(compression) +
                   " is not supported; save the map uncompressed (BI_RGB or BI_BITFIELDS), "
                   "or as PNG or PGM");
  }
  if (bpp == 0) fail(file, "BMP header: 0 bits per pixel");
  const long long stride = (w * bpp + 31) / 32 * 4;
  const long long expected = static_cast<long long>(offset) + stride * h;
  if (static_cast<long long>(b.size()) < expected) {
    fail(file, "truncated BMP: expected " + std::to_string(expected) + " bytes, the file has " +
                   std::to_string(b.size()));
  }
}

std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return (static_cast<std::uint32_t>(b[at]) << 24) | (b[at + 1] << 16) | (b[at + 2] << 8) |
         b[at + 3];
}

/// stb_image grows its IDAT buffer to a chunk's declared length before reading the chunk, so
/// a few bytes declaring a 1.4 GB chunk cost a 1.4 GB allocation (the fuzzer found one). Every
/// chunk up to IEND must fit in the file: length, type, data and CRC.
void checkPngChunks(const std::filesystem::path& file, const std::vector<std::uint8_t>& b) {
  std::size_t at = 8;  // after the signature
  while (at + 8 <= b.size()) {
    const std::uint32_t length = be32(b, at);
    const std::string type(reinterpret_cast<const char*>(&b[at + 4]), 4);
    const std::size_t left = b.size() - at;
    if (length > left || left - length < 12) {
      fail(file, "truncated PNG: chunk '" + type + "' at byte " + std::to_string(at) +
                     " declares " + std::to_string(length) + " bytes of data, the file has " +
                     std::to_string(left < 12 ? 0 : left - 12) + " left");
    }
    if (type == "IEND") return;
    at += 12 + static_cast<std::size_t>(length);
  }
  fail(file, "truncated PNG: the file ends before its IEND chunk");
}

struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

}  // namespace

RawImage readImage(const std::filesystem::path& file) {
  const std::vector<std::uint8_t> bytes = readAll(file);
  if (bytes.size() < 2) fail(file, "not an image: the file is empty or too short");
  if (bytes.size() > static_cast<std::size_t>(INT32_MAX)) fail(file, "image file too large");
  const int length = static_cast<int>(bytes.size());

  long long pnm_maxval = 255;
  if (bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7') {
    if (bytes[1] != '5' && bytes[1] != '6') {
      fail(file, std::string("PNM type P") + static_cast<char>(bytes[1]) +
                     " is not supported; save the map as a binary PGM (P5), PPM (P6), PNG or BMP");
    }
    const PnmHeader h = parsePnmHeader(file, bytes);
    checkSize(file, h.width, h.height);
    const long long need = h.width * h.height * h.channels * (h.maxval > 255 ? 2 : 1);
    const long long have =
        static_cast<long long>(bytes.size() - std::min(bytes.size(), h.data_offset));
    if (have < need) {
      fail(file, "truncated PNM: " + std::to_string(h.width) + " x " + std::to_string(h.height) +
                     " pixels need " + std::to_string(need) +
                     " bytes of pixel data, the file has " + std::to_string(have));
    }
    pnm_maxval = h.maxval;
  } else if (bytes[0] == 'B' && bytes[1] == 'M') {
    checkBmpLength(file, bytes);
  } else {
    // PNG is the one other format a map may use (docs/maps.md). stb_image would also take
    // TGA, PSD, GIF, HDR, PIC and JPEG, and some of them (TGA: no magic number at all) let a
    // few bytes that only declare a large image cost seconds and a gigabyte of zeros (the
    // fuzzer found one); they are refused here, by their first bytes.
    static constexpr std::uint8_t kPngMagic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (bytes.size() < sizeof kPngMagic ||
        std::memcmp(bytes.data(), kPngMagic, sizeof kPngMagic) != 0)
      fail(file, "not a readable image: binary PGM/PPM, PNG or BMP expected (the file starts "
                 "with none of their signatures)");
    checkPngChunks(file, bytes);
  }

  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(bytes.data(), length, &w, &h, &channels)) {
    const char* why = stbi_failure_reason();
    fail(file, std::string("not a readable image (binary PGM/PPM, PNG or BMP expected)") +
                   (why ? std::string(": ") + why : std::string()));
  }
  checkSize(file, w, h);

  RawImage img;
  img.width = w;
  img.height = h;
  img.channels = channels;
  const std::size_t count = static_cast<std::size_t>(w) * h * channels;
  int rw = 0, rh = 0, rc = 0;
  if (pnm_maxval > 255) {
    // 16-bit PNM: scale by its own maxval (stb_image would only drop the low byte).
    std::unique_ptr<stbi_us, StbFree> data(
        stbi_load_16_from_memory(bytes.data(), length, &rw, &rh, &rc, 0));
    if (!data || rw != w || rh != h || rc != channels) {
      const char* why = stbi_failure_reason();
      fail(file, std::string("cannot decode the image") +
                     (why ? std::string(": ") + why : std::string()));
    }
    img.pixels.resize(count);  // only now: a header may declare far more pixels than it holds
    for (std::size_t i = 0; i < count; ++i) {
      const double v = std::min<double>(data.get()[i], static_cast<double>(pnm_maxval));
      img.pixels[i] =
          static_cast<std::uint8_t>(std::lround(v * 255.0 / static_cast<double>(pnm_maxval)));
    }
    return img;
  }
  std::unique_ptr<stbi_uc, StbFree> data(
      stbi_load_from_memory(bytes.data(), length, &rw, &rh, &rc, 0));
  if (!data || rw != w || rh != h || rc != channels) {
    const char* why = stbi_failure_reason();
    fail(file,
         std::string("cannot decode the image") + (why ? std::string(": ") + why : std::string()));
  }
  img.pixels.resize(count);  // only now: a header may declare far more pixels than it holds
  if (pnm_maxval == 255) {
    std::memcpy(img.pixels.data(), data.get(), count);
  } else {
    // A PNM with maxval < 255 (e.g. 1 or 100): scale to 0..255 as netpbm readers do.
    for (std::size_t i = 0; i < count; ++i) {
      const double v = std::min<double>(data.get()[i], static_cast<double>(pnm_maxval));
      img.pixels[i] =
          static_cast<std::uint8_t>(std::lround(v * 255.0 / static_cast<double>(pnm_maxval)));
    }
  }
  return img;
}

}  // namespace ctxsar::world::detail
