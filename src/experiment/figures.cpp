// The experiment's figures, drawn with cairo (PNG).

#include <ctxsar/experiment/figures.hpp>

#include <ctxsar/core/error.hpp>

#include <cairo.h>

#include "mission/sans_font.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

namespace ctxsar::experiment {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 900;
constexpr int kHeight = 600;
// Colours of the two systems (Okabe–Ito blue and vermillion: distinct also for colour-blind
// readers).
constexpr double kContextRgb[3] = {0.0, 0.447, 0.698};
constexpr double kFreeRgb[3] = {0.835, 0.369, 0.0};

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

void setRgb(cairo_t* cr, const double rgb[3], double alpha = 1.0) {
  cairo_set_source_rgba(cr, rgb[0], rgb[1], rgb[2], alpha);
}

void writePng(cairo_surface_t* s, const fs::path& png) {
  cairo_surface_flush(s);
  const cairo_status_t st = cairo_surface_write_to_png(s, png.c_str());
  if (st != CAIRO_STATUS_SUCCESS) {
    throw InputError(png.string(), 0,
                     std::string("cannot write PNG: ") + cairo_status_to_string(st));
  }
}

/// Text with its anchor: ax, ay in [0, 1] (0: left/top, 0.5 centre, 1 right/bottom).
void text(cairo_t* cr, double x, double y, const std::string& s, double ax, double ay,
          double size = 15, bool bold = false, double angle = 0) {
  mission::selectSansFont(cr, size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, -e.x_bearing - ax * e.width, -e.y_bearing - ay * e.height);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

/// Ticks at 1, 2 or 5 × 10^k covering [lo, hi] with about `target` of them.
std::vector<double> niceTicks(double lo, double hi, int target = 6) {
  const double span = std::max(hi - lo, 1e-9);
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (raw <= step) break;
  }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-6; v += step) {
    t.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return t;
}

std::string tickLabel(double v) {
  char buf[64];
  if (std::abs(v) >= 1000 || v == std::floor(v)) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%g", v);
  }
  return buf;
}

/// A plot frame: data ranges mapped to the pixel box inside the margins.
struct Axes {
  double x0, x1, y0, y1;  // data ranges
  double left = 95, right = kWidth - 30, top = 60, bottom = kHeight - 75;
  double px(double x) const { return left + (x - x0) / (x1 - x0) * (right - left); }
  double py(double y) const { return bottom - (y - y0) / (y1 - y0) * (bottom - top); }
};

Axes paddedRange(double x0, double x1, double lo, double hi) {
  if (!(hi > lo)) {
    lo = lo - std::max(1.0, std::abs(lo) * 0.1);
    hi = hi + std::max(1.0, std::abs(hi) * 0.1);
  }
  const double pad = (hi - lo) * 0.08;
  return Axes{x0, x1, std::max(0.0, lo - pad), hi + pad};
}

void background(cairo_t* cr) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
}

/// Frame, y ticks with grid lines and labels, title and axis labels. x ticks when `x_ticks`.
void frame(cairo_t* cr, const Axes& a, const std::string& title, const std::string& xlabel,
           const std::string& ylabel, bool x_ticks) {
  cairo_set_line_width(cr, 1);
  for (double v : niceTicks(a.y0, a.y1)) {
    const double y = std::round(a.py(v)) + 0.5;
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, a.left, y);
    cairo_line_to(cr, a.right, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, a.left - 6, y);
    cairo_line_to(cr, a.left, y);
    cairo_stroke(cr);
    text(cr, a.left - 10, y, tickLabel(v), 1.0, 0.5, 14);
  }
  if (x_ticks) {
    for (double v : niceTicks(a.x0, a.x1, 8)) {
      const double x = std::round(a.px(v)) + 0.5;
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_move_to(cr, x, a.bottom);
      cairo_line_to(cr, x, a.bottom + 6);
      cairo_stroke(cr);
      text(cr, x, a.bottom + 10, tickLabel(v), 0.5, 0.0, 14);
    }
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.5);
  cairo_rectangle(cr, a.left, a.top, a.right - a.left, a.bottom - a.top);
  cairo_stroke(cr);
  text(cr, (a.left + a.right) / 2, 22, title, 0.5, 0.5, 18, true);
  text(cr, (a.left + a.right) / 2, kHeight - 18, xlabel, 0.5, 1.0, 15);
  text(cr, 22, (a.top + a.bottom) / 2, ylabel, 0.5, 0.0, 15, false, -std::numbers::pi / 2);
}

void legend(cairo_t* cr, double x, double y,
            const std::vector<std::pair<std::string, const double*>>& items,
            bool dashed_last = false, const std::string& dashed_label = "") {
  double yy = y;
  for (const auto& [label, rgb] : items) {
    setRgb(cr, rgb);
    cairo_set_line_width(cr, 3);
    cairo_move_to(cr, x, yy);
    cairo_line_to(cr, x + 28, yy);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, x + 36, yy, label, 0.0, 0.5, 14);
    yy += 22;
  }
  if (dashed_last) {
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    cairo_set_line_width(cr, 2);
    const double dash[] = {6, 4};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_move_to(cr, x, yy);
    cairo_line_to(cr, x + 28, yy);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, x + 36, yy, dashed_label, 0.0, 0.5, 14);
  }
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

std::pair<double, double> minMax(const std::vector<double>& a, const std::vector<double>& b) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto* v : {&a, &b}) {
    for (double x : *v) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  return {lo, hi};
}

void noData(cairo_t* cr, double x, double y) {
  cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
  text(cr, x, y, "no finished runs", 0.5, 0.5, 14);
}

}  // namespace

void drawBoxPlots(const std::vector<double>& context, const std::vector<double>& context_free,
                  const std::string& sample_label, const fs::path& png) {
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, kWidth, kHeight));
  Context cr(cairo_create(s.get()));
  background(cr.get());
  const auto [lo, hi] = minMax(context, context_free);
  Axes a = paddedRange(0, 2, lo, hi);
  a.left = 110;
  frame(cr.get(), a, "Box plots (Fig. 3 analog)", "", sample_label, false);
  const std::pair<const std::vector<double>*, const double*> systems[] = {
      {&context, kContextRgb}, {&context_free, kFreeRgb}};
  const char* names[] = {"context-based", "context-free"};
  for (int k = 0; k < 2; ++k) {
    const std::vector<double>& v = *systems[k].first;
    const double* rgb = systems[k].second;
    const double cx = a.px(0.5 + k);
    const double half = 80;
    text(cr.get(), cx, a.bottom + 12,
         std::string(names[k]) + " (n = " + std::to_string(v.size()) + ")", 0.5, 0.0, 15);
    if (v.empty()) {
      noData(cr.get(), cx, (a.top + a.bottom) / 2);
      continue;
    }
    const double q1 = quantile(v, 0.25), med = quantile(v, 0.5), q3 = quantile(v, 0.75);
    const double iqr = q3 - q1;
    double wlo = q1, whi = q3;
    for (double x : v) {
      if (x >= q1 - 1.5 * iqr) wlo = std::min(wlo, x);
      if (x <= q3 + 1.5 * iqr) whi = std::max(whi, x);
    }
    cairo_t* c = cr.get();
    setRgb(c, rgb, 0.25);
    cairo_rectangle(c, cx - half, a.py(q3), 2 * half, a.py(q1) - a.py(q3));
    cairo_fill_preserve(c);
    setRgb(c, rgb);
    cairo_set_line_width(c, 2);
    cairo_stroke(c);
    cairo_set_line_width(c, 3.5);
    cairo_move_to(c, cx - half, a.py(med));
    cairo_line_to(c, cx + half, a.py(med));
    cairo_stroke(c);
    cairo_set_line_width(c, 2);
    for (const auto& [from, to] : {std::pair{q3, whi}, std::pair{q1, wlo}}) {
      cairo_move_to(c, cx, a.py(from));
      cairo_line_to(c, cx, a.py(to));
      cairo_move_to(c, cx - half / 2, a.py(to));
      cairo_line_to(c, cx + half / 2, a.py(to));
      cairo_stroke(c);
    }
    for (double x : v) {
      if (x < wlo || x > whi) {
        cairo_arc(c, cx, a.py(x), 5, 0, 2 * std::numbers::pi);
        cairo_stroke(c);
      }
    }
    // Mean as a diamond.
    double m = 0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    cairo_move_to(c, cx, a.py(m) - 7);
    cairo_line_to(c, cx + 7, a.py(m));
    cairo_line_to(c, cx, a.py(m) + 7);
    cairo_line_to(c, cx - 7, a.py(m));
    cairo_close_path(c);
    cairo_set_source_rgb(c, 0, 0, 0);
    cairo_fill(c);
  }
  cairo_set_source_rgb(cr.get(), 0.25, 0.25, 0.25);
  text(cr.get(), a.right - 8, a.top + 8,
       "box: quartiles, bar: median, diamond: mean, whiskers: 1.5 IQR", 1.0, 0.0, 13);
  writePng(s.get(), png);
}

void drawNormalFits(const std::vector<double>& context, const std::vector<double>& context_free,
                    const std::string& sample_label, const fs::path& png) {
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, kWidth, kHeight));
  Context cr(cairo_create(s.get()));
  cairo_t* c = cr.get();
  background(c);
  struct Fit {
    const std::vector<double>* v;
    const double* rgb;
    double mean = 0, sd = 0;
    bool ok = false;
  };
  Fit fits[2] = {{&context, kContextRgb}, {&context_free, kFreeRgb}};
  double xlo = INFINITY, xhi = -INFINITY, peak = 0;
  for (Fit& f : fits) {
    const auto& v = *f.v;
    if (v.empty()) continue;
    for (double x : v) f.mean += x;
    f.mean /= static_cast<double>(v.size());
    double ss = 0;
    for (double x : v) ss += (x - f.mean) * (x - f.mean);
    if (v.size() >= 2) f.sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
    f.ok = f.sd > 0;
    for (double x : v) {
      xlo = std::min(xlo, x);
      xhi = std::max(xhi, x);
    }
    if (f.ok) {
      xlo = std::min(xlo, f.mean - 3 * f.sd);
      xhi = std::max(xhi, f.mean + 3 * f.sd);
      peak = std::max(peak, 1.0 / (f.sd * std::sqrt(2 * std::numbers::pi)));
    }
  }
  if (!std::isfinite(xlo)) {
    xlo = 0;
    xhi = 1;
  }
  if (!(xhi > xlo)) {
    xlo -= 1;
    xhi += 1;
  }
  if (peak <= 0) peak = 1.0 / (xhi - xlo);
  // Densities in 1 / (1000 m²) so the tick labels stay short.
  const double scale = 1000.0;
  Axes a{std::max(0.0, xlo), xhi, 0, peak * scale * 1.25};
  frame(c, a, "Samples and their normal fits (Fig. 3 analog)", sample_label,
        "density (per 1000 m²)", true);
  cairo_save(c);
  cairo_rectangle(c, a.left, a.top, a.right - a.left, a.bottom - a.top);
  cairo_clip(c);
  for (int k = 0; k < 2; ++k) {
    const Fit& f = fits[k];
    if (f.ok) {
      setRgb(c, f.rgb);
      cairo_set_line_width(c, 2.5);
      for (int i = 0; i <= 400; ++i) {
        const double x = a.x0 + (a.x1 - a.x0) * i / 400.0;
        const double z = (x - f.mean) / f.sd;
        const double d = std::exp(-0.5 * z * z) / (f.sd * std::sqrt(2 * std::numbers::pi)) * scale;
        if (i == 0) {
          cairo_move_to(c, a.px(x), a.py(d));
        } else {
          cairo_line_to(c, a.px(x), a.py(d));
        }
      }
      cairo_stroke(c);
    }
    // The samples as dots in a strip above the axis, one strip per system.
    // Dots closer than a dot's width are stacked upwards, so that equal values stay visible.
    std::vector<double> placed;
    for (double x : *f.v) {
      const double px = a.px(x);
      int level = 0;
      for (double q : placed) level += std::abs(q - px) < 11 ? 1 : 0;
      placed.push_back(px);
      const double y = a.bottom - 12 - 12 * level - 14 * k;
      setRgb(c, f.rgb, 0.75);
      cairo_arc(c, px, y, 5.5, 0, 2 * std::numbers::pi);
      cairo_fill(c);
    }
  }
  cairo_restore(c);
  auto label = [](const char* name, const Fit& f) {
    char buf[160];
    if (f.ok) {
      std::snprintf(buf, sizeof buf, "%s: n = %zu, mean %.0f, sd %.0f", name, f.v->size(), f.mean,
                    f.sd);
    } else {
      std::snprintf(buf, sizeof buf, "%s: n = %zu (no fit)", name, f.v->size());
    }
    return std::string(buf);
  };
  legend(
      c, a.left + 16, a.top + 18,
      {{label("context-based", fits[0]), kContextRgb}, {label("context-free", fits[1]), kFreeRgb}});
  writePng(s.get(), png);
}

void drawTimelines(const ExperimentData& data, const fs::path& png) {
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, kWidth, kHeight));
  Context cr(cairo_create(s.get()));
  cairo_t* c = cr.get();
  background(c);
  double tmax = data.settings.duration_s > 0 ? data.settings.duration_s : 1.0, amax = 0;
  for (const auto* runs : {&data.context, &data.context_free}) {
    for (const RunRecord& r : *runs) {
      for (const auto& [t, m2] : r.explored_timeline) {
        tmax = std::max(tmax, t);
        amax = std::max(amax, m2);
      }
    }
  }
  Axes a = paddedRange(0, tmax, 0, amax > 0 ? amax : 1.0);
  a.y0 = 0;
  frame(c, a, "Explored area over time, every run", "simulated time (s)", "explored area (m²)",
        true);
  const bool any = !data.context.empty() || !data.context_free.empty();
  for (const auto& [runs, rgb] :
       {std::pair{&data.context_free, kFreeRgb}, std::pair{&data.context, kContextRgb}}) {
    for (const RunRecord& r : *runs) {
      if (r.explored_timeline.empty()) continue;
      setRgb(c, rgb, 0.8);
      cairo_set_line_width(c, 1.8);
      const double dash[] = {7, 4};
      if (r.stalled) cairo_set_dash(c, dash, 2, 0);
      bool first = true;
      for (const auto& [t, m2] : r.explored_timeline) {
        if (first) {
          cairo_move_to(c, a.px(t), a.py(m2));
        } else {
          cairo_line_to(c, a.px(t), a.py(m2));
        }
        first = false;
      }
      cairo_stroke(c);
      cairo_set_dash(c, nullptr, 0, 0);
      if (r.stalled) {
        // A cross at the time to live, on the area reached then.
        double area = r.explored_timeline.front().second;
        for (const auto& [t, m2] : r.explored_timeline) {
          if (t <= r.time_to_live_s + 1e-9) area = m2;
        }
        const double x = a.px(std::min(r.time_to_live_s, tmax)), y = a.py(area);
        setRgb(c, rgb);
        cairo_set_line_width(c, 2.5);
        cairo_move_to(c, x - 6, y - 6);
        cairo_line_to(c, x + 6, y + 6);
        cairo_move_to(c, x - 6, y + 6);
        cairo_line_to(c, x + 6, y - 6);
        cairo_stroke(c);
      }
    }
  }
  if (!any) noData(c, (a.left + a.right) / 2, (a.top + a.bottom) / 2);
  legend(c, a.left + 16, a.top + 18,
         {{"context-based (" + std::to_string(data.context.size()) + " runs)", kContextRgb},
          {"context-free (" + std::to_string(data.context_free.size()) + " runs)", kFreeRgb}},
         true, "ended in an unsolvable stall (x: time to live)");
  writePng(s.get(), png);
}

void drawWorldEffects(const std::vector<WorldRow>& rows, const std::string& sample_label,
                      const fs::path& png) {
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, kWidth, kHeight));
  Context cr(cairo_create(s.get()));
  cairo_t* c = cr.get();
  background(c);
  std::vector<WorldRow> sorted = rows;
  std::sort(sorted.begin(), sorted.end(),
            [](const WorldRow& a, const WorldRow& b) { return a.mean_diff < b.mean_diff; });
  double lo = 0.0, hi = 0.0, sum = 0.0;
  for (const WorldRow& w : sorted) {
    lo = std::min(lo, w.mean_diff);
    hi = std::max(hi, w.mean_diff);
    sum += w.mean_diff;
  }
  Axes a{0.0, static_cast<double>(std::max<std::size_t>(1, sorted.size())) + 1.0, lo, hi};
  const double pad = std::max(1.0, (hi - lo) * 0.08);
  a.y0 = lo - pad;
  a.y1 = hi + pad;
  frame(c, a, "Effect per world: C − NC, " + sample_label,
        "world (its seed), in order of the difference", "C − NC (m²)", false);
  // The zero line and the mean over worlds.
  cairo_set_source_rgb(c, 0, 0, 0);
  cairo_set_line_width(c, 1.2);
  cairo_move_to(c, a.left, a.py(0.0));
  cairo_line_to(c, a.right, a.py(0.0));
  cairo_stroke(c);
  if (!sorted.empty()) {
    const double m = sum / sorted.size();
    setRgb(c, kContextRgb, 0.7);
    const double dash[] = {7, 4};
    cairo_set_dash(c, dash, 2, 0);
    cairo_move_to(c, a.left, a.py(m));
    cairo_line_to(c, a.right, a.py(m));
    cairo_stroke(c);
    cairo_set_dash(c, nullptr, 0, 0);
    text(c, a.right - 6, a.py(m) - 4, "mean over worlds " + tickLabel(std::round(m)) + " m²", 1.0,
         1.0, 13);
  }
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    const double x = a.px(k + 1.0), y = a.py(sorted[k].mean_diff);
    setRgb(c, sorted[k].mean_diff >= 0 ? kContextRgb : kFreeRgb);
    cairo_arc(c, x, y, 5, 0, 2 * std::numbers::pi);
    cairo_fill(c);
    if (sorted.size() <= 40) {
      cairo_set_source_rgb(c, 0.25, 0.25, 0.25);
      text(c, x, a.bottom + 8, sorted[k].world.substr(sorted[k].world.find('-') + 1), 0.5, 0.0,
           sorted.size() <= 20 ? 12 : 9);
    }
  }
  if (sorted.empty()) noData(c, (a.left + a.right) / 2, (a.top + a.bottom) / 2);
  writePng(s.get(), png);
}

void drawTornado(const std::vector<TornadoRow>& rows, const std::optional<double>& documented,
                 const std::string& factor, const fs::path& png) {
  std::vector<TornadoRow> sorted = rows;
  const double d0 = documented.value_or(0.0);
  const auto reach = [d0](const TornadoRow& r) {
    return std::max(r.up ? std::fabs(*r.up - d0) : 0.0, r.down ? std::fabs(*r.down - d0) : 0.0);
  };
  std::stable_sort(sorted.begin(), sorted.end(),
                   [&](const TornadoRow& a, const TornadoRow& b) { return reach(a) > reach(b); });
  const int row_h = 22;
  const int height = std::max(kHeight, 120 + row_h * static_cast<int>(sorted.size()));
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, kWidth, height));
  Context cr(cairo_create(s.get()));
  cairo_t* c = cr.get();
  background(c);
  double lo = std::min(0.0, d0), hi = std::max(0.0, d0);
  for (const TornadoRow& r : sorted) {
    for (const auto& ci : {r.up_ci, r.down_ci}) {
      if (!ci) continue;
      lo = std::min(lo, ci->first);
      hi = std::max(hi, ci->second);
    }
    for (const auto& v : {r.up, r.down}) {
      if (!v) continue;
      lo = std::min(lo, *v);
      hi = std::max(hi, *v);
    }
  }
  const double pad = std::max(0.02, (hi - lo) * 0.05);
  const double left = 270, right = kWidth - 30, top = 60, bottom = height - 60;
  const auto px = [&](double x) {
    return left + (x - (lo - pad)) / (hi - lo + 2 * pad) * (right - left);
  };
  cairo_set_source_rgb(c, 0, 0, 0);
  text(c, kWidth / 2.0, 22,
       "Area effect (C − NC) / NC with each constant × " + factor + " and / " + factor, 0.5, 0.5,
       17, true);
  // Grid, ticks in percent.
  cairo_set_line_width(c, 1);
  for (double v : niceTicks(lo - pad, hi + pad, 8)) {
    const double x = std::round(px(v)) + 0.5;
    cairo_set_source_rgb(c, 0.88, 0.88, 0.88);
    cairo_move_to(c, x, top);
    cairo_line_to(c, x, bottom);
    cairo_stroke(c);
    cairo_set_source_rgb(c, 0, 0, 0);
    text(c, x, bottom + 8, tickLabel(std::round(v * 1000.0) / 10.0) + " %", 0.5, 0.0, 13);
  }
  cairo_set_source_rgb(c, 0, 0, 0);
  cairo_set_line_width(c, 1.5);
  cairo_move_to(c, px(0.0), top);
  cairo_line_to(c, px(0.0), bottom);
  cairo_stroke(c);
  if (documented) {
    cairo_set_source_rgb(c, 0.3, 0.3, 0.3);
    const double dash[] = {6, 4};
    cairo_set_dash(c, dash, 2, 0);
    cairo_move_to(c, px(d0), top);
    cairo_line_to(c, px(d0), bottom);
    cairo_stroke(c);
    cairo_set_dash(c, nullptr, 0, 0);
    text(c, px(d0) + 4, top - 4, "documented constants", 0.0, 1.0, 12);
  }
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    const TornadoRow& r = sorted[k];
    const double y = top + row_h * (k + 0.5);
    cairo_set_source_rgb(c, 0, 0, 0);
    text(c, left - 10, y, r.label, 1.0, 0.5, 12);
    for (const auto& [v, ci, rgb, dy] : {std::tuple{r.up, r.up_ci, kContextRgb, -4.0},
                                         std::tuple{r.down, r.down_ci, kFreeRgb, 4.0}}) {
      if (!v) continue;
      setRgb(c, rgb);
      if (ci) {
        cairo_set_line_width(c, 1.5);
        cairo_move_to(c, px(ci->first), y + dy);
        cairo_line_to(c, px(ci->second), y + dy);
        cairo_stroke(c);
      }
      cairo_arc(c, px(*v), y + dy, 4, 0, 2 * std::numbers::pi);
      cairo_fill(c);
    }
  }
  if (sorted.empty()) noData(c, (left + right) / 2, (top + bottom) / 2);
  legend(c, right - 90, bottom + 38, {{"× " + factor, kContextRgb}});
  legend(c, right - 200, bottom + 38, {{"/ " + factor, kFreeRgb}});
  writePng(s.get(), png);
}

void drawMapsSideBySide(const fs::path& left_png, const std::string& left_caption,
                        const fs::path& right_png, const std::string& right_caption,
                        const fs::path& png) {
  auto load = [](const fs::path& p) {
    Surface img(cairo_image_surface_create_from_png(p.c_str()));
    if (cairo_surface_status(img.get()) != CAIRO_STATUS_SUCCESS) {
      throw InputError(p.string(), 0,
                       std::string("cannot read PNG: ") +
                           cairo_status_to_string(cairo_surface_status(img.get())));
    }
    return img;
  };
  const Surface l = load(left_png);
  const Surface r = load(right_png);
  const double panel_h = 700, caption_h = 40, gap = 20;
  auto scaled_w = [&](cairo_surface_t* img) {
    return panel_h * cairo_image_surface_get_width(img) /
           std::max(1, cairo_image_surface_get_height(img));
  };
  const double wl = scaled_w(l.get()), wr = scaled_w(r.get());
  const int width = static_cast<int>(std::ceil(wl + wr + 3 * gap));
  const int height = static_cast<int>(std::ceil(panel_h + caption_h + 2 * gap));
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height));
  Context cr(cairo_create(s.get()));
  cairo_t* c = cr.get();
  background(c);
  double x = gap;
  for (const auto& [img, caption, w, rgb] : {std::tuple{l.get(), &left_caption, wl, kContextRgb},
                                             std::tuple{r.get(), &right_caption, wr, kFreeRgb}}) {
    setRgb(c, rgb);
    text(c, x + w / 2, gap + caption_h / 2, *caption, 0.5, 0.5, 20, true);
    cairo_save(c);
    cairo_translate(c, x, gap + caption_h);
    const double k = panel_h / cairo_image_surface_get_height(img);
    cairo_scale(c, k, k);
    cairo_set_source_surface(c, img, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(c), CAIRO_FILTER_GOOD);
    cairo_paint(c);
    cairo_restore(c);
    cairo_set_line_width(c, 2);
    cairo_rectangle(c, x, gap + caption_h, w, panel_h);
    cairo_stroke(c);
    x += w + gap;
  }
  writePng(s.get(), png);
}

}  // namespace ctxsar::experiment
