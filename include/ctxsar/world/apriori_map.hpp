#pragma once
/// @file
/// The a priori map: what the robot knows before the mission (DESIGN §3.1). An occupancy grid
/// in nav2's format plus two context layers of the same geometry (mobility and victim-detection
/// difficulty) and the communication points.

#include <ctxsar/world/nav2_map.hpp>
#include <filesystem>
#include <string_view>
#include <vector>

namespace ctxsar::world {

/// A priori mobility level of a place (gray 254, 127, 0; 205 unknown).
enum class Mobility { Easy, Medium, Hard, Unknown };
/// A priori victim-detection difficulty of a place (gray 254, 127, 0; 205 unknown).
enum class VictimDifficulty { Easy, Medium, Hard, Unknown };

/// The rule-language atom of a level: easyMobility, mediumMobility, hardMobility, unknown.
std::string_view toAtom(Mobility m);
/// easyIdVictims, mediumIdVictims, hardIdVictims, unknown.
std::string_view toAtom(VictimDifficulty v);

struct CommPoint {
  double x_m = 0.0;
  double y_m = 0.0;
};

/// Immutable once loaded; const member functions are thread-safe.
class AprioriMap {
 public:
  /// Loads apriori.yaml: nav2 keys for the occupancy image plus `mobility`, `victims` (PGM
  /// paths relative to the YAML, same size as the image, gray values 254/127/0/205 only) and
  /// `comm_points` ([[x, y], ...]). A missing layer key means the whole layer is unknown.
  /// Throws ctxsar::InputError naming the file, the line or pixel and what was expected.
  static AprioriMap load(const std::filesystem::path& yaml_file);

  /// Builds a map from layers already in memory (tests, generators). Layers must share the
  /// occupancy grid's geometry; throws ctxsar::LogicError otherwise.
  AprioriMap(OccupancyGrid occupancy, GridLayer<Mobility> mobility,
             GridLayer<VictimDifficulty> victims, std::vector<CommPoint> comm_points,
             std::filesystem::path source = {});

  /// Level at a world point in metres; Unknown on unknown cells and off the map.
  Mobility mobilityAt(double x_m, double y_m) const;
  VictimDifficulty victimsAt(double x_m, double y_m) const;

  const OccupancyGrid& occupancy() const { return occupancy_; }
  const GridLayer<Mobility>& mobility() const { return mobility_; }
  const GridLayer<VictimDifficulty>& victims() const { return victims_; }
  const std::vector<CommPoint>& commPoints() const { return comm_points_; }
  const GridGeometry& geometry() const { return occupancy_.geometry; }
  /// The YAML file it was loaded from (absolute), or empty.
  const std::filesystem::path& source() const { return source_; }

 private:
  OccupancyGrid occupancy_;
  GridLayer<Mobility> mobility_;
  GridLayer<VictimDifficulty> victims_;
  std::vector<CommPoint> comm_points_;
  std::filesystem::path source_;
};

}  // namespace ctxsar::world
