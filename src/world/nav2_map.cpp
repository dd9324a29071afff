#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/world/nav2_map.hpp>

#include "image_io.hpp"
#include "nav2_yaml.hpp"

namespace ctxsar::world {

const char* toString(MapMode mode) {
  switch (mode) {
    case MapMode::Trinary:
      return "trinary";
    case MapMode::Scale:
      return "scale";
    case MapMode::Raw:
      return "raw";
  }
  return "trinary";
}

namespace detail {

Nav2MapMetadata readNav2Keys(const YamlDoc& doc, const YAML::Node& map) {
  Nav2MapMetadata meta;
  meta.yaml_file = doc.file;

  const YAML::Node image = requireKey(doc, map, "image");
  const std::string image_name = asString(doc, image, "'image'");
  if (image_name.empty()) doc.fail(image, "'image' is empty; expected the path of the map image");
  meta.image = resolvePath(doc, image_name);
  meta.image_line = lineOf(image);

  const YAML::Node resolution = requireKey(doc, map, "resolution");
  meta.resolution_m = asFinite(doc, resolution, "'resolution' (metres per cell)");
  if (!(meta.resolution_m > 0.0)) {
    doc.fail(resolution, "'resolution' must be a positive number of metres per cell, got " +
                             resolution.Scalar());
  }

  const std::vector<double> origin =
      asFiniteVector(doc, requireKey(doc, map, "origin"), 3, "'origin'", "[x_m, y_m, yaw_rad]");
  for (int i = 0; i < 3; ++i) meta.origin[i] = origin[static_cast<std::size_t>(i)];

  // nav2 reads negate as an int first, then as a bool.
  const YAML::Node negate = requireKey(doc, map, "negate");
  if (negate.IsScalar()) {
    try {
      meta.negate = negate.as<int>() != 0;
    } catch (const YAML::Exception&) {
      meta.negate = asBool(doc, negate, "'negate' (0 or 1)");
    }
  } else {
    asBool(doc, negate, "'negate' (0 or 1)");
  }

  auto threshold = [&](const char* key) {
    const YAML::Node node = requireKey(doc, map, key);
    const double v = asFinite(doc, node, std::string("'") + key + "'");
    if (v < 0.0 || v > 1.0)
      doc.fail(node, std::string("'") + key + "' must be in [0, 1], got " + node.Scalar());
    return v;
  };
  meta.occupied_thresh = threshold("occupied_thresh");
  meta.free_thresh = threshold("free_thresh");
  if (!(meta.free_thresh < meta.occupied_thresh)) {
    doc.fail(map["free_thresh"], "'free_thresh' (" + map["free_thresh"].Scalar() +
                                     ") must be less than 'occupied_thresh' (" +
                                     map["occupied_thresh"].Scalar() + ")");
  }

  const YAML::Node mode = map["mode"];
  if (mode.IsDefined()) {
    const std::string m = asString(doc, mode, "'mode'");
    if (m == "trinary") {
      meta.mode = MapMode::Trinary;
    } else if (m == "scale") {
      meta.mode = MapMode::Scale;
    } else if (m == "raw") {
      meta.mode = MapMode::Raw;
    } else {
      doc.fail(mode, "'mode' is '" + m + "'; expected trinary, scale or raw");
    }
  }
  return meta;
}

}  // namespace detail

Nav2MapMetadata loadNav2MapMetadata(const std::filesystem::path& yaml_file) {
  const detail::YamlDoc doc = detail::loadYamlFile(yaml_file);
  detail::requireMap(doc, doc.root, "the map file");
  return detail::readNav2Keys(doc, doc.root);
}

namespace {

/// Throws unless the image exists, naming the YAML key that points at it when known.
void requireImageFile(const Nav2MapMetadata& meta) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(meta.image, ec)) return;
  const std::string what = "map image '" + meta.image.string() + "' does not exist";
  if (!meta.yaml_file.empty()) throw InputError(meta.yaml_file.string(), meta.image_line, what);
  throw InputError(meta.image.string(), 0, what);
}

}  // namespace

OccupancyGrid decodeNav2Map(const Nav2MapMetadata& meta) {
  if (!(meta.resolution_m > 0.0) || !std::isfinite(meta.resolution_m)) {
    throw InputError(meta.yaml_file.string(), 0,
                     "resolution must be a positive number of metres per cell");
  }
  requireImageFile(meta);
  const detail::RawImage img = detail::readImage(meta.image);

  OccupancyGrid grid;
  grid.geometry.width = img.width;
  grid.geometry.height = img.height;
  grid.geometry.resolution_m = meta.resolution_m;
  grid.geometry.origin_x_m = meta.origin[0];
  grid.geometry.origin_y_m = meta.origin[1];
  grid.geometry.origin_yaw_rad = meta.origin[2];
  grid.data.assign(static_cast<std::size_t>(img.width) * img.height, OccupancyGrid::kUnknown);

  const bool gray = img.channels < 3;
  const bool alpha = img.hasAlpha();
  const int alpha_index = img.channels - 1;
  // nav2_map_server/src/map_io.cpp, loadMapFromFile.
  for (int row = 0; row < img.height; ++row) {
    for (int col = 0; col < img.width; ++col) {
      const std::uint8_t* p = img.pixel(col, row);
      double sum = gray ? 3.0 * p[0] : static_cast<double>(p[0]) + p[1] + p[2];
      int n = 3;
      if (meta.mode == MapMode::Trinary && alpha) {
        // nav2 averages (MaxRGB - opacity), i.e. the usual alpha, in with the colour channels.
        sum += p[alpha_index];
        n = 4;
      }
      const double mean = sum / n;
      const double shade = mean / 255.0;
      const double occ = meta.negate ? shade : 1.0 - shade;

      std::int8_t cell = OccupancyGrid::kUnknown;
      switch (meta.mode) {
        case MapMode::Trinary:
          if (meta.occupied_thresh < occ) {
            cell = OccupancyGrid::kOccupied;
          } else if (occ < meta.free_thresh) {
            cell = OccupancyGrid::kFree;
          }
          break;
        case MapMode::Scale:
          if (alpha && p[alpha_index] != 255) {
            cell = OccupancyGrid::kUnknown;
          } else if (meta.occupied_thresh < occ) {
            cell = OccupancyGrid::kOccupied;
          } else if (occ < meta.free_thresh) {
            cell = OccupancyGrid::kFree;
          } else {
            cell = static_cast<std::int8_t>(std::rint(
                (occ - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh) * 100.0));
          }
          break;
        case MapMode::Raw:
          // nav2 assigns the mean to an int8_t: truncation.
          if (0.0 <= mean && mean <= 100.0) cell = static_cast<std::int8_t>(mean);
          break;
      }
      grid.data[static_cast<std::size_t>(img.height - row - 1) * img.width + col] = cell;
    }
  }
  return grid;
}

OccupancyGrid loadNav2Map(const std::filesystem::path& yaml_file) {
  return decodeNav2Map(loadNav2MapMetadata(yaml_file));
}

GridLayer<std::uint8_t> loadGrayLayer(const std::filesystem::path& image_file,
                                      const GridGeometry& geometry) {
  return loadGrayLayer(image_file, geometry, "the map");
}

GridLayer<std::uint8_t> loadGrayLayer(const std::filesystem::path& image_file,
                                      const GridGeometry& geometry, const std::string& reference) {
  const detail::RawImage img = detail::readImage(image_file);
  if (img.width != geometry.width || img.height != geometry.height) {
    throw InputError(image_file.string(), 0,
                     "layer image is " + std::to_string(img.width) + " x " +
                         std::to_string(img.height) + " pixels but " + reference + " is " +
                         std::to_string(geometry.width) + " x " + std::to_string(geometry.height) +
                         "; layers must have the same size");
  }
  GridLayer<std::uint8_t> layer;
  layer.geometry = geometry;
  layer.data.resize(static_cast<std::size_t>(img.width) * img.height);
  const bool gray = img.channels < 3;
  for (int row = 0; row < img.height; ++row) {
    for (int col = 0; col < img.width; ++col) {
      const std::uint8_t* p = img.pixel(col, row);
      const std::uint8_t v =
          gray ? p[0] : static_cast<std::uint8_t>((static_cast<int>(p[0]) + p[1] + p[2] + 1) / 3);
      layer.data[static_cast<std::size_t>(img.height - row - 1) * img.width + col] = v;
    }
  }
  return layer;
}

}  // namespace ctxsar::world
