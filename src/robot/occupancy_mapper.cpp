#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/occupancy_mapper.hpp>
#include <string>

namespace ctxsar::robot {
namespace {

// Log-odds are stored as int16 in thousandths: 0.001 of quantisation is far below the
// constants' own precision and halves the memory of a float grid (250 m x 250 m at 0.1 m:
// 12.5 MB instead of 25 MB).
constexpr double kScale = 1000.0;

std::int16_t toFixed(double log_odds) {
  return static_cast<std::int16_t>(std::lround(log_odds * kScale));
}

void require(bool ok, const char* field, double value, const char* expected) {
  if (!ok) {
    throw LogicError("OccupancyMapperOptions." + std::string(field) + " = " +
                     std::to_string(value) + ": expected " + expected);
  }
}

constexpr std::uint8_t kMarkMiss = 1;
constexpr std::uint8_t kMarkHit = 2;

}  // namespace

OccupancyMapper::OccupancyMapper(OccupancyMapperOptions options) : options_(options) {
  const auto& o = options_;
  require(std::isfinite(o.resolution_m) && o.resolution_m > 0.0, "resolution_m", o.resolution_m,
          "a finite value > 0");
  require(std::isfinite(o.size_x_m) && o.size_x_m > 0.0 && o.size_x_m / o.resolution_m <= 100000.0,
          "size_x_m", o.size_x_m, "> 0 and at most 100000 cells");
  require(std::isfinite(o.size_y_m) && o.size_y_m > 0.0 && o.size_y_m / o.resolution_m <= 100000.0,
          "size_y_m", o.size_y_m, "> 0 and at most 100000 cells");
  require(std::isfinite(o.origin_x_m), "origin_x_m", o.origin_x_m, "a finite value");
  require(std::isfinite(o.origin_y_m), "origin_y_m", o.origin_y_m, "a finite value");
  require(std::isfinite(o.log_odds_hit) && o.log_odds_hit > 0.0 && o.log_odds_hit < 10.0,
          "log_odds_hit", o.log_odds_hit, "in (0, 10)");
  require(std::isfinite(o.log_odds_miss) && o.log_odds_miss < 0.0 && o.log_odds_miss > -10.0,
          "log_odds_miss", o.log_odds_miss, "in (-10, 0)");
  require(std::isfinite(o.log_odds_min) && o.log_odds_min < 0.0 && o.log_odds_min >= -30.0,
          "log_odds_min", o.log_odds_min, "in [-30, 0)");
  require(std::isfinite(o.log_odds_max) && o.log_odds_max > 0.0 && o.log_odds_max <= 30.0,
          "log_odds_max", o.log_odds_max, "in (0, 30]");
  require(std::isfinite(o.occupied_above_log_odds) && o.occupied_above_log_odds >= 0.0 &&
              o.occupied_above_log_odds < o.log_odds_max,
          "occupied_above_log_odds", o.occupied_above_log_odds, "in [0, log_odds_max)");
  require(std::isfinite(o.free_below_log_odds) && o.free_below_log_odds <= 0.0 &&
              o.free_below_log_odds > o.log_odds_min,
          "free_below_log_odds", o.free_below_log_odds, "in (log_odds_min, 0]");
  require(std::isfinite(o.no_return_clear_range_m) && o.no_return_clear_range_m >= 0.0,
          "no_return_clear_range_m", o.no_return_clear_range_m, "a finite value >= 0");

  const double cells =
      std::ceil(o.size_x_m / o.resolution_m) * std::ceil(o.size_y_m / o.resolution_m);
  require(cells <= 4e8, "size_x_m * size_y_m / resolution_m^2", cells,
          "at most 400 000 000 cells (about 1.6 GB of layers)");

  hit_ = toFixed(o.log_odds_hit);
  miss_ = toFixed(o.log_odds_miss);
  min_ = toFixed(o.log_odds_min);
  max_ = toFixed(o.log_odds_max);
  occupied_above_ = toFixed(o.occupied_above_log_odds);
  free_below_ = toFixed(o.free_below_log_odds);

  auto& g = grid_.geometry;
  g.resolution_m = o.resolution_m;
  // 1e-9 keeps an exact multiple (250 / 0.1) from rounding up to one extra cell.
  g.width = static_cast<int>(std::ceil(o.size_x_m / o.resolution_m - 1e-9));
  g.height = static_cast<int>(std::ceil(o.size_y_m / o.resolution_m - 1e-9));
  g.origin_x_m = o.origin_x_m;
  g.origin_y_m = o.origin_y_m;
  const std::size_t n = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  grid_.data.assign(n, world::OccupancyGrid::kUnknown);
  log_odds_.assign(n, 0);
  scan_mark_.assign(n, 0);
  changed_flag_.assign(n, false);
  explored_.assign(n, 0);
}

double OccupancyMapper::logOdds(world::Cell c) const {
  return log_odds_[grid_.geometry.index(c)] / kScale;
}

double OccupancyMapper::knownAreaM2() const {
  const double r = grid_.geometry.resolution_m;
  return static_cast<double>(known_cells_) * r * r;
}

double OccupancyMapper::exploredAreaM2() const {
  const double r = grid_.geometry.resolution_m;
  return static_cast<double>(explored_cells_) * r * r;
}

void OccupancyMapper::clearAround(double x_m, double y_m, double radius_m) {
  const auto& g = grid_.geometry;
  const double res = g.resolution_m;
  const int ix0 = std::max(0, static_cast<int>(std::floor((x_m - radius_m - g.origin_x_m) / res)));
  const int ix1 =
      std::min(g.width - 1, static_cast<int>(std::floor((x_m + radius_m - g.origin_x_m) / res)));
  const int iy0 = std::max(0, static_cast<int>(std::floor((y_m - radius_m - g.origin_y_m) / res)));
  const int iy1 =
      std::min(g.height - 1, static_cast<int>(std::floor((y_m + radius_m - g.origin_y_m) / res)));
  for (int iy = iy0; iy <= iy1; ++iy)
    for (int ix = ix0; ix <= ix1; ++ix) {
      const double cx = g.origin_x_m + (ix + 0.5) * res, cy = g.origin_y_m + (iy + 0.5) * res;
      if (std::hypot(cx - x_m, cy - y_m) > radius_m) continue;
      const std::size_t k = static_cast<std::size_t>(iy) * g.width + ix;
      if (grid_.data[k] == world::OccupancyGrid::kOccupied)
        update(k, static_cast<std::int16_t>(-log_odds_[k]));
    }
}

void OccupancyMapper::update(std::size_t index, std::int16_t delta) {
  const int next = std::clamp<int>(log_odds_[index] + delta, min_, max_);
  log_odds_[index] = static_cast<std::int16_t>(next);
  const std::int8_t value = next > occupied_above_ ? world::OccupancyGrid::kOccupied
                            : next < free_below_   ? world::OccupancyGrid::kFree
                                                   : world::OccupancyGrid::kUnknown;
  std::int8_t& published = grid_.data[index];
  if (value == published) return;
  const int w = grid_.geometry.width;
  const world::Cell c{static_cast<int>(index % w), static_cast<int>(index / w)};
  if (published == world::OccupancyGrid::kUnknown) ++known_cells_;
  if (value == world::OccupancyGrid::kUnknown) --known_cells_;
  if (value != world::OccupancyGrid::kUnknown && !explored_[index]) {
    explored_[index] = 1;
    ++explored_cells_;
    explored_box_.add(c.ix, c.iy);
  }
  published = value;
  if (!changed_flag_[index]) {
    changed_flag_[index] = true;
    changes_.add(c.ix, c.iy);
    changes_.cells.push_back(c);
  }
}

bool OccupancyMapper::integrate(const LaserScan& scan, const Pose2D& robot_pose) {
  if (!params_.map_enabled) return false;
  if (!scan.valid()) {
    throw InputError("", 0,
                     "laser scan: expected finite angles and 0 <= range_min_m < range_max_m, got "
                     "range_min_m = " +
                         std::to_string(scan.range_min_m) +
                         ", range_max_m = " + std::to_string(scan.range_max_m));
  }
  if (!(std::abs(robot_pose.x_m) < 1e6) || !(std::abs(robot_pose.y_m) < 1e6) ||
      !std::isfinite(robot_pose.yaw_rad)) {
    throw InputError("", 0,
                     "occupancy mapper: expected a finite robot pose within 1e6 m of the origin");
  }
  const auto& g = grid_.geometry;
  const Pose2D sensor = compose(robot_pose, scan.sensor_in_robot);
  const double inv_res = 1.0 / g.resolution_m;
  // Cell coordinates as doubles first: a pose far off the grid must not overflow int.
  auto cellOf = [&](double x, double y, long& ix, long& iy) {
    ix = static_cast<long>(std::floor((x - g.origin_x_m) * inv_res));
    iy = static_cast<long>(std::floor((y - g.origin_y_m) * inv_res));
  };
  const double clear_range = std::min(scan.range_max_m, options_.no_return_clear_range_m);

  auto mark = [&](long ix, long iy, std::uint8_t bit) {
    if (ix < 0 || iy < 0 || ix >= g.width || iy >= g.height) return;
    const std::size_t index = static_cast<std::size_t>(iy) * g.width + static_cast<std::size_t>(ix);
    if (scan_mark_[index] == 0) scan_touched_.push_back(static_cast<std::uint32_t>(index));
    scan_mark_[index] |= bit;
  };

  // The grid's rectangle in the world frame, for clipping each beam (Liang-Barsky) so that the
  // walk is bounded by the grid whatever the range or the sensor's position.
  const double gx0 = g.origin_x_m, gy0 = g.origin_y_m;
  const double gx1 = gx0 + g.width * g.resolution_m, gy1 = gy0 + g.height * g.resolution_m;
  auto clampCell = [&](long& ix, long& iy) {
    ix = std::clamp<long>(ix, 0, g.width - 1);
    iy = std::clamp<long>(iy, 0, g.height - 1);
  };
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float r = scan.ranges_m[i];
    if (std::isfinite(r) && r < scan.range_min_m) continue;
    const bool hit = scan.isHit(i);
    const double length = hit ? static_cast<double>(r) : clear_range;
    if (length <= 0.0) continue;
    const double a = sensor.yaw_rad + scan.angleOf(i);
    const double ddx = length * std::cos(a), ddy = length * std::sin(a);
    double t0 = 0.0, t1 = 1.0;
    auto clip = [&](double p, double q) {  // the part of the segment where p * t <= q
      if (p == 0.0) return q >= 0.0;
      const double t = q / p;
      if (p < 0.0) {
        t0 = std::max(t0, t);
      } else {
        t1 = std::min(t1, t);
      }
      return t0 <= t1;
    };
    if (!clip(-ddx, sensor.x_m - gx0) || !clip(ddx, gx1 - sensor.x_m) ||
        !clip(-ddy, sensor.y_m - gy0) || !clip(ddy, gy1 - sensor.y_m)) {
      continue;  // the beam misses the grid
    }
    const bool ends_inside = t1 >= 1.0;
    long x, y, ex, ey;
    cellOf(sensor.x_m + t0 * ddx, sensor.y_m + t0 * ddy, x, y);
    cellOf(sensor.x_m + t1 * ddx, sensor.y_m + t1 * ddy, ex, ey);
    clampCell(x, y);
    clampCell(ex, ey);
    // Bresenham from the first cell to the end cell; the end cell is a hit or, without a
    // return (or beyond the border), the last free cell.
    // Both ends are on the grid (clamped), and the walk stays in their bounding box: only the
    // cell index is stepped (a cell's index is unique), with no bounds test and no call.
    const long dx = std::labs(ex - x), dy = -std::labs(ey - y);
    const std::ptrdiff_t step_x = x < ex ? 1 : -1;
    const std::ptrdiff_t step_y = (y < ey ? 1 : -1) * static_cast<std::ptrdiff_t>(g.width);
    std::ptrdiff_t index = static_cast<std::ptrdiff_t>(y) * g.width + x;
    const std::ptrdiff_t end_index = static_cast<std::ptrdiff_t>(ey) * g.width + ex;
    std::uint8_t* const marks = scan_mark_.data();
    long err = dx + dy;
    while (index != end_index) {
      if (marks[index] == 0) scan_touched_.push_back(static_cast<std::uint32_t>(index));
      marks[index] |= kMarkMiss;
      const long e2 = 2 * err;
      if (e2 >= dy) {
        err += dy;
        index += step_x;
      }
      if (e2 <= dx) {
        err += dx;
        index += step_y;
      }
    }
    mark(ex, ey, hit && ends_inside ? kMarkHit : kMarkMiss);
  }

  for (const std::uint32_t index : scan_touched_) {
    update(index, (scan_mark_[index] & kMarkHit) ? hit_ : miss_);
    scan_mark_[index] = 0;
  }
  scan_touched_.clear();
  return true;
}

MapChanges OccupancyMapper::takeChanges() {
  for (const world::Cell& c : changes_.cells) changed_flag_[grid_.geometry.index(c)] = false;
  MapChanges out = std::move(changes_);
  changes_ = MapChanges{};
  return out;
}

void OccupancyMapper::clear() {
  std::fill(log_odds_.begin(), log_odds_.end(), 0);
  std::fill(grid_.data.begin(), grid_.data.end(), world::OccupancyGrid::kUnknown);
  std::fill(changed_flag_.begin(), changed_flag_.end(), false);
  changes_ = MapChanges{};
  known_cells_ = 0;
  std::fill(explored_.begin(), explored_.end(), 0);
  explored_cells_ = 0;
  explored_box_ = {};
}

}  // namespace ctxsar::robot
