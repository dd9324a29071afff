// map.png of a mission (docs/mission.md, "Pictures"). The grid is written into the image
// surface's pixel buffer (one pass over the pixels, no cairo path per cell); the marks, the
// legend and the scale bar are cairo paths on top.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctxsar/core/error.hpp>
#include "png_writer.hpp"
#include "sans_font.hpp"
#include <ctxsar/mission/map_picture.hpp>
#include <memory>
#include <string>
#include <vector>

namespace ctxsar::mission {
namespace {

constexpr int kTitleHeightPx = 34;
constexpr int kPanelWidthPx = 270;
constexpr int kLegendRowPx = 21;
constexpr int kLegendTopPadPx = 14;
constexpr int kScaleBarBlockPx = 70;

struct Rgb {
  double r, g, b;
};

// Palette (also the legend's swatches).
constexpr Rgb kUnknown{0.82, 0.82, 0.82};
constexpr Rgb kFree{1.0, 1.0, 1.0};
constexpr Rgb kOccupied{0.0, 0.0, 0.0};
constexpr Rgb kTrueWall{0.45, 0.5, 0.78};
constexpr double kTrueWallAlpha = 0.3;
constexpr Rgb kEasy{0.1, 0.75, 0.1};
constexpr Rgb kMedium{0.95, 0.8, 0.0};
constexpr Rgb kHard{0.9, 0.1, 0.05};
constexpr double kZoneAlpha = 0.28;
constexpr Rgb kHatch{0.45, 0.1, 0.6};
constexpr double kHatchAlpha = 0.5;
constexpr int kHatchPeriodHardPx = 6;
constexpr int kHatchPeriodMediumPx = 12;
constexpr Rgb kPath{0.0, 0.3, 1.0};
constexpr Rgb kTruePath{0.45, 0.45, 0.45};
constexpr Rgb kFrontier{0.9, 0.0, 0.9};
constexpr Rgb kFound{0.0, 0.7, 0.0};
constexpr Rgb kMissed{0.9, 0.0, 0.0};
constexpr Rgb kOrange{1.0, 0.5, 0.0};
constexpr Rgb kComm{0.0, 0.2, 0.85};

Rgb mix(Rgb a, Rgb b, double alpha) {
  return {a.r + (b.r - a.r) * alpha, a.g + (b.g - a.g) * alpha, a.b + (b.b - a.b) * alpha};
}

std::uint32_t packed(Rgb c) {
  auto byte = [](double v) {
    return static_cast<std::uint32_t>(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5);
  };
  return 0xff000000u | (byte(c.r) << 16) | (byte(c.g) << 8) | byte(c.b);
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

// ---- legend ----

enum class Swatch {
  Fill,
  Hatch,
  Line,
  ThinLine,
  Dot,
  Disc,
  Ring,
  Cross,
  Triangle,
  EndRing,
  EndX,
  Square
};

struct LegendRow {
  Swatch swatch;
  Rgb colour;
  std::string text;
  int hatch_period_px = 0;
};

std::vector<LegendRow> legendRows(const MapPicture& p) {
  std::vector<LegendRow> rows;
  rows.push_back({Swatch::Fill, kUnknown, "unknown"});
  rows.push_back({Swatch::Fill, kFree, "free"});
  rows.push_back({Swatch::Fill, kOccupied, "occupied"});
  if (p.true_walls)
    rows.push_back(
        {Swatch::Fill, mix(kUnknown, kTrueWall, kTrueWallAlpha), "true walls (not mapped)"});
  if (p.apriori) {
    rows.push_back({Swatch::Fill, mix(kFree, kEasy, kZoneAlpha), "free, a priori easy mobility"});
    rows.push_back({Swatch::Fill, mix(kFree, kMedium, kZoneAlpha), "free, medium mobility"});
    rows.push_back({Swatch::Fill, mix(kFree, kHard, kZoneAlpha), "free, hard mobility"});
    rows.push_back({Swatch::Hatch, kHatch, "victims medium to identify", kHatchPeriodMediumPx});
    rows.push_back({Swatch::Hatch, kHatch, "victims hard to identify", kHatchPeriodHardPx});
  }
  rows.push_back({Swatch::Line, kPath, "estimated path"});
  if (!p.true_trajectory.empty()) rows.push_back({Swatch::ThinLine, kTruePath, "true path"});
  rows.push_back(
      {Swatch::Dot, kFrontier, "frontier goals (" + std::to_string(p.frontier_goals.size()) + ")"});
  rows.push_back({Swatch::Disc, kFound,
                  "victims photographed (" + std::to_string(p.victims_found.size()) + ")"});
  rows.push_back(
      {Swatch::Ring, kMissed, "victims missed (" + std::to_string(p.victims_missed.size()) + ")"});
  rows.push_back({Swatch::Cross, kOrange,
                  "confirmed detections (" + std::to_string(p.detections.size()) + ")"});
  rows.push_back({Swatch::Triangle, kOrange, "stalls (" + std::to_string(p.stalls.size()) + ")"});
  if (p.apriori && !p.apriori->commPoints().empty())
    rows.push_back({Swatch::Square, kComm, "comm points"});
  if (p.ended_fatally)
    rows.push_back({Swatch::EndX, kOccupied, "end (fatal)"});
  else
    rows.push_back({Swatch::EndRing, kOccupied, "end"});
  return rows;
}

int panelHeightPx(const MapPicture& p) {
  return kLegendTopPadPx + static_cast<int>(legendRows(p).size()) * kLegendRowPx + kScaleBarBlockPx;
}

void setColour(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

// ---- marks (shared by the map and the legend) ----

void disc(cairo_t* cr, double x, double y, double r, Rgb c) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, r, 0, 2 * M_PI);
  setColour(cr, c);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

void ring(cairo_t* cr, double x, double y, double r, Rgb c, double width) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, r, 0, 2 * M_PI);
  setColour(cr, c);
  cairo_set_line_width(cr, width);
  cairo_stroke(cr);
}

void cross(cairo_t* cr, double x, double y, double half, Rgb c, double width) {
  setColour(cr, c);
  cairo_set_line_width(cr, width);
  cairo_move_to(cr, x - half, y - half);
  cairo_line_to(cr, x + half, y + half);
  cairo_move_to(cr, x - half, y + half);
  cairo_line_to(cr, x + half, y - half);
  cairo_stroke(cr);
}

void triangle(cairo_t* cr, double x, double y, double r, Rgb c) {
  cairo_move_to(cr, x, y - r);
  cairo_line_to(cr, x + r * 0.866, y + r * 0.5);
  cairo_line_to(cr, x - r * 0.866, y + r * 0.5);
  cairo_close_path(cr);
  setColour(cr, c);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

void square(cairo_t* cr, double x, double y, double half, Rgb c) {
  cairo_rectangle(cr, x - half, y - half, 2 * half, 2 * half);
  setColour(cr, c);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

void endMark(cairo_t* cr, double x, double y, bool fatal) {
  if (fatal) {
    cross(cr, x, y, 8.0, {1, 1, 1}, 5.0);  // white halo so it reads on black walls
    cross(cr, x, y, 8.0, kOccupied, 3.0);
  } else {
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, 6.0, 0, 2 * M_PI);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 2.5);
    cairo_stroke(cr);
  }
}

// ---- the grid, into the pixel buffer ----

/// For each pixel along one axis, the half-open cell range it covers: one cell when the grid is
/// coarser than the image, every cell under the pixel when it is finer.
void cellRanges(int cells, int pixels, std::vector<int>& lo, std::vector<int>& hi) {
  lo.resize(pixels);
  hi.resize(pixels);
  const double cells_per_px = static_cast<double>(cells) / pixels;
  for (int p = 0; p < pixels; ++p) {
    const int a = std::min(cells - 1, static_cast<int>(std::floor(p * cells_per_px)));
    const int b = static_cast<int>(std::floor((p + 1) * cells_per_px));
    lo[p] = a;
    hi[p] = std::clamp(b, a + 1, cells);
  }
}

/// For each pixel centre along one axis, the cell index of another grid (-1 off that grid).
std::vector<int> sampleAxis(int pixels, double first_centre_m, double m_per_px, double origin_m,
                            double resolution_m, int cells) {
  std::vector<int> out(pixels);
  for (int p = 0; p < pixels; ++p) {
    const double w = first_centre_m + p * m_per_px;
    const double c = std::floor((w - origin_m) / resolution_m);
    out[p] = (c >= 0 && c < cells) ? static_cast<int>(c) : -1;
  }
  return out;
}

void drawGrid(const MapPicture& p, const MapPictureLayout& L, unsigned char* data, int stride) {
  const auto& grid = *p.robot_map;
  const auto& g = grid.geometry;
  const int W = L.map_width_px, H = L.map_height_px;
  std::vector<int> col_lo, col_hi, row_lo, row_hi;
  cellRanges(g.width, W, col_lo, col_hi);
  cellRanges(g.height, H, row_lo, row_hi);  // rows counted from the bottom of the map area

  // Ground-truth walls: every occupied true cell marks the pixels it covers (thin walls of a
  // finer grid are never lost between pixel centres).
  std::vector<std::uint8_t> wall_mask;
  if (p.true_walls) {
    wall_mask.assign(static_cast<std::size_t>(W) * H, 0);
    const auto& tg = p.true_walls->geometry;
    auto span = [&](int cell, double origin, bool is_x, int limit, int& a, int& b) {
      const double w0 = origin + cell * tg.resolution_m, w1 = w0 + tg.resolution_m;
      double p0, p1;
      if (is_x) {
        p0 = (w0 - L.origin_x_m) * L.px_per_m;
        p1 = (w1 - L.origin_x_m) * L.px_per_m;
      } else {  // pixel rows from the bottom of the map area
        p0 = (w0 - L.origin_y_m) * L.px_per_m;
        p1 = (w1 - L.origin_y_m) * L.px_per_m;
      }
      // Every pixel the cell touches (at least one), then clipped to the map area: a cell off
      // the map marks nothing.
      const double lo = std::floor(p0), hi = std::max(lo + 1.0, std::ceil(p1));
      a = static_cast<int>(std::clamp(lo, 0.0, static_cast<double>(limit)));
      b = static_cast<int>(std::clamp(hi, 0.0, static_cast<double>(limit)));
    };
    std::vector<int> cx0(tg.width), cx1(tg.width);
    for (int ix = 0; ix < tg.width; ++ix) span(ix, tg.origin_x_m, true, W, cx0[ix], cx1[ix]);
    for (int iy = 0; iy < tg.height; ++iy) {
      int y0, y1;
      span(iy, tg.origin_y_m, false, H, y0, y1);
      if (y0 >= y1) continue;
      const std::int8_t* cells =
          p.true_walls->data.data() + static_cast<std::size_t>(iy) * tg.width;
      for (int ix = 0; ix < tg.width; ++ix) {
        if (cells[ix] < 50 || cx0[ix] >= cx1[ix]) continue;
        for (int y = y0; y < y1; ++y)
          for (int x = cx0[ix]; x < cx1[ix]; ++x)
            wall_mask[static_cast<std::size_t>(y) * W + x] = 1;
      }
    }
  }

  // A priori layers sampled at pixel centres.
  std::vector<int> acol, arow;
  if (p.apriori) {
    const auto& ag = p.apriori->geometry();
    const double m_per_px = 1.0 / L.px_per_m;
    acol = sampleAxis(W, L.origin_x_m + 0.5 * m_per_px, m_per_px, ag.origin_x_m, ag.resolution_m,
                      ag.width);
    arow = sampleAxis(H, L.origin_y_m + 0.5 * m_per_px, m_per_px, ag.origin_y_m, ag.resolution_m,
                      ag.height);
  }

  const std::uint32_t unknown_px = packed(kUnknown);
  const std::uint32_t free_px = packed(kFree);
  const std::uint32_t occupied_px = packed(kOccupied);
  const std::uint32_t unknown_wall_px = packed(mix(kUnknown, kTrueWall, kTrueWallAlpha));
  for (int r = 0; r < H; ++r) {  // r: pixel row from the bottom of the map area
    const int image_row = L.map_top_px + H - 1 - r;
    auto* out =
        reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(image_row) * stride) +
        L.map_left_px;
    for (int c = 0; c < W; ++c) {
      // The most occupied cell under the pixel (unknown -1 < free 0 < occupied 100).
      int v = -1;
      for (int iy = row_lo[r]; iy < row_hi[r] && v < 100; ++iy) {
        const std::int8_t* cells = grid.data.data() + static_cast<std::size_t>(iy) * g.width;
        for (int ix = col_lo[c]; ix < col_hi[c]; ++ix) v = std::max<int>(v, cells[ix]);
      }
      const bool true_wall = !wall_mask.empty() && wall_mask[static_cast<std::size_t>(r) * W + c];
      if (v >= 100) {
        out[c] = occupied_px;
        continue;
      }
      if (v < 0) {
        out[c] = true_wall ? unknown_wall_px : unknown_px;
        continue;
      }
      Rgb colour = v == 0 ? kFree : Rgb{1.0 - v / 100.0, 1.0 - v / 100.0, 1.0 - v / 100.0};
      bool plain = v == 0;
      if (p.apriori && acol[c] >= 0 && arow[r] >= 0 && v < 50) {
        const world::Cell a{acol[c], arow[r]};
        switch (p.apriori->mobility().at(a)) {
          case world::Mobility::Easy:
            colour = mix(colour, kEasy, kZoneAlpha);
            plain = false;
            break;
          case world::Mobility::Medium:
            colour = mix(colour, kMedium, kZoneAlpha);
            plain = false;
            break;
          case world::Mobility::Hard:
            colour = mix(colour, kHard, kZoneAlpha);
            plain = false;
            break;
          case world::Mobility::Unknown:
            break;
        }
        const auto vd = p.apriori->victims().at(a);
        const int period = vd == world::VictimDifficulty::Hard     ? kHatchPeriodHardPx
                           : vd == world::VictimDifficulty::Medium ? kHatchPeriodMediumPx
                                                                   : 0;
        // Diagonal hatch in image coordinates (rising to the right).
        if (period > 0 && (c + (H - 1 - r)) % period == 0) {
          colour = mix(colour, kHatch, kHatchAlpha);
          plain = false;
        }
      }
      if (true_wall) {
        colour = mix(colour, kTrueWall, kTrueWallAlpha);
        plain = false;
      }
      out[c] = plain ? free_px : packed(colour);
    }
  }
}

// ---- the marks on the map ----

void polyline(cairo_t* cr, const MapPictureLayout& L, const std::vector<MapPoint>& pts) {
  if (pts.size() < 2) return;
  cairo_move_to(cr, L.column(pts[0].x_m), L.row(pts[0].y_m));
  for (std::size_t i = 1; i < pts.size(); ++i)
    cairo_line_to(cr, L.column(pts[i].x_m), L.row(pts[i].y_m));
  cairo_stroke(cr);
}

void drawMarks(cairo_t* cr, const MapPicture& p, const MapPictureLayout& L) {
  cairo_save(cr);
  cairo_rectangle(cr, L.map_left_px, L.map_top_px, L.map_width_px, L.map_height_px);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  if (p.apriori && p.comm_range_m > 0.0) {
    const double dash[] = {8.0, 6.0};
    cairo_set_dash(cr, dash, 2, 0.0);
    setColour(cr, kComm, 0.7);
    cairo_set_line_width(cr, 1.5);
    for (const auto& c : p.apriori->commPoints()) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, L.column(c.x_m), L.row(c.y_m), p.comm_range_m * L.px_per_m, 0, 2 * M_PI);
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
  setColour(cr, kTruePath, 0.9);
  cairo_set_line_width(cr, 1.0);
  polyline(cr, L, p.true_trajectory);
  setColour(cr, kPath, 0.9);
  cairo_set_line_width(cr, 2.0);
  polyline(cr, L, p.trajectory);
  if (!p.trajectory.empty())
    square(cr, L.column(p.trajectory.front().x_m), L.row(p.trajectory.front().y_m), 3.0, kPath);
  for (const auto& f : p.frontier_goals) disc(cr, L.column(f.x_m), L.row(f.y_m), 3.0, kFrontier);
  if (p.apriori)
    for (const auto& c : p.apriori->commPoints())
      square(cr, L.column(c.x_m), L.row(c.y_m), 6.0, kComm);
  for (const auto& s : p.stalls) triangle(cr, L.column(s.x_m), L.row(s.y_m), 7.0, kOrange);
  for (const auto& v : p.victims_missed) {
    ring(cr, L.column(v.x_m), L.row(v.y_m), 7.0, {1, 1, 1}, 4.5);
    ring(cr, L.column(v.x_m), L.row(v.y_m), 7.0, kMissed, 2.5);
  }
  for (const auto& v : p.victims_found) disc(cr, L.column(v.x_m), L.row(v.y_m), 7.0, kFound);
  for (const auto& d : p.detections) cross(cr, L.column(d.x_m), L.row(d.y_m), 4.0, kOrange, 2.0);
  endMark(cr, L.column(p.end.x_m), L.row(p.end.y_m), p.ended_fatally);
  cairo_restore(cr);
  // The map's edges on the title and panel side, outside the map area (no map pixel covered).
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 1.0);
  cairo_move_to(cr, L.map_left_px, L.map_top_px - 0.5);
  cairo_line_to(cr, L.map_left_px + L.map_width_px + 0.5, L.map_top_px - 0.5);
  cairo_line_to(cr, L.map_left_px + L.map_width_px + 0.5, L.map_top_px + L.map_height_px);
  cairo_stroke(cr);
}

// ---- title, legend, scale bar ----

void text(cairo_t* cr, double x, double y, const std::string& s, double size, bool bold = false) {
  selectSansFont(cr, size, bold);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

void drawSwatch(cairo_t* cr, const LegendRow& row, double x, double yc) {
  const double w = 26, h = 14;
  switch (row.swatch) {
    case Swatch::Fill:
      cairo_rectangle(cr, x, yc - h / 2, w, h);
      setColour(cr, row.colour);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
      cairo_set_line_width(cr, 1.0);
      cairo_stroke(cr);
      break;
    case Swatch::Hatch: {
      cairo_save(cr);
      cairo_rectangle(cr, x, yc - h / 2, w, h);
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_fill_preserve(cr);
      cairo_clip(cr);
      setColour(cr, mix(kFree, row.colour, kHatchAlpha));
      cairo_set_line_width(cr, 1.0);
      for (double d = -h; d < w + h; d += row.hatch_period_px) {
        cairo_move_to(cr, x + d, yc + h / 2);
        cairo_line_to(cr, x + d + h, yc - h / 2);
      }
      cairo_stroke(cr);
      cairo_restore(cr);
      cairo_rectangle(cr, x, yc - h / 2, w, h);
      cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
      cairo_set_line_width(cr, 1.0);
      cairo_stroke(cr);
      break;
    }
    case Swatch::Line:
    case Swatch::ThinLine:
      setColour(cr, row.colour);
      cairo_set_line_width(cr, row.swatch == Swatch::Line ? 2.0 : 1.0);
      cairo_move_to(cr, x, yc + 3);
      cairo_line_to(cr, x + w / 2, yc - 3);
      cairo_line_to(cr, x + w, yc + 2);
      cairo_stroke(cr);
      break;
    case Swatch::Dot:
      disc(cr, x + w / 2, yc, 3.0, row.colour);
      break;
    case Swatch::Disc:
      disc(cr, x + w / 2, yc, 7.0, row.colour);
      break;
    case Swatch::Ring:
      ring(cr, x + w / 2, yc, 7.0, row.colour, 2.5);
      break;
    case Swatch::Cross:
      cross(cr, x + w / 2, yc, 4.0, row.colour, 2.0);
      break;
    case Swatch::Triangle:
      triangle(cr, x + w / 2, yc, 7.0, row.colour);
      break;
    case Swatch::Square:
      square(cr, x + w / 2, yc, 6.0, row.colour);
      break;
    case Swatch::EndRing:
      endMark(cr, x + w / 2, yc, false);
      break;
    case Swatch::EndX:
      endMark(cr, x + w / 2, yc, true);
      break;
  }
}

/// A "nice" length (1, 2 or 5 × 10^k m) close to `target_m`.
double niceLength(double target_m) {
  const double k = std::pow(10.0, std::floor(std::log10(target_m)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * k <= target_m) return m * k;
  return k;
}

std::string metres(double m) {
  char buf[32];
  if (m >= 1.0)
    std::snprintf(buf, sizeof buf, "%.0f m", m);
  else
    std::snprintf(buf, sizeof buf, "%g m", m);
  return buf;
}

void drawPanel(cairo_t* cr, const MapPicture& p, const MapPictureLayout& L) {
  const double x0 = L.map_left_px + L.map_width_px + 14;
  double y = L.map_top_px + kLegendTopPadPx;
  cairo_set_source_rgb(cr, 0, 0, 0);
  for (const auto& row : legendRows(p)) {
    const double yc = y + kLegendRowPx / 2.0;
    drawSwatch(cr, row, x0, yc);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, x0 + 36, yc + 4.5, row.text, 13.0);
    y += kLegendRowPx;
  }
  // Scale bar: about a third of the panel's width.
  const double bar_m = niceLength((kPanelWidthPx - 60) / L.px_per_m * 0.8);
  const double bar_px = bar_m * L.px_per_m;
  const double by = y + 30;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, x0 + 0.5, by + 0.5, bar_px, 7);
  cairo_stroke(cr);
  cairo_rectangle(cr, x0 + 0.5, by + 0.5, bar_px / 2, 7);
  cairo_fill(cr);
  text(cr, x0, by - 6, "0", 12.0);
  const std::string label = metres(bar_m);
  cairo_text_extents_t ext;
  selectSansFont(cr, 12.0);
  cairo_text_extents(cr, label.c_str(), &ext);
  text(cr, x0 + bar_px - ext.width / 2, by - 6, label, 12.0);
  char buf[96];
  const auto& g = p.robot_map->geometry;
  std::snprintf(buf, sizeof buf, "%d x %d cells of %.2f m", g.width, g.height, g.resolution_m);
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  text(cr, x0, by + 26, buf, 11.0);
}

void drawTitle(cairo_t* cr, const MapPicture& p, const MapPictureLayout& L) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_save(cr);
  cairo_rectangle(cr, 0, 0, L.width_px, kTitleHeightPx);
  cairo_clip(cr);
  text(cr, 10, kTitleHeightPx - 11, p.title.empty() ? std::string("mission map") : p.title, 17.0,
       true);
  cairo_restore(cr);
}

}  // namespace

MapPictureLayout mapPictureLayout(const MapPicture& picture) {
  if (!picture.robot_map) throw LogicError("writeMapPicture: robot_map is null");
  const auto& g = picture.robot_map->geometry;
  if (g.width <= 0 || g.height <= 0 ||
      picture.robot_map->data.size() != static_cast<std::size_t>(g.width) * g.height ||
      !(g.resolution_m > 0.0))
    throw LogicError("writeMapPicture: robot_map is empty or its data does not match its size");
  if (picture.max_pixels < 16)
    throw LogicError("writeMapPicture: max_pixels must be at least 16, got " +
                     std::to_string(picture.max_pixels));
  MapPictureLayout L;
  const double px_per_cell = static_cast<double>(picture.max_pixels) / std::max(g.width, g.height);
  L.map_width_px = std::max(1, static_cast<int>(std::lround(g.width * px_per_cell)));
  L.map_height_px = std::max(1, static_cast<int>(std::lround(g.height * px_per_cell)));
  L.px_per_m = px_per_cell / g.resolution_m;
  L.origin_x_m = g.origin_x_m;
  L.origin_y_m = g.origin_y_m;
  L.map_left_px = 0;
  L.map_top_px = kTitleHeightPx;
  L.width_px = L.map_width_px + kPanelWidthPx;
  L.height_px = kTitleHeightPx + std::max(L.map_height_px, panelHeightPx(picture));
  return L;
}

void writeMapPicture(const MapPicture& picture, const std::filesystem::path& png) {
  const MapPictureLayout L = mapPictureLayout(picture);
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, L.width_px, L.height_px));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw RuntimeError("writeMapPicture: cannot create a " + std::to_string(L.width_px) + " x " +
                       std::to_string(L.height_px) +
                       " image: " + cairo_status_to_string(cairo_surface_status(surface.get())));
  {
    std::unique_ptr<cairo_t, ContextDeleter> cr(cairo_create(surface.get()));
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
  }
  cairo_surface_flush(surface.get());
  drawGrid(picture, L, cairo_image_surface_get_data(surface.get()),
           cairo_image_surface_get_stride(surface.get()));
  cairo_surface_mark_dirty(surface.get());
  {
    std::unique_ptr<cairo_t, ContextDeleter> cr(cairo_create(surface.get()));
    drawMarks(cr.get(), picture, L);
    drawPanel(cr.get(), picture, L);
    drawTitle(cr.get(), picture, L);
  }
  if (!writeRgb24Png(surface.get(), png))
    throw InputError(png.string(), 0,
                     "cannot write the map picture (expected a writable file path)");
}

}  // namespace ctxsar::mission
