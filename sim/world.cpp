#include <algorithm>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/sim/world.hpp>
#include <string>

#include "world/nav2_yaml.hpp"
#include "world/yaml_util.hpp"

namespace ctxsar::sim {

namespace wd = world::detail;
using world::Cell;

namespace {

/// A path key whose file must exist; the error names the key's line.
std::filesystem::path existingPath(const wd::YamlDoc& doc, const YAML::Node& node,
                                   const std::string& what) {
  const std::string name = wd::asString(doc, node, what);
  if (name.empty()) doc.fail(node, what + " is empty; expected a file path");
  std::filesystem::path path = wd::resolvePath(doc, name);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    doc.fail(node, what + " '" + path.string() + "' does not exist");
  return path;
}

world::OccupancyGrid loadWalls(const wd::YamlDoc& doc, const YAML::Node& node,
                               std::string& walls_image) {
  world::Nav2MapMetadata meta;
  if (node.IsScalar()) {
    meta = world::loadNav2MapMetadata(existingPath(doc, node, "'walls' (a nav2 map YAML)"));
  } else if (node.IsMap()) {
    std::initializer_list<const char*> keys = {"image",           "resolution",  "origin", "negate",
                                               "occupied_thresh", "free_thresh", "mode"};
    wd::rejectUnknownKeys(doc, node, keys, "'walls' (nav2 map keys)");
    meta = wd::readNav2Keys(doc, node);
  } else {
    doc.fail(node, "'walls' must be a mapping of nav2 map keys or the path of a nav2 map YAML");
  }
  walls_image = meta.image.filename().string();
  return world::decodeNav2Map(meta);
}

Terrain loadTerrain(const wd::YamlDoc& doc, const YAML::Node& node,
                    const world::GridGeometry& geometry, const std::string& walls_image) {
  Terrain terrain;
  if (!node.IsDefined() || node.IsNull()) return terrain;
  wd::requireMap(doc, node, "'terrain'");
  wd::rejectUnknownKeys(doc, node, {"height", "height_scale_m", "roughness", "holes"}, "'terrain'");
  const std::string reference = "the walls image '" + walls_image + "'";
  auto layer = [&](const char* key) -> std::optional<world::GridLayer<std::uint8_t>> {
    const YAML::Node n = node[key];
    if (!n.IsDefined() || n.IsNull()) return std::nullopt;
    return world::loadGrayLayer(existingPath(doc, n, std::string("terrain '") + key + "'"),
                                geometry, reference);
  };
  terrain.height = layer("height");
  terrain.roughness = layer("roughness");
  terrain.holes = layer("holes");
  const YAML::Node scale = node["height_scale_m"];
  if (scale.IsDefined()) {
    terrain.height_scale_m = wd::asFinite(doc, scale, "'height_scale_m'");
    if (!(terrain.height_scale_m > 0.0))
      doc.fail(scale, "'height_scale_m' must be > 0 metres per gray level");
  } else if (terrain.height) {
    doc.fail(node, "missing key 'height_scale_m' (metres per gray level of the height layer)");
  }
  return terrain;
}

/// A sequence of mappings (or nothing): `what` names it.
YAML::Node listOf(const wd::YamlDoc& doc, const YAML::Node& root, const char* key) {
  const YAML::Node n = root[key];
  if (!n.IsDefined() || n.IsNull()) return YAML::Node(YAML::NodeType::Sequence);
  if (!n.IsSequence())
    doc.fail(n, std::string("'") + key + "' must be a sequence (a list of - {...} entries)");
  for (const auto& item : n) wd::requireMap(doc, item, std::string("each entry of '") + key + "'");
  return n;
}

double optionalNumber(const wd::YamlDoc& doc, const YAML::Node& map, const char* key,
                      double fallback, const std::string& what) {
  const YAML::Node n = map[key];
  return n.IsDefined() ? wd::asFinite(doc, n, what) : fallback;
}

}  // namespace

World World::load(const std::filesystem::path& yaml_file) {
  const std::filesystem::path absolute = std::filesystem::absolute(yaml_file).lexically_normal();
  const wd::YamlDoc doc = wd::loadYamlFile(absolute);
  const YAML::Node& root = doc.root;
  wd::requireMap(doc, root, "the world file");
  wd::rejectUnknownKeys(
      doc, root,
      {"description", "apriori", "walls", "terrain", "victims", "comm_stations", "events", "start"},
      "the world");

  std::filesystem::path apriori;
  if (const YAML::Node n = root["apriori"]; n.IsDefined() && !n.IsNull()) {
    apriori = existingPath(doc, n, "'apriori' (the a priori map YAML)").lexically_normal();
  }

  std::string walls_image;
  world::OccupancyGrid walls = loadWalls(doc, wd::requireKey(doc, root, "walls"), walls_image);
  const world::GridGeometry& g = walls.geometry;
  Terrain terrain = loadTerrain(doc, root["terrain"], g, walls_image);

  // Positions must be inside the world: on the grid and not in an outside (unknown) cell.
  auto inside = [&](const YAML::Node& node, double x, double y, const std::string& what) {
    const auto c = g.cellAt(x, y);
    if (!c) {
      doc.fail(node, what + " (" + wd::formatNumber(x) + ", " + wd::formatNumber(y) +
                         ") is off the walls map, which spans x " + wd::formatNumber(g.origin_x_m) +
                         ".." + wd::formatNumber(g.origin_x_m + g.width * g.resolution_m) + ", y " +
                         wd::formatNumber(g.origin_y_m) + ".." +
                         wd::formatNumber(g.origin_y_m + g.height * g.resolution_m) + " m");
    }
    if (walls.at(*c) == world::OccupancyGrid::kUnknown) {
      doc.fail(node, what + " (" + wd::formatNumber(x) + ", " + wd::formatNumber(y) +
                         ") is in an unknown walls cell, i.e. outside the world");
    }
    return *c;
  };

  std::vector<Victim> victims;
  const YAML::Node victim_list = listOf(doc, root, "victims");
  for (std::size_t i = 0; i < victim_list.size(); ++i) {
    const YAML::Node v = victim_list[i];
    const std::string what = "victims[" + std::to_string(i) + "]";
    wd::rejectUnknownKeys(doc, v, {"pos", "z", "occlusion"}, what);
    Victim victim;
    victim.id = static_cast<int>(i);
    const YAML::Node pos = wd::requireKey(doc, v, "pos");
    const auto xy = wd::asFiniteVector(doc, pos, 2, what + " pos", "[x_m, y_m]");
    victim.x_m = xy[0];
    victim.y_m = xy[1];
    inside(pos, victim.x_m, victim.y_m, what + " pos");
    victim.z_m = optionalNumber(doc, v, "z", 0.0, what + " z");
    if (victim.z_m < 0.0) doc.fail(v["z"], what + " z must be >= 0 m above the ground");
    victim.occlusion = optionalNumber(doc, v, "occlusion", 0.0, what + " occlusion");
    if (victim.occlusion < 0.0 || victim.occlusion > 1.0)
      doc.fail(v["occlusion"], what + " occlusion must be in [0, 1]");
    victims.push_back(victim);
  }

  std::vector<CommStation> stations;
  const YAML::Node station_list = listOf(doc, root, "comm_stations");
  for (std::size_t i = 0; i < station_list.size(); ++i) {
    const YAML::Node s = station_list[i];
    const std::string what = "comm_stations[" + std::to_string(i) + "]";
    wd::rejectUnknownKeys(doc, s, {"pos", "range_m"}, what);
    const YAML::Node pos = wd::requireKey(doc, s, "pos");
    const auto xy = wd::asFiniteVector(doc, pos, 2, what + " pos", "[x_m, y_m]");
    inside(pos, xy[0], xy[1], what + " pos");
    const YAML::Node range = wd::requireKey(doc, s, "range_m");
    const double range_m = wd::asFinite(doc, range, what + " range_m");
    if (!(range_m > 0.0)) doc.fail(range, what + " range_m must be > 0 m");
    stations.push_back({xy[0], xy[1], range_m});
  }

  std::vector<BlockEvent> events;
  const YAML::Node event_list = listOf(doc, root, "events");
  for (std::size_t i = 0; i < event_list.size(); ++i) {
    const YAML::Node e = event_list[i];
    const std::string what = "events[" + std::to_string(i) + "]";
    wd::rejectUnknownKeys(doc, e, {"at_s", "block", "width_m"}, what);
    BlockEvent event;
    const YAML::Node at = wd::requireKey(doc, e, "at_s");
    event.at_s = wd::asFinite(doc, at, what + " at_s");
    if (event.at_s < 0.0) doc.fail(at, what + " at_s must be >= 0 s");
    const YAML::Node block = wd::requireKey(doc, e, "block");
    if (!block.IsSequence() || block.size() != 2) {
      doc.fail(block, what + " block must be [[x0_m, y0_m], [x1_m, y1_m]]");
    }
    const auto p0 = wd::asFiniteVector(doc, block[0], 2, what + " block[0]", "[x_m, y_m]");
    const auto p1 = wd::asFiniteVector(doc, block[1], 2, what + " block[1]", "[x_m, y_m]");
    event.x0_m = p0[0];
    event.y0_m = p0[1];
    event.x1_m = p1[0];
    event.y1_m = p1[1];
    const YAML::Node width = wd::requireKey(doc, e, "width_m");
    event.width_m = wd::asFinite(doc, width, what + " width_m");
    if (!(event.width_m > 0.0)) doc.fail(width, what + " width_m must be > 0 m");
    events.push_back(event);
  }

  const YAML::Node start_node = wd::requireKey(doc, root, "start");
  const auto s = wd::asFiniteVector(doc, start_node, 3, "'start'", "[x_m, y_m, yaw_rad]");
  const Cell start_cell = inside(start_node, s[0], s[1], "'start'");
  if (walls.at(start_cell) == world::OccupancyGrid::kOccupied) {
    doc.fail(start_node, "'start' (" + wd::formatNumber(s[0]) + ", " + wd::formatNumber(s[1]) +
                             ") is inside a wall");
  }

  return World(std::move(walls), std::move(terrain), std::move(victims), std::move(stations),
               std::move(events), Pose2{s[0], s[1], s[2]}, std::move(apriori), absolute);
}

World::World(world::OccupancyGrid walls, Terrain terrain, std::vector<Victim> victims,
             std::vector<CommStation> comm_stations, std::vector<BlockEvent> events, Pose2 start,
             std::filesystem::path apriori, std::filesystem::path source)
    : walls_(std::move(walls)),
      terrain_(std::move(terrain)),
      victims_(std::move(victims)),
      comm_stations_(std::move(comm_stations)),
      events_(std::move(events)),
      start_(start),
      apriori_(std::move(apriori)),
      source_(std::move(source)) {
  const world::GridGeometry& g = walls_.geometry;
  const std::size_t cells = static_cast<std::size_t>(std::max(g.width, 0)) *
                            static_cast<std::size_t>(std::max(g.height, 0));
  if (g.width <= 0 || g.height <= 0 || !(g.resolution_m > 0.0) || walls_.data.size() != cells) {
    throw LogicError("sim::World: the walls grid has an invalid geometry or data size");
  }
  for (const auto* layer : {&terrain_.height, &terrain_.roughness, &terrain_.holes}) {
    if (*layer && (!((*layer)->geometry == g) || (*layer)->data.size() != cells)) {
      throw LogicError("sim::World: a terrain layer's geometry differs from the walls'");
    }
  }
  if (!(terrain_.height_scale_m > 0.0)) throw LogicError("sim::World: height_scale_m must be > 0");
  std::stable_sort(events_.begin(), events_.end(),
                   [](const BlockEvent& a, const BlockEvent& b) { return a.at_s < b.at_s; });
}

bool World::isWall(Cell c) const {
  return geometry().contains(c) && walls_.at(c) == world::OccupancyGrid::kOccupied;
}

bool World::isOutside(Cell c) const {
  return !geometry().contains(c) || walls_.at(c) == world::OccupancyGrid::kUnknown;
}

bool World::isWallAt(double x_m, double y_m) const {
  const auto c = geometry().cellAt(x_m, y_m);
  return c && isWall(*c);
}

bool World::isOutsideAt(double x_m, double y_m) const {
  const auto c = geometry().cellAt(x_m, y_m);
  return !c || isOutside(*c);
}

bool World::isFloorAt(double x_m, double y_m) const {
  const auto c = geometry().cellAt(x_m, y_m);
  return c && isFloor(*c);
}

double World::groundHeightAt(double x_m, double y_m) const {
  const auto c = geometry().cellAt(x_m, y_m);
  if (!c || !terrain_.height) return 0.0;
  return terrain_.height->at(*c) * terrain_.height_scale_m;
}

double World::roughnessAt(double x_m, double y_m) const {
  const auto c = geometry().cellAt(x_m, y_m);
  if (!c || !terrain_.roughness) return 0.0;
  return terrain_.roughness->at(*c) / 255.0;
}

bool World::isHoleAt(double x_m, double y_m) const {
  const auto c = geometry().cellAt(x_m, y_m);
  return c && terrain_.holes && terrain_.holes->at(*c) < Terrain::kHoleBelow;
}

}  // namespace ctxsar::sim
