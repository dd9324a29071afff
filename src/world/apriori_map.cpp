#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/world/apriori_map.hpp>

#include "nav2_yaml.hpp"

namespace ctxsar::world {

std::string_view toAtom(Mobility m) {
  switch (m) {
    case Mobility::Easy:
      return "easyMobility";
    case Mobility::Medium:
      return "mediumMobility";
    case Mobility::Hard:
      return "hardMobility";
    case Mobility::Unknown:
      return "unknown";
  }
  return "unknown";
}

std::string_view toAtom(VictimDifficulty v) {
  switch (v) {
    case VictimDifficulty::Easy:
      return "easyIdVictims";
    case VictimDifficulty::Medium:
      return "mediumIdVictims";
    case VictimDifficulty::Hard:
      return "hardIdVictims";
    case VictimDifficulty::Unknown:
      return "unknown";
  }
  return "unknown";
}

namespace {

/// Gray 254/127/0/205 to a level; anything else is an error naming the pixel as in the image
/// (column from the left, row from the top).
template <typename Level>
GridLayer<Level> contextLayer(const std::filesystem::path& image, const GridGeometry& geometry,
                              const std::string& reference, const char* layer_name) {
  const GridLayer<std::uint8_t> gray = loadGrayLayer(image, geometry, reference);
  GridLayer<Level> out;
  out.geometry = geometry;
  out.data.resize(gray.data.size());
  for (int iy = 0; iy < geometry.height; ++iy) {
    for (int ix = 0; ix < geometry.width; ++ix) {
      const Cell c{ix, iy};
      const std::uint8_t v = gray.at(c);
      Level level = Level::Unknown;
      switch (v) {
        case 254:
          level = Level::Easy;
          break;
        case 127:
          level = Level::Medium;
          break;
        case 0:
          level = Level::Hard;
          break;
        case 205:
          level = Level::Unknown;
          break;
        default:
          throw InputError(image.string(), 0,
                           std::string(layer_name) + " layer: pixel (" + std::to_string(ix) + ", " +
                               std::to_string(geometry.height - 1 - iy) +
                               ") (column, row from the top-left of the image) has gray value " +
                               std::to_string(v) +
                               "; expected 254 (easy), 127 (medium), 0 (hard) or 205 (unknown)");
      }
      out.at(c) = level;
    }
  }
  return out;
}

template <typename Level>
GridLayer<Level> unknownLayer(const GridGeometry& geometry) {
  GridLayer<Level> out;
  out.geometry = geometry;
  out.data.assign(static_cast<std::size_t>(geometry.width) * geometry.height, Level::Unknown);
  return out;
}

}  // namespace

AprioriMap AprioriMap::load(const std::filesystem::path& yaml_file) {
  const std::filesystem::path absolute = std::filesystem::absolute(yaml_file).lexically_normal();
  const detail::YamlDoc doc = detail::loadYamlFile(absolute);
  detail::requireMap(doc, doc.root, "the a priori map file");
  detail::rejectUnknownKeys(doc, doc.root,
                            {"image", "resolution", "origin", "negate", "occupied_thresh",
                             "free_thresh", "mode", "mobility", "victims", "comm_points"},
                            "the a priori map");
  const Nav2MapMetadata meta = detail::readNav2Keys(doc, doc.root);
  OccupancyGrid occupancy = decodeNav2Map(meta);
  const GridGeometry& geometry = occupancy.geometry;
  const std::string reference = "the occupancy image '" + meta.image.filename().string() + "'";

  auto layerPath = [&](const char* key) -> std::optional<std::filesystem::path> {
    const YAML::Node node = doc.root[key];
    if (!node.IsDefined() || node.IsNull()) return std::nullopt;
    const std::string name = detail::asString(doc, node, std::string("'") + key + "'");
    if (name.empty())
      doc.fail(node, std::string("'") + key + "' is empty; expected the path of a PGM layer");
    std::filesystem::path path = detail::resolvePath(doc, name);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      doc.fail(node, std::string(key) + " layer image '" + path.string() + "' does not exist");
    }
    return path;
  };

  GridLayer<Mobility> mobility = unknownLayer<Mobility>(geometry);
  if (auto path = layerPath("mobility"))
    mobility = contextLayer<Mobility>(*path, geometry, reference, "mobility");
  GridLayer<VictimDifficulty> victims = unknownLayer<VictimDifficulty>(geometry);
  if (auto path = layerPath("victims")) {
    victims = contextLayer<VictimDifficulty>(*path, geometry, reference, "victims");
  }

  std::vector<CommPoint> comm_points;
  const YAML::Node comm = doc.root["comm_points"];
  if (comm.IsDefined() && !comm.IsNull()) {
    if (!comm.IsSequence()) doc.fail(comm, "'comm_points' must be a sequence of [x_m, y_m] points");
    for (std::size_t i = 0; i < comm.size(); ++i) {
      const std::vector<double> xy = detail::asFiniteVector(
          doc, comm[i], 2, "comm_points[" + std::to_string(i) + "]", "[x_m, y_m]");
      comm_points.push_back({xy[0], xy[1]});
    }
  }
  return AprioriMap(std::move(occupancy), std::move(mobility), std::move(victims),
                    std::move(comm_points), absolute);
}

AprioriMap::AprioriMap(OccupancyGrid occupancy, GridLayer<Mobility> mobility,
                       GridLayer<VictimDifficulty> victims, std::vector<CommPoint> comm_points,
                       std::filesystem::path source)
    : occupancy_(std::move(occupancy)),
      mobility_(std::move(mobility)),
      victims_(std::move(victims)),
      comm_points_(std::move(comm_points)),
      source_(std::move(source)) {
  const GridGeometry& g = occupancy_.geometry;
  const std::size_t cells = static_cast<std::size_t>(g.width) * g.height;
  if (g.width < 0 || g.height < 0 || !(g.resolution_m > 0.0)) {
    throw LogicError("AprioriMap: the occupancy grid has an invalid geometry");
  }
  if (occupancy_.data.size() != cells)
    throw LogicError("AprioriMap: occupancy data size != width * height");
  if (!(mobility_.geometry == g) || mobility_.data.size() != cells) {
    throw LogicError("AprioriMap: the mobility layer's geometry differs from the occupancy grid's");
  }
  if (!(victims_.geometry == g) || victims_.data.size() != cells) {
    throw LogicError("AprioriMap: the victims layer's geometry differs from the occupancy grid's");
  }
}

Mobility AprioriMap::mobilityAt(double x_m, double y_m) const {
  const auto c = geometry().cellAt(x_m, y_m);
  return c ? mobility_.at(*c) : Mobility::Unknown;
}

VictimDifficulty AprioriMap::victimsAt(double x_m, double y_m) const {
  const auto c = geometry().cellAt(x_m, y_m);
  return c ? victims_.at(*c) : VictimDifficulty::Unknown;
}

}  // namespace ctxsar::world
