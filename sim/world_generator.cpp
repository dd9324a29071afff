#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctxsar/core/error.hpp>
#include <ctxsar/sim/world_generator.hpp>
#include <fstream>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace ctxsar::sim {
namespace {

namespace fs = std::filesystem;
using world::Cell;
using world::GridGeometry;
using world::GridLayer;
using world::Mobility;
using world::VictimDifficulty;

// Distributions written out by hand: std::uniform_*_distribution is implementation-defined, and
// the committed world must be reproducible from its seed with any standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double u01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * u01(); }
  int integer(int a, int b) {  // inclusive
    return a + static_cast<int>(engine_() % static_cast<std::uint64_t>(b - a + 1));
  }
  bool chance(double p) { return u01() < p; }

 private:
  std::mt19937_64 engine_;
};

/// Rounds to centimetres so that the in-memory world equals what world.yaml says.
double cm(double v) { return std::round(v * 100.0) / 100.0; }

enum class Zone { Hall, Rooms, Rubble, SmallRamp, BigRamp, Stairs };

struct Rect {
  double x0, y0, x1, y1;
};

struct Door {
  double x0, y0, x1, y1;  // the opening in a wall, as a box in metres
  bool horizontal;        // the wall runs along x
};

/// The fine layers while they are being drawn; one byte per cell, row-major from the lower left.
class Canvas {
 public:
  Canvas(int n, double res)
      : n_(n), res_(res), wall(cells()), height(cells()), rough(cells()), hole(cells()) {}
  std::size_t cells() const { return static_cast<std::size_t>(n_) * n_; }
  int n() const { return n_; }
  double res() const { return res_; }
  std::size_t idx(int ix, int iy) const { return static_cast<std::size_t>(iy) * n_ + ix; }
  double centre(int i) const { return (i + 0.5) * res_; }

  /// Calls f(index) for every cell whose centre lies in [x0, x1) x [y0, y1).
  template <typename F>
  void forRect(const Rect& r, F&& f) const {
    const int ix0 = std::max(0, static_cast<int>(std::ceil(r.x0 / res_ - 0.5)));
    const int iy0 = std::max(0, static_cast<int>(std::ceil(r.y0 / res_ - 0.5)));
    const int ix1 = std::min(n_, static_cast<int>(std::ceil(r.x1 / res_ - 0.5)));
    const int iy1 = std::min(n_, static_cast<int>(std::ceil(r.y1 / res_ - 0.5)));
    for (int iy = iy0; iy < iy1; ++iy)
      for (int ix = ix0; ix < ix1; ++ix) f(idx(ix, iy), ix, iy);
  }
  template <typename F>
  void forDisc(double cx, double cy, double r, F&& f) const {
    forRect({cx - r, cy - r, cx + r, cy + r}, [&](std::size_t i, int ix, int iy) {
      const double dx = centre(ix) - cx, dy = centre(iy) - cy;
      if (dx * dx + dy * dy <= r * r) f(i, ix, iy);
    });
  }
  void setWall(const Rect& r, std::uint8_t v = 1) {
    forRect(r, [&](std::size_t i, int, int) { wall[i] = v; });
  }

 private:
  int n_;
  double res_;

 public:
  std::vector<std::uint8_t> wall, height, rough, hole;
};

/// A horizontal or vertical wall strip of thickness t from a to b along one axis at c, with
/// doors cut into it. Returns the doors.
std::vector<Door> wallWithDoors(Canvas& cv, Rng& rng, bool horizontal, double c, double a, double b,
                                double t, int doors, double min_w, double max_w) {
  if (horizontal)
    cv.setWall({a, c, b, c + t});
  else
    cv.setWall({c, a, c + t, b});
  std::vector<Door> out;
  const double margin = 1.2;
  for (int k = 0; k < doors; ++k) {
    // Split the wall into `doors` equal stretches so that doors do not overlap; a stretch too
    // short for the door and its margins gets a narrower margin (and door), never no door.
    const double sa = a + (b - a) * k / doors, sb = a + (b - a) * (k + 1) / doors;
    const double w = std::min(rng.uniform(min_w, max_w), sb - sa);
    const double m = std::min(margin, (sb - sa - w) / 2);
    const double d0 = rng.uniform(sa + m, sb - m - w);
    Door d = horizontal ? Door{d0, c, d0 + w, c + t, true} : Door{c, d0, c + t, d0 + w, false};
    cv.setWall({d.x0, d.y0, d.x1, d.y1}, 0);
    out.push_back(d);
  }
  return out;
}

void roughBlob(Canvas& cv, double cx, double cy, double r, int lo, int hi, Rng& rng) {
  const int v = rng.integer(lo, hi);
  cv.forDisc(cx, cy, r, [&](std::size_t i, int, int) {
    cv.rough[i] = static_cast<std::uint8_t>(std::max<int>(cv.rough[i], v));
  });
}

void holeDisc(Canvas& cv, double cx, double cy, double r) {
  cv.forDisc(cx, cy, r, [&](std::size_t i, int, int) {
    if (!cv.wall[i]) cv.hole[i] = 1;
  });
}

/// A raised walkway along x or y inside `in`: up (ramp or stairs), a flat top, down; walls along
/// both sides so that it is entered only at its ends.
void walkway(Canvas& cv, Rng& rng, const Rect& in, Zone kind, double t) {
  const bool along_x = rng.chance(0.5);
  const double res = cv.res();
  // Gray levels per cell of the rise: small ramp 3 cm / 0.2 m (slope 0.15), big ramp
  // 8 cm / 0.2 m (slope 0.4); stairs rise 15 cm every 2 cells.
  const int rise_cells = 10;
  const int top_gray = kind == Zone::SmallRamp ? 30 : kind == Zone::BigRamp ? 80 : 75;
  const double rise_m = rise_cells * res;
  const double width = rng.uniform(3.0, 4.0);
  const double top_len = std::min(rng.uniform(6.0, 10.0),
                                  (along_x ? in.x1 - in.x0 : in.y1 - in.y0) - 2 * rise_m - 6.5);
  const double len = 2 * rise_m + top_len;
  const double span_along = along_x ? in.x1 - in.x0 : in.y1 - in.y0;
  const double span_across = along_x ? in.y1 - in.y0 : in.x1 - in.x0;
  const double a0 = (along_x ? in.x0 : in.y0) + rng.uniform(3.0, span_along - len - 3.0);
  const double c0 = (along_x ? in.y0 : in.x0) + rng.uniform(3.0, span_across - width - 3.0);
  const int n_along = static_cast<int>(std::lround(len / res));
  for (int k = 0; k < n_along; ++k) {
    int g = top_gray;
    const int from_end = std::min(k, n_along - 1 - k);
    if (from_end < rise_cells) {
      if (kind == Zone::Stairs)
        g = 15 * (from_end / 2 + 1);
      else
        g = top_gray * (from_end + 1) / rise_cells;
    }
    const double s = a0 + (k + 0.5) * res;
    const Rect strip = along_x ? Rect{s - res / 2, c0, s + res / 2, c0 + width}
                               : Rect{c0, s - res / 2, c0 + width, s + res / 2};
    cv.forRect(strip, [&](std::size_t i, int, int) {
      cv.height[i] = static_cast<std::uint8_t>(std::min(g, top_gray));
    });
  }
  const double a1 = a0 + n_along * res;
  if (along_x) {
    cv.setWall({a0, c0 - t, a1, c0});
    cv.setWall({a0, c0 + width, a1, c0 + width + t});
  } else {
    cv.setWall({c0 - t, a0, c0, a1});
    cv.setWall({c0 + width, a0, c0 + width + t, a1});
  }
}

std::uint8_t mobilityGray(Mobility m) {
  switch (m) {
    case Mobility::Easy:
      return 254;
    case Mobility::Medium:
      return 127;
    case Mobility::Hard:
      return 0;
    default:
      return 205;
  }
}
std::uint8_t victimsGray(VictimDifficulty v) {
  switch (v) {
    case VictimDifficulty::Easy:
      return 254;
    case VictimDifficulty::Medium:
      return 127;
    case VictimDifficulty::Hard:
      return 0;
    default:
      return 205;
  }
}

/// Sets a known level to one of the two other levels.
template <typename Level>
Level flip(Level l, Rng& rng) {
  const int v = static_cast<int>(l);
  return static_cast<Level>((v + rng.integer(1, 2)) % 3);
}

std::vector<std::uint8_t> floodReachable(const World& w) {
  const GridGeometry& g = w.geometry();
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(g.width) * g.height, 0);
  const auto start = g.cellAt(w.start().x_m, w.start().y_m);
  const auto& holes = w.terrain().holes;
  auto open = [&](Cell c) {
    return w.isFloor(c) && !(holes && holes->at(c) < Terrain::kHoleBelow);
  };
  if (!start || !open(*start)) return seen;
  std::vector<Cell> stack{*start};
  seen[g.index(*start)] = 1;
  while (!stack.empty()) {
    const Cell c = stack.back();
    stack.pop_back();
    const Cell next[4] = {{c.ix + 1, c.iy}, {c.ix - 1, c.iy}, {c.ix, c.iy + 1}, {c.ix, c.iy - 1}};
    for (const Cell& m : next) {
      if (!g.contains(m) || seen[g.index(m)] || !open(m)) continue;
      seen[g.index(m)] = 1;
      stack.push_back(m);
    }
  }
  return seen;
}

void writeFile(const fs::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw RuntimeError("cannot write '" + file.string() + "'");
}

/// A binary PGM (P5, maxval 255) with the top image row first: cell row height - 1.
template <typename T, typename F>
void writePgm(const fs::path& file, const GridLayer<T>& layer, F&& gray) {
  const int w = layer.geometry.width, h = layer.geometry.height;
  std::string bytes = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  bytes.reserve(bytes.size() + static_cast<std::size_t>(w) * h);
  for (int iy = h - 1; iy >= 0; --iy)
    for (int ix = 0; ix < w; ++ix) bytes.push_back(static_cast<char>(gray(layer.at({ix, iy}))));
  writeFile(file, bytes);
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}
/// The shortest of %.15g / %.17g that reads back as the same double.
std::string numFull(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string out = buf;
  if (out.find_first_of(".eE") == std::string::npos) out += ".0";
  return out;
}

std::string nav2Keys(const std::string& indent, const std::string& image, const GridGeometry& g) {
  return indent + "image: " + image + "\n" + indent + "resolution: " + numFull(g.resolution_m) +
         "\n" + indent + "origin: [" + numFull(g.origin_x_m) + ", " + numFull(g.origin_y_m) +
         ", 0.0]\n" + indent + "negate: 0\n" + indent + "occupied_thresh: 0.65\n" + indent +
         "free_thresh: 0.196\n" + indent + "mode: trinary\n";
}

}  // namespace

WorldGenerator::WorldGenerator(WorldGeneratorOptions options) : options_(std::move(options)) {
  const auto& o = options_;
  auto bad = [](const std::string& what) { throw LogicError("WorldGeneratorOptions: " + what); };
  if (!(o.resolution_m > 0.0) || !(o.size_m > 0.0) || !(o.block_m > 0.0) ||
      !(o.corridor_width_m > 0.0) || !(o.wall_thickness_m > 0.0) || !(o.height_scale_m > 0.0))
    bad("sizes, resolution and height_scale_m must be > 0");
  if (o.size_m / o.resolution_m > 20000.0) bad("size_m / resolution_m must be <= 20000 cells");
  if (o.block_m < 20.0) bad("block_m must be >= 20 m (a block holds a walkway and rooms)");
  if (o.size_m < o.block_m) bad("size_m must hold at least one block_m");
  if (o.corridor_width_m > o.block_m / 4) bad("corridor_width_m must be <= block_m / 4");
  if (o.min_victims < 1 || o.max_victims > 1000 || o.min_victims > o.max_victims)
    bad("victim counts must satisfy 1 <= min_victims <= max_victims <= 1000");
  if (!(o.apriori_flip_fraction >= 0.0 && o.apriori_flip_fraction <= 1.0))
    bad("apriori_flip_fraction must be in [0, 1]");
  if (!(o.apriori_resolution_m > 0.0) || !(o.apriori_block_m >= o.apriori_resolution_m))
    bad("apriori_block_m must be >= apriori_resolution_m > 0");
  const double per = o.apriori_block_m / o.apriori_resolution_m;
  if (std::abs(per - std::round(per)) > 1e-9)
    bad("apriori_block_m must be a whole number of apriori_resolution_m cells");
  if (o.size_m / o.apriori_resolution_m > 20000.0) bad("too many a priori cells");
}

GeneratedWorld WorldGenerator::generate() const {
  const auto& o = options_;
  Rng rng(o.seed);
  const int n = static_cast<int>(std::lround(o.size_m / o.resolution_m));
  const double size = n * o.resolution_m;
  const double t = o.wall_thickness_m;
  const double half = o.corridor_width_m / 2;
  Canvas cv(n, o.resolution_m);

  // Outer wall.
  cv.setWall({0, 0, size, t});
  cv.setWall({0, size - t, size, size});
  cv.setWall({0, 0, t, size});
  cv.setWall({size - t, 0, size, size});

  // Blocks between corridor centre lines; some neighbours are merged (no corridor between them).
  const int nb = std::max(1, static_cast<int>(size / o.block_m));
  const double bm = size / nb;
  // Corridor centre lines, jittered so that blocks differ in size: line k lies near k * bm.
  std::vector<double> lx(nb + 1), ly(nb + 1);
  for (int k = 0; k <= nb; ++k) {
    const double jitter = (k == 0 || k == nb) ? 0.0 : bm * 0.12;
    lx[k] = cm(k * bm + rng.uniform(-jitter, jitter));
    ly[k] = cm(k * bm + rng.uniform(-jitter, jitter));
  }
  auto bid = [&](int i, int j) { return j * nb + i; };
  std::vector<std::uint8_t> merge_east(nb * nb, 0), merge_north(nb * nb, 0);
  for (int j = 0; j < nb; ++j)
    for (int i = 0; i < nb; ++i) {
      if (i + 1 < nb && rng.chance(0.12)) merge_east[bid(i, j)] = 1;
      if (j + 1 < nb && rng.chance(0.12)) merge_north[bid(i, j)] = 1;
    }
  // The start block keeps its corridors.
  merge_east[0] = merge_north[0] = 0;

  std::vector<Zone> zones(nb * nb, Zone::Rooms);
  {
    std::vector<Zone> pool;
    const int count = nb * nb - 1;
    auto add = [&](Zone z, int k) {
      for (int q = 0; q < k && static_cast<int>(pool.size()) < count; ++q) pool.push_back(z);
    };
    add(Zone::SmallRamp, std::max(1, count / 30));
    add(Zone::BigRamp, std::max(1, count / 30));
    add(Zone::Stairs, std::max(1, count / 30));
    add(Zone::Rubble, count / 4);
    add(Zone::Hall, count / 6);
    add(Zone::Rooms, count);
    for (int k = count - 1; k > 0; --k) std::swap(pool[k], pool[rng.integer(0, k)]);
    zones[0] = Zone::Hall;
    for (int k = 0; k < count; ++k) zones[k + 1] = pool[k];
  }

  std::vector<Rect> interiors(nb * nb);
  std::vector<Door> doors;
  for (int j = 0; j < nb; ++j)
    for (int i = 0; i < nb; ++i) {
      const int b = bid(i, j);
      const bool open_w = i > 0 && merge_east[bid(i - 1, j)];
      const bool open_e = merge_east[b];
      const bool open_s = j > 0 && merge_north[bid(i, j - 1)];
      const bool open_n = merge_north[b];
      // Outer extent of the block: up to the corridor's edge, or to the outer wall.
      const double x0 = i == 0 ? t : lx[i] + half, x1 = i == nb - 1 ? size - t : lx[i + 1] - half;
      const double y0 = j == 0 ? t : ly[j] + half, y1 = j == nb - 1 ? size - t : ly[j + 1] - half;
      int placed = 0;
      auto side = [&](bool faces_corridor, bool horizontal, double c, double a, double bb) {
        if (!faces_corridor) return;
        int k = rng.chance(0.7) ? 1 : 0;
        if (rng.chance(0.3)) ++k;
        auto d = wallWithDoors(cv, rng, horizontal, c, a, bb, t, k, 1.2, 2.0);
        placed += static_cast<int>(d.size());
        doors.insert(doors.end(), d.begin(), d.end());
      };
      side(j > 0 && !open_s, true, y0, x0, x1);
      side(j < nb - 1 && !open_n, true, y1 - t, x0, x1);
      side(i > 0 && !open_w, false, x0, y0, y1);
      side(i < nb - 1 && !open_e, false, x1 - t, y0, y1);
      if (placed == 0) {  // every block gets at least one door
        const bool south = j > 0 && !open_s;
        const bool north = j < nb - 1 && !open_n;
        const bool west = i > 0 && !open_w;
        const bool east = i < nb - 1 && !open_e;
        std::vector<Door> d;
        if (south)
          d = wallWithDoors(cv, rng, true, y0, x0, x1, t, 1, 1.2, 2.0);
        else if (north)
          d = wallWithDoors(cv, rng, true, y1 - t, x0, x1, t, 1, 1.2, 2.0);
        else if (west)
          d = wallWithDoors(cv, rng, false, x0, y0, y1, t, 1, 1.2, 2.0);
        else if (east)
          d = wallWithDoors(cv, rng, false, x1 - t, y0, y1, t, 1, 1.2, 2.0);
        doors.insert(doors.end(), d.begin(), d.end());
      }
      interiors[b] = {x0 + t, y0 + t, x1 - t, y1 - t};
    }

  // Contents of each block.
  const double start_x = cm(interiors[0].x0 + (interiors[0].x1 - interiors[0].x0) / 2);
  const double start_y = cm(interiors[0].y0 + (interiors[0].y1 - interiors[0].y0) / 2);
  auto farFromStart = [&](double x, double y, double r) {
    return std::hypot(x - start_x, y - start_y) > r;
  };
  for (int b = 0; b < nb * nb; ++b) {
    const Rect in = interiors[b];
    const double w = in.x1 - in.x0, h = in.y1 - in.y0;
    switch (zones[b]) {
      case Zone::Rooms: {
        const int nx = rng.integer(2, 3), ny = rng.integer(2, 3);
        std::vector<double> xs{in.x0}, ys{in.y0};
        for (int k = 1; k < nx; ++k) xs.push_back(in.x0 + w * k / nx + rng.uniform(-1.5, 1.5));
        for (int k = 1; k < ny; ++k) ys.push_back(in.y0 + h * k / ny + rng.uniform(-1.5, 1.5));
        xs.push_back(in.x1);
        ys.push_back(in.y1);
        // Internal walls, one door per wall between two rooms.
        for (int k = 1; k < nx; ++k)
          for (int r = 0; r < ny; ++r)
            wallWithDoors(cv, rng, false, xs[k] - t / 2, ys[r], ys[r + 1], t, 1, 1.0, 1.5);
        for (int r = 1; r < ny; ++r)
          for (int k = 0; k < nx; ++k)
            wallWithDoors(cv, rng, true, ys[r] - t / 2, xs[k], xs[k + 1], t, 1, 1.0, 1.5);
        for (int k = 0; k < nx; ++k)
          for (int r = 0; r < ny; ++r) {
            const Rect room{xs[k] + t, ys[r] + t, xs[k + 1] - t, ys[r + 1] - t};
            const double fw = rng.uniform(0.6, 1.5), fh = rng.uniform(0.6, 1.5);
            if (rng.chance(0.5) && room.x1 - room.x0 > 3.2 + fw && room.y1 - room.y0 > 3.2 + fh) {
              // furniture, clear of the walls and their doors
              const double fx = rng.uniform(room.x0 + 1.6, room.x1 - 1.6 - fw);
              const double fy = rng.uniform(room.y0 + 1.6, room.y1 - 1.6 - fh);
              cv.setWall({fx, fy, fx + fw, fy + fh});
            }
            if (rng.chance(0.4)) {  // debris
              for (int q = rng.integer(2, 5); q > 0; --q)
                roughBlob(cv, rng.uniform(room.x0, room.x1), rng.uniform(room.y0, room.y1),
                          rng.uniform(0.8, 2.0), 40, 110, rng);
            }
          }
        break;
      }
      case Zone::Hall: {
        if (rng.chance(0.5)) {  // pillars
          const double step = rng.uniform(5.0, 7.0);
          for (double px = in.x0 + step; px < in.x1 - 2.0; px += step)
            for (double py = in.y0 + step; py < in.y1 - 2.0; py += step)
              if (farFromStart(px, py, 4.0)) cv.setWall({px - 0.3, py - 0.3, px + 0.3, py + 0.3});
        }
        for (int q = rng.integer(0, 3); q > 0; --q) {
          const double x = rng.uniform(in.x0 + 2, in.x1 - 2), y = rng.uniform(in.y0 + 2, in.y1 - 2);
          if (farFromStart(x, y, 5.0)) roughBlob(cv, x, y, rng.uniform(1.0, 2.5), 30, 90, rng);
        }
        if (b != 0 && rng.chance(0.6))
          for (int q = rng.integer(1, 2); q > 0; --q)
            holeDisc(cv, rng.uniform(in.x0 + 3, in.x1 - 3), rng.uniform(in.y0 + 3, in.y1 - 3),
                     rng.uniform(0.5, 1.0));
        break;
      }
      case Zone::Rubble: {
        for (int q = rng.integer(18, 30); q > 0; --q)
          roughBlob(cv, rng.uniform(in.x0, in.x1), rng.uniform(in.y0, in.y1), rng.uniform(1.0, 3.5),
                    130, 255, rng);
        for (int q = rng.integer(4, 9); q > 0; --q) {  // height bumps of fallen debris
          const int dh = rng.integer(5, 20);
          cv.forDisc(rng.uniform(in.x0 + 1, in.x1 - 1), rng.uniform(in.y0 + 1, in.y1 - 1),
                     rng.uniform(0.5, 1.5), [&](std::size_t i, int, int) {
                       cv.height[i] = static_cast<std::uint8_t>(std::min(255, cv.height[i] + dh));
                     });
        }
        for (int q = rng.integer(3, 6); q > 0; --q) {  // slabs
          const double len = rng.uniform(1.5, 3.0);
          const double x = rng.uniform(in.x0 + 2.5, in.x1 - 2.5 - len);
          const double y = rng.uniform(in.y0 + 2.5, in.y1 - 2.5 - len);
          if (rng.chance(0.5))
            cv.setWall({x, y, x + len, y + t});
          else
            cv.setWall({x, y, x + t, y + len});
        }
        for (int q = rng.integer(2, 4); q > 0; --q)
          holeDisc(cv, rng.uniform(in.x0 + 3, in.x1 - 3), rng.uniform(in.y0 + 3, in.y1 - 3),
                   rng.uniform(0.4, 1.0));
        break;
      }
      case Zone::SmallRamp:
      case Zone::BigRamp:
      case Zone::Stairs:
        walkway(cv, rng, in, zones[b], t);
        for (int q = rng.integer(0, 2); q > 0; --q)
          roughBlob(cv, rng.uniform(in.x0 + 2, in.x1 - 2), rng.uniform(in.y0 + 2, in.y1 - 2),
                    rng.uniform(1.0, 2.0), 40, 100, rng);
        break;
    }
  }
  // Nothing may sit on a wall cell but the wall itself; holes never under walls.
  for (std::size_t i = 0; i < cv.cells(); ++i)
    if (cv.wall[i]) cv.hole[i] = 0;

  // The layers as the World holds them.
  GridGeometry g;
  g.width = g.height = n;
  g.resolution_m = o.resolution_m;
  world::OccupancyGrid walls;
  walls.geometry = g;
  walls.data.resize(cv.cells());
  Terrain terrain;
  terrain.height_scale_m = o.height_scale_m;
  terrain.height = GridLayer<std::uint8_t>{g, cv.height};
  terrain.roughness = GridLayer<std::uint8_t>{g, cv.rough};
  terrain.holes = GridLayer<std::uint8_t>{g, std::vector<std::uint8_t>(cv.cells())};
  for (std::size_t i = 0; i < cv.cells(); ++i) {
    walls.data[i] = cv.wall[i] ? world::OccupancyGrid::kOccupied : world::OccupancyGrid::kFree;
    terrain.holes->data[i] = cv.hole[i] ? 0 : 254;
    if (cv.wall[i]) terrain.height->data[i] = terrain.roughness->data[i] = 0;
  }
  const Pose2 start{start_x, start_y, 0.0};
  // A provisional world, to place victims on reachable floor.
  const World layout(walls, terrain, {}, {}, {}, start);
  const std::vector<std::uint8_t> reach = floodReachable(layout);

  // Victims: reachable, not in the start block, at least 6 m apart.
  std::vector<Victim> victims;
  const int n_victims = rng.integer(o.min_victims, o.max_victims);
  for (int k = 0, tries = 0; k < n_victims && tries < 200000; ++tries) {
    const int b = rng.integer(nb * nb > 1 ? 1 : 0, nb * nb - 1);
    const Rect in = interiors[b];
    const double x = cm(rng.uniform(in.x0, in.x1)), y = cm(rng.uniform(in.y0, in.y1));
    const auto c = g.cellAt(x, y);
    if (!c || !reach[g.index(*c)]) continue;
    bool close = false;
    for (const auto& v : victims) close |= std::hypot(v.x_m - x, v.y_m - y) < 6.0;
    if (close) continue;
    Victim v;
    v.id = k++;
    v.x_m = x;
    v.y_m = y;
    switch (zones[b]) {
      case Zone::Rubble:
        v.occlusion = rng.uniform(0.45, 0.95);
        break;
      case Zone::Rooms:
        v.occlusion = rng.uniform(0.05, 0.7);
        break;
      default:
        v.occlusion = rng.uniform(0.0, 0.35);
        break;
    }
    v.z_m = rng.chance(0.25) ? rng.uniform(0.6, 1.5) : rng.uniform(0.0, 0.3);
    v.occlusion = cm(v.occlusion);
    v.z_m = cm(v.z_m);
    victims.push_back(v);
  }
  // At least three occluded and three elevated victims (when there are that many).
  {
    int occluded = 0, elevated = 0;
    for (const auto& v : victims) {
      occluded += v.occlusion > 0.5;
      elevated += v.z_m > 0.5;
    }
    for (auto& v : victims) {
      if (occluded < 3 && v.occlusion <= 0.5 && v.z_m <= 0.5) {
        v.occlusion = cm(rng.uniform(0.55, 0.9));
        ++occluded;
      } else if (elevated < 3 && v.z_m <= 0.5 && v.occlusion <= 0.5) {
        v.z_m = cm(rng.uniform(0.6, 1.5));
        ++elevated;
      }
    }
  }

  // Radio stations: at the start, and at corridor crossings in the middle and far away.
  std::vector<CommStation> stations;
  stations.push_back({cm(start_x + 2.0), cm(start_y + 2.0), 30.0});
  if (nb >= 2) {
    const int mid = nb / 2, far = std::max(mid, nb - 2);
    stations.push_back({lx[mid], ly[mid], 35.0});
    if (far != mid) stations.push_back({lx[far], ly[far], 35.0});
  }

  // Events: an obstacle falls across a corridor, another across a door.
  std::vector<BlockEvent> events;
  if (nb >= 2) {
    for (int tries = 0; tries < 1000; ++tries) {
      const int i = rng.integer(0, nb - 2), j = rng.integer(0, nb - 1);
      if (merge_east[bid(i, j)] || (i == 0 && j == 0)) continue;
      const double xc = lx[i + 1];
      const double y0 = j == 0 ? t : ly[j] + half, y1 = j == nb - 1 ? size - t : ly[j + 1] - half;
      const double ym = cm(y0 + (y1 - y0) * rng.uniform(0.3, 0.7));
      events.push_back({std::round(rng.uniform(240, 600) / 10) * 10, cm(xc - half - t / 2), ym,
                        cm(xc + half + t / 2), ym, 0.4});
      break;
    }
  }
  if (!doors.empty()) {
    const Door& d = doors[rng.integer(0, static_cast<int>(doors.size()) - 1)];
    const double at = std::round(rng.uniform(300, 700) / 10) * 10;
    if (d.horizontal) {
      const double ym = cm((d.y0 + d.y1) / 2);
      events.push_back({at, cm(d.x0 - 0.3), ym, cm(d.x1 + 0.3), ym, 0.4});
    } else {
      const double xm = cm((d.x0 + d.x1) / 2);
      events.push_back({at, xm, cm(d.y0 - 0.3), xm, cm(d.y1 + 0.3), 0.4});
    }
  }

  World truth(std::move(walls), std::move(terrain), victims, stations, events, start,
              "apriori.yaml");

  // The a priori map: coarse walls, zones from the truth with a fraction set to a wrong level.
  GridGeometry ag;
  ag.width = ag.height = static_cast<int>(std::lround(size / o.apriori_resolution_m));
  ag.resolution_m = o.apriori_resolution_m;
  world::OccupancyGrid occ;
  occ.geometry = ag;
  occ.data.assign(static_cast<std::size_t>(ag.width) * ag.height, world::OccupancyGrid::kFree);
  for (int iy = 0; iy < ag.height; ++iy)
    for (int ix = 0; ix < ag.width; ++ix) {
      int wall_cells = 0, all = 0;
      cv.forRect({ix * ag.resolution_m, iy * ag.resolution_m, (ix + 1) * ag.resolution_m,
                  (iy + 1) * ag.resolution_m},
                 [&](std::size_t i, int, int) {
                   wall_cells += cv.wall[i];
                   ++all;
                 });
      if (all > 0 && wall_cells * 10 >= all * 3) occ.at({ix, iy}) = world::OccupancyGrid::kOccupied;
    }
  GridLayer<Mobility> mob{ag, std::vector<Mobility>(occ.data.size(), Mobility::Unknown)};
  GridLayer<VictimDifficulty> vic{
      ag, std::vector<VictimDifficulty>(occ.data.size(), VictimDifficulty::Unknown)};
  const int per = static_cast<int>(std::lround(o.apriori_block_m / o.apriori_resolution_m));
  for (int by = 0; by * per < ag.height; ++by)
    for (int bx = 0; bx * per < ag.width; ++bx) {
      const double x0 = bx * o.apriori_block_m, y0 = by * o.apriori_block_m;
      Mobility m = trueMobility(truth, x0, y0, o.apriori_block_m);
      VictimDifficulty v = trueVictimDifficulty(truth, x0, y0, o.apriori_block_m);
      if (m != Mobility::Unknown && rng.chance(o.apriori_flip_fraction)) m = flip(m, rng);
      if (v != VictimDifficulty::Unknown && rng.chance(o.apriori_flip_fraction)) v = flip(v, rng);
      for (int iy = by * per; iy < std::min(ag.height, (by + 1) * per); ++iy)
        for (int ix = bx * per; ix < std::min(ag.width, (bx + 1) * per); ++ix) {
          mob.at({ix, iy}) = m;
          vic.at({ix, iy}) = v;
        }
    }
  std::vector<world::CommPoint> points;
  for (const auto& s : stations) points.push_back({s.x_m, s.y_m});
  world::AprioriMap apriori(std::move(occ), std::move(mob), std::move(vic), std::move(points));
  const std::string description =
      o.description.empty()
          ? "RoboCup-Rescue-scale arena, ctxsar_generate_world --seed " + std::to_string(o.seed)
          : o.description;
  return GeneratedWorld{std::move(truth), std::move(apriori), o.seed, description};
}

namespace {

// The cells whose centres lie in the square block [x0, x0 + side) x [y0, y0 + side), clipped to
// the grid: {ix0, iy0, ix1, iy1}, the upper bounds exclusive.
std::array<int, 4> blockCells(const GridGeometry& g, double x0_m, double y0_m, double side_m) {
  const double res = g.resolution_m;
  auto first = [res](double v, double origin) { return static_cast<int>(std::ceil((v - origin) / res - 0.5)); };
  return {std::max(0, first(x0_m, g.origin_x_m)), std::max(0, first(y0_m, g.origin_y_m)),
          std::min(g.width, first(x0_m + side_m, g.origin_x_m)),
          std::min(g.height, first(y0_m + side_m, g.origin_y_m))};
}

}  // namespace

world::Mobility WorldGenerator::trueMobility(const World& w, double x0_m, double y0_m,
                                             double side_m) {
  const GridGeometry& g = w.geometry();
  const Terrain& tr = w.terrain();
  const double res = g.resolution_m;
  const auto [ix0, iy0, ix1, iy1] = blockCells(g, x0_m, y0_m, side_m);
  int floor_cells = 0;
  double rough_sum = 0.0, max_step_m = 0.0;
  bool hole = false;
  for (int iy = iy0; iy < iy1; ++iy)
    for (int ix = ix0; ix < ix1; ++ix) {
      const Cell c{ix, iy};
      if (!w.isFloor(c)) continue;
      ++floor_cells;
      if (tr.roughness) rough_sum += tr.roughness->at(c) / 255.0;
      if (tr.holes && tr.holes->at(c) < Terrain::kHoleBelow) hole = true;
      if (tr.height) {
        const double h = tr.height->at(c) * tr.height_scale_m;
        for (const Cell m : {Cell{ix + 1, iy}, Cell{ix, iy + 1}}) {
          if (!g.contains(m) || !w.isFloor(m)) continue;
          max_step_m = std::max(max_step_m, std::abs(tr.height->at(m) * tr.height_scale_m - h));
        }
      }
    }
  if (floor_cells == 0) return Mobility::Unknown;
  const double rough = rough_sum / floor_cells;
  const double slope = max_step_m / res;
  if (hole || max_step_m > 0.1 + 1e-9 || slope > 0.35 || rough > 0.45) return Mobility::Hard;
  if (slope > 0.08 || rough > 0.15) return Mobility::Medium;
  return Mobility::Easy;
}

world::VictimDifficulty WorldGenerator::trueVictimDifficulty(const World& w, double x0_m,
                                                             double y0_m, double side_m) {
  const GridGeometry& g = w.geometry();
  const Terrain& tr = w.terrain();
  const auto [ix0, iy0, ix1, iy1] = blockCells(g, x0_m, y0_m, side_m);
  int floor_cells = 0;
  double rough_sum = 0.0;
  for (int iy = iy0; iy < iy1; ++iy)
    for (int ix = ix0; ix < ix1; ++ix) {
      if (!w.isFloor({ix, iy})) continue;
      ++floor_cells;
      if (tr.roughness) rough_sum += tr.roughness->at({ix, iy}) / 255.0;
    }
  if (floor_cells == 0) return VictimDifficulty::Unknown;
  double occlusion = 0.0;
  for (const auto& v : w.victims()) {
    const double dx = std::max({x0_m - v.x_m, 0.0, v.x_m - (x0_m + side_m)});
    const double dy = std::max({y0_m - v.y_m, 0.0, v.y_m - (y0_m + side_m)});
    if (std::hypot(dx, dy) <= 3.0) occlusion = std::max(occlusion, v.occlusion);
  }
  const double rough = rough_sum / floor_cells;
  if (rough > 0.45 || occlusion > 0.5) return VictimDifficulty::Hard;
  if (rough > 0.1 || occlusion > 0.25) return VictimDifficulty::Medium;
  return VictimDifficulty::Easy;
}

double WorldGenerator::reachableArea_m2(const World& w) {
  const std::vector<std::uint8_t> seen = floodReachable(w);
  std::size_t cells = 0;
  for (auto s : seen) cells += s;
  const double res = w.geometry().resolution_m;
  return static_cast<double>(cells) * res * res;
}

void WorldGenerator::write(const GeneratedWorld& gw, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RuntimeError("cannot create '" + dir.string() + "': " + ec.message());
  const World& w = gw.world;
  const Terrain& tr = w.terrain();
  writePgm(dir / "walls.pgm", w.walls(), [](std::int8_t v) -> std::uint8_t {
    return v == world::OccupancyGrid::kOccupied  ? 0
           : v == world::OccupancyGrid::kUnknown ? 205
                                                 : 254;
  });
  auto raw = [](std::uint8_t v) { return v; };
  if (tr.height) writePgm(dir / "height.pgm", *tr.height, raw);
  if (tr.roughness) writePgm(dir / "roughness.pgm", *tr.roughness, raw);
  if (tr.holes) writePgm(dir / "holes.pgm", *tr.holes, raw);

  std::string y;
  y += "# The ground truth of a ctxsar world (DESIGN 3.2); the robot never reads this file.\n";
  y += "# Written by ctxsar_generate_world --seed " + std::to_string(gw.seed) +
       " (docs/worlds.md); regenerate rather than edit.\n";
  std::string text;  // a YAML double-quoted scalar
  for (char ch : gw.description) {
    if (ch == '"' || ch == '\\') text += '\\';
    text += (ch == '\n' || ch == '\r') ? ' ' : ch;
  }
  y += "description: \"" + text + "\"\n";
  y += "apriori: apriori.yaml\n";
  y += "walls:\n" + nav2Keys("  ", "walls.pgm", w.geometry());
  if (tr.height || tr.roughness || tr.holes) {
    y += "terrain:\n";
    if (tr.height)
      y += "  height: height.pgm\n  height_scale_m: " + numFull(tr.height_scale_m) + "\n";
    if (tr.roughness) y += "  roughness: roughness.pgm\n";
    if (tr.holes) y += "  holes: holes.pgm\n";
  }
  y += "victims:\n";
  for (const auto& v : w.victims())
    y += "  - {pos: [" + num(v.x_m) + ", " + num(v.y_m) + "], z: " + num(v.z_m) +
         ", occlusion: " + num(v.occlusion) + "}\n";
  if (w.victims().empty()) y.replace(y.size() - 1, 1, " []\n");
  y += "comm_stations:\n";
  for (const auto& s : w.commStations())
    y += "  - {pos: [" + num(s.x_m) + ", " + num(s.y_m) + "], range_m: " + num(s.range_m) + "}\n";
  if (w.commStations().empty()) y.replace(y.size() - 1, 1, " []\n");
  y += "events:\n";
  for (const auto& e : w.events())
    y += "  - {at_s: " + num(e.at_s) + ", block: [[" + num(e.x0_m) + ", " + num(e.y0_m) + "], [" +
         num(e.x1_m) + ", " + num(e.y1_m) + "]], width_m: " + num(e.width_m) + "}\n";
  if (w.events().empty()) y.replace(y.size() - 1, 1, " []\n");
  y += "start: [" + num(w.start().x_m) + ", " + num(w.start().y_m) + ", " + num(w.start().yaw_rad) +
       "]\n";
  writeFile(dir / "world.yaml", y);

  const world::AprioriMap& a = gw.apriori;
  writePgm(dir / "occupancy.pgm", a.occupancy(), [](std::int8_t v) -> std::uint8_t {
    return v == world::OccupancyGrid::kOccupied  ? 0
           : v == world::OccupancyGrid::kUnknown ? 205
                                                 : 254;
  });
  writePgm(dir / "mobility.pgm", a.mobility(), mobilityGray);
  writePgm(dir / "victims.pgm", a.victims(), victimsGray);
  std::string ay;
  ay += "# The a priori map of a ctxsar world (DESIGN 3.1): coarse, and only correlated with the\n";
  ay +=
      "# true hazards. Written by ctxsar_generate_world --seed " + std::to_string(gw.seed) + ".\n";
  ay += nav2Keys("", "occupancy.pgm", a.geometry());
  ay += "mobility: mobility.pgm     # 254 easy, 127 medium, 0 hard, 205 unknown\n";
  ay += "victims: victims.pgm       # 254 easy, 127 medium, 0 hard, 205 unknown\n";
  ay += "comm_points: [";
  for (std::size_t k = 0; k < a.commPoints().size(); ++k)
    ay += (k ? ", [" : "[") + num(a.commPoints()[k].x_m) + ", " + num(a.commPoints()[k].y_m) + "]";
  ay += "]\n";
  writeFile(dir / "apriori.yaml", ay);
}

}  // namespace ctxsar::sim
