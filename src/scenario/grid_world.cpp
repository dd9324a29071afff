#include <cmath>
#include <cstdint>
#include <ctxsar/core/error.hpp>
#include <ctxsar/scenario/grid_world.hpp>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ctxsar::scenario {

namespace fs = std::filesystem;

namespace {

/// A binary 8-bit PGM, rows top first (as nav2 reads them).
void writePgm(const fs::path& file, int width, int height, const std::vector<std::uint8_t>& px) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << "P5\n" << width << " " << height << "\n255\n";
  out.write(reinterpret_cast<const char*>(px.data()), static_cast<std::streamsize>(px.size()));
  if (!out) throw InputError(file.string(), 0, "cannot write the grid world's image");
}

void writeText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::trunc);
  out << text;
  if (!out) throw InputError(file.string(), 0, "cannot write the grid world's file");
}

std::uint8_t zoneGray(char c) {
  switch (c) {
    case 'e':
      return 254;
    case 'm':
      return 127;
    case 'h':
      return 0;
    default:
      return 205;  // unknown
  }
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

void writeGridWorld(const GridSpec& grid, const sim::Pose2& start, const fs::path& dir) {
  const int rows = static_cast<int>(grid.rows.size());
  if (rows == 0 || grid.rows[0].empty()) throw LogicError("writeGridWorld: an empty grid");
  const int cols = static_cast<int>(grid.rows[0].size());
  auto layerOk = [&](const std::vector<std::string>& l) {
    if (l.size() != static_cast<std::size_t>(rows)) return false;
    for (const auto& r : l)
      if (r.size() != static_cast<std::size_t>(cols) ||
          r.find_first_not_of(kGridZoneChars) != std::string::npos)
        return false;
    return true;
  };
  for (const auto& r : grid.rows)
    if (r.size() != static_cast<std::size_t>(cols) ||
        r.find_first_not_of(kGridRowChars) != std::string::npos)
      throw LogicError("writeGridWorld: a ragged row or an unknown character");
  if (!layerOk(grid.mobility) || !layerOk(grid.victims))
    throw LogicError("writeGridWorld: an a priori layer does not match the rows");
  if (!(grid.cell_m >= 0.2 && grid.cell_m <= 5.0)) throw LogicError("writeGridWorld: cell_m");

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), 0, "cannot create the grid world's folder");

  // Walls and terrain: each cell is k x k pixels.
  const int k =
      std::max(1, static_cast<int>(std::ceil(grid.cell_m / kGridWallsResolutionM - 1e-9)));
  const double res = grid.cell_m / k;
  const int w = cols * k, h = rows * k;
  std::vector<std::uint8_t> walls(static_cast<std::size_t>(w) * h), rough(walls.size()),
      holes(walls.size());
  std::string victims, stations, comm_points;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      const char c = grid.rows[j][i];
      const std::uint8_t wall = c == '#' ? 0 : 254;
      const std::uint8_t r = c == 'r' ? 128 : (c == 'R' ? 255 : 0);
      const std::uint8_t hole = c == 'H' ? 0 : 254;
      for (int py = j * k; py < (j + 1) * k; ++py)
        for (int px = i * k; px < (i + 1) * k; ++px) {
          const std::size_t idx = static_cast<std::size_t>(py) * w + px;
          walls[idx] = wall;
          rough[idx] = r;
          holes[idx] = hole;
        }
      const double cx = (i + 0.5) * grid.cell_m, cy = (rows - 1 - j + 0.5) * grid.cell_m;
      if (c == 'V' || c == 'E')
        victims += "  - {pos: [" + num(cx) + ", " + num(cy) +
                   "], z: " + num(c == 'E' ? kElevatedVictimZ_m : 0.0) + ", occlusion: 0.0}\n";
      if (c == 'C') {
        stations += "  - {pos: [" + num(cx) + ", " + num(cy) +
                    "], range_m: " + num(grid.comm_range_m) + "}\n";
        comm_points +=
            std::string(comm_points.empty() ? "" : ", ") + "[" + num(cx) + ", " + num(cy) + "]";
      }
    }
  }
  writePgm(dir / "walls.pgm", w, h, walls);
  writePgm(dir / "roughness.pgm", w, h, rough);
  writePgm(dir / "holes.pgm", w, h, holes);

  // The a priori map: one pixel per cell; the robot knows the zones, not the walls.
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(cols) * rows, 205), mob(occ.size()),
      vic(occ.size());
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      mob[static_cast<std::size_t>(j) * cols + i] = zoneGray(grid.mobility[j][i]);
      vic[static_cast<std::size_t>(j) * cols + i] = zoneGray(grid.victims[j][i]);
    }
  writePgm(dir / "apriori.pgm", cols, rows, occ);
  writePgm(dir / "mobility.pgm", cols, rows, mob);
  writePgm(dir / "victims.pgm", cols, rows, vic);

  const std::string nav2 = "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";
  writeText(dir / "apriori.yaml",
            "# Written by ctxsar scenario from an inline grid.\n"
            "image: apriori.pgm\nresolution: " +
                num(grid.cell_m) + "\norigin: [0.0, 0.0, 0.0]\n" + nav2 +
                "mobility: mobility.pgm\nvictims: victims.pgm\n"
                "comm_points: [" +
                comm_points + "]\n");
  std::string world = "# Written by ctxsar scenario from an inline grid.\napriori: apriori.yaml\n";
  world += "walls:\n  image: walls.pgm\n  resolution: " + num(res) +
           "\n  origin: [0.0, 0.0, 0.0]\n  negate: 0\n  occupied_thresh: 0.65\n"
           "  free_thresh: 0.196\n  mode: trinary\n";
  world += "terrain:\n  roughness: roughness.pgm\n  holes: holes.pgm\n";
  world += victims.empty() ? "victims: []\n" : "victims:\n" + victims;
  world += stations.empty() ? "comm_stations: []\n" : "comm_stations:\n" + stations;
  world += "start: [" + num(start.x_m) + ", " + num(start.y_m) + ", " + num(start.yaw_rad) + "]\n";
  writeText(dir / "world.yaml", world);
}

}  // namespace ctxsar::scenario
