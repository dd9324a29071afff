#pragma once
/// @file
/// nav2 map_server's map files, decoded exactly as nav2_map_server/src/map_io.cpp does.

#include <cstdint>
#include <ctxsar/world/grid.hpp>
#include <filesystem>
#include <string>

namespace ctxsar::world {

enum class MapMode { Trinary, Scale, Raw };

/// The keys of a nav2 map YAML (image, resolution, origin, negate, occupied_thresh,
/// free_thresh, mode), with the image path resolved against the YAML's folder.
struct Nav2MapMetadata {
  std::filesystem::path yaml_file;  ///< where the metadata was read from ("" if inline)
  std::filesystem::path image;      ///< absolute or relative to the YAML's folder, resolved
  int image_line = 0;               ///< 1-based line of the `image` key in yaml_file (0 unknown)
  double resolution_m = 0.0;
  double origin[3] = {0.0, 0.0, 0.0};
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::Trinary;
};

/// An occupancy grid as nav2 produces it: 100 occupied, 0 free, -1 unknown (scale mode gives
/// 0..100 between the thresholds).
struct OccupancyGrid : GridLayer<std::int8_t> {
  static constexpr std::int8_t kOccupied = 100;
  static constexpr std::int8_t kFree = 0;
  static constexpr std::int8_t kUnknown = -1;
};

/// Reads a map YAML file. Throws ctxsar::InputError naming the file, line and key on a missing
/// or ill-typed key, a non-finite or non-positive resolution, NaN origins, thresholds outside
/// [0, 1] or free_thresh >= occupied_thresh, and an unknown mode.
Nav2MapMetadata loadNav2MapMetadata(const std::filesystem::path& yaml_file);

/// Decodes a map image (PGM, PNG or BMP) with nav2's rules: shade = mean of the colour channels
/// (alpha averaged in for trinary), occ = negate ? shade : 1 - shade, strict thresholds, rows
/// flipped so cell 0 is the lower-left pixel. Throws ctxsar::InputError on a missing, truncated
/// or non-image file, or an image of absurd size.
OccupancyGrid decodeNav2Map(const Nav2MapMetadata& meta);

/// loadNav2MapMetadata + decodeNav2Map.
OccupancyGrid loadNav2Map(const std::filesystem::path& yaml_file);

/// An 8-bit gray image as stored (no thresholds), rows flipped like the occupancy grid; used
/// for context and terrain layers. Colour images are averaged to gray. Throws InputError.
GridLayer<std::uint8_t> loadGrayLayer(const std::filesystem::path& image_file,
                                      const GridGeometry& geometry);

/// As above; `reference` names what the layer must match in the size-mismatch message (e.g.
/// "the occupancy image 'occupancy.pgm'"). A layer whose size differs from geometry's throws an
/// InputError naming the file and both sizes.
GridLayer<std::uint8_t> loadGrayLayer(const std::filesystem::path& image_file,
                                      const GridGeometry& geometry, const std::string& reference);

/// The text nav2 uses for a mode: "trinary", "scale", "raw".
const char* toString(MapMode mode);

}  // namespace ctxsar::world
