#pragma once
/// @file
/// map.png of a mission: the robot's explored map over the a priori zones, with the trajectory,
/// the frontiers, the victims and the stalls (docs/mission.md). Drawn with cairo.

#include <ctxsar/world/apriori_map.hpp>
#include <ctxsar/world/nav2_map.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace ctxsar::mission {

/// A point in the world frame (m).
struct MapPoint {
  double x_m = 0.0;
  double y_m = 0.0;
};

/// What the picture shows. Every position is in the world frame (m). Pointers are borrowed for
/// the call only.
struct MapPicture {
  const world::OccupancyGrid* robot_map = nullptr;   ///< required: the robot's occupancy grid
  const world::AprioriMap* apriori = nullptr;        ///< optional: zones and comm points
  const world::OccupancyGrid* true_walls = nullptr;  ///< optional: faint ground-truth walls
  std::vector<MapPoint> trajectory;                  ///< the robot's estimated path, in time order
  std::vector<MapPoint> true_trajectory;             ///< optional: the true path
  std::vector<MapPoint> frontier_goals;              ///< frontiers at the end (their goal points)
  std::vector<MapPoint> victims_found;               ///< true victims photographed
  std::vector<MapPoint> victims_missed;              ///< true victims not photographed
  std::vector<MapPoint> detections;                  ///< the robot's confirmed detections
  std::vector<MapPoint> stalls;                      ///< where stalls began
  MapPoint end;                                      ///< where the mission ended
  bool ended_fatally = false;                        ///< the end is drawn as a cross
  std::string title;      ///< top line, e.g. "context.pl seed 1: 2412 m2"
  int max_pixels = 1600;  ///< the longer side of the map area (pixels, >= 16)
  /// Radius of the dashed circle drawn around each of apriori->commPoints() (m); 0 draws the
  /// points only (the a priori map does not carry the stations' range).
  double comm_range_m = 0.0;
};

/// Where things land in the picture. The image is a title strip on top, the map area below it
/// on the left (the robot map's extent, its longer side max_pixels) and a legend panel on the
/// right; nothing is drawn over the map but the map's own marks.
struct MapPictureLayout {
  int width_px = 0;  ///< the whole image
  int height_px = 0;
  int map_left_px = 0;  ///< the map area's top-left corner in the image
  int map_top_px = 0;
  int map_width_px = 0;  ///< the map area's size
  int map_height_px = 0;
  double px_per_m = 0.0;    ///< scale of the map area
  double origin_x_m = 0.0;  ///< world point at the map area's lower-left corner
  double origin_y_m = 0.0;

  /// Image column (pixels, continuous, 0 at the left edge) of world x (m).
  double column(double x_m) const { return map_left_px + (x_m - origin_x_m) * px_per_m; }
  /// Image row (pixels, continuous, 0 at the top edge) of world y (m): y grows up the map.
  double row(double y_m) const {
    return map_top_px + map_height_px - (y_m - origin_y_m) * px_per_m;
  }
};

/// The layout writeMapPicture uses for `picture` (depends on robot_map's geometry, max_pixels and
/// whether apriori / true_walls are given). Throws ctxsar::LogicError when robot_map is null or
/// empty, or max_pixels < 16. Thread-safe.
MapPictureLayout mapPictureLayout(const MapPicture& picture);

/// Writes `picture` as a PNG file (RGB, 8 bits per channel). Colours: unknown light grey, free
/// white (tinted green / yellow / red by the a priori mobility Easy / Medium / Hard, hatched
/// purple where victims are Medium / Hard to identify), occupied black, ground-truth walls
/// faint blue-grey; estimated path blue, true path thin grey, frontier goals magenta dots,
/// victims photographed green discs, victims missed red rings, detections orange crosses, stalls
/// orange triangles, comm points blue squares, the end a black ring (a black X when fatal); a
/// legend and a scale bar in metres in the right panel. A robot map coarser than the image is
/// drawn one cell per block of pixels; a finer one keeps every occupied cell visible (the most
/// occupied cell of each pixel wins). Thread-safe (no shared state). Throws ctxsar::LogicError
/// when robot_map is null (or mapPictureLayout throws), and ctxsar::InputError(png, 0, ...) when
/// the file cannot be written.
void writeMapPicture(const MapPicture& picture, const std::filesystem::path& png);

}  // namespace ctxsar::mission
