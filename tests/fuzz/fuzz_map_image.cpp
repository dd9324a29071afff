// libFuzzer target: a map image (PGM, PNG, BMP bytes) decoded as nav2 does in each mode and as a
// gray context layer. Only ctxsar::InputError may escape.
#include <ctxsar/core/error.hpp>
#include <ctxsar/world/nav2_map.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ctxsar::world;
  const auto file = ctxsar::fuzz::writeInput("input.img", data, size);
  Nav2MapMetadata meta;
  meta.image = file;
  meta.resolution_m = 0.5;
  GridGeometry geometry{};
  bool decoded = false;
  for (MapMode mode : {MapMode::Trinary, MapMode::Scale, MapMode::Raw}) {
    meta.mode = mode;
    meta.negate = mode == MapMode::Scale;
    try {
      auto grid = decodeNav2Map(meta);
      geometry = grid.geometry;
      decoded = true;
    } catch (const ctxsar::InputError&) {
    }
  }
  if (decoded) {
    try {
      (void)loadGrayLayer(file, geometry);
    } catch (const ctxsar::InputError&) {
    }
  }
  return 0;
}
