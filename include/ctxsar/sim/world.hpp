#pragma once
/// @file
/// The simulator's ground-truth world (DESIGN §3.2, docs/maps.md): walls from any nav2 map,
/// terrain layers, victims, communication stations, scripted events and the robot's start.
/// The robot never reads this: only the simulator does.

#include <cstdint>
#include <ctxsar/world/grid.hpp>
#include <ctxsar/world/nav2_map.hpp>
#include <filesystem>
#include <optional>
#include <vector>

namespace ctxsar::sim {

/// A pose in the world frame: metres, radians (counter-clockwise from +x).
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

/// A victim to be found. id is its 0-based position in the world file's `victims` list.
struct Victim {
  int id = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;        ///< height above the ground (elevated victims), >= 0
  double occlusion = 0.0;  ///< 0 fully visible .. 1 fully occluded
};

/// A radio station: the robot can communicate within range_m of (x_m, y_m).
struct CommStation {
  double x_m = 0.0;
  double y_m = 0.0;
  double range_m = 0.0;  ///< > 0
};

/// At at_s, an obstacle of width width_m falls along the segment (x0, y0)-(x1, y1).
struct BlockEvent {
  double at_s = 0.0;  ///< simulated time, >= 0
  double x0_m = 0.0, y0_m = 0.0, x1_m = 0.0, y1_m = 0.0;
  double width_m = 0.0;  ///< > 0
};

/// Raw 8-bit terrain layers on the walls' geometry; each may be absent.
struct Terrain {
  std::optional<world::GridLayer<std::uint8_t>> height;  ///< ground height = gray * height_scale_m
  double height_scale_m = 0.01;                          ///< metres per gray level, > 0
  std::optional<world::GridLayer<std::uint8_t>> roughness;  ///< 0 smooth .. 255 dense rubble
  std::optional<world::GridLayer<std::uint8_t>> holes;      ///< gray < kHoleBelow is a hole
  static constexpr std::uint8_t kHoleBelow = 128;
};

/// The ground truth of a simulated mission. Immutable once built; const member functions are
/// thread-safe. Cell lookups use the walls' geometry (world::GridGeometry).
class World {
 public:
  /// Loads world.yaml (format in docs/maps.md). Paths in it are relative to the file. `walls`
  /// is either a mapping of nav2 keys or the path of a nav2 map YAML. Throws ctxsar::InputError
  /// naming the file and line of every bad or unknown key, a missing file, a layer whose size
  /// differs from the walls, and victims / stations / start off the world (the start also in a
  /// wall); image errors name the image.
  static World load(const std::filesystem::path& yaml_file);

  /// Builds a world in memory (tests, generators). Terrain layers must share walls.geometry;
  /// throws ctxsar::LogicError otherwise. Events are sorted by time (stable).
  World(world::OccupancyGrid walls, Terrain terrain, std::vector<Victim> victims,
        std::vector<CommStation> comm_stations, std::vector<BlockEvent> events, Pose2 start,
        std::filesystem::path apriori = {}, std::filesystem::path source = {});

  const world::OccupancyGrid& walls() const { return walls_; }
  const world::GridGeometry& geometry() const { return walls_.geometry; }
  const Terrain& terrain() const { return terrain_; }
  const std::vector<Victim>& victims() const { return victims_; }
  const std::vector<CommStation>& commStations() const { return comm_stations_; }
  /// Sorted by at_s.
  const std::vector<BlockEvent>& events() const { return events_; }
  const Pose2& start() const { return start_; }
  /// The a priori map's YAML (absolute), or empty when the world names none.
  const std::filesystem::path& aprioriPath() const { return apriori_; }
  /// The world file it was loaded from (absolute), or empty.
  const std::filesystem::path& source() const { return source_; }

  /// An occupied walls cell (100).
  bool isWall(world::Cell c) const;
  /// An unknown walls cell (-1), or a cell off the grid.
  bool isOutside(world::Cell c) const;
  /// Inside the world and not a wall.
  bool isFloor(world::Cell c) const { return !isWall(c) && !isOutside(c); }
  /// Lookups at a world point (metres); points off the grid are outside, not walls.
  bool isWallAt(double x_m, double y_m) const;
  bool isOutsideAt(double x_m, double y_m) const;
  bool isFloorAt(double x_m, double y_m) const;
  /// Ground height in metres (0 without a height layer or off the grid).
  double groundHeightAt(double x_m, double y_m) const;
  /// Roughness in [0, 1] = gray / 255 (0 without a roughness layer or off the grid).
  double roughnessAt(double x_m, double y_m) const;
  /// A hole (false without a holes layer or off the grid).
  bool isHoleAt(double x_m, double y_m) const;

 private:
  world::OccupancyGrid walls_;
  Terrain terrain_;
  std::vector<Victim> victims_;
  std::vector<CommStation> comm_stations_;
  std::vector<BlockEvent> events_;
  Pose2 start_;
  std::filesystem::path apriori_;
  std::filesystem::path source_;
};

}  // namespace ctxsar::sim
