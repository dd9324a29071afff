// The parameter timeline (docs/mission.md, "Pictures"): decisions.jsonl read with nlohmann json,
// drawn with cairo.
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctxsar/core/error.hpp>
#include "png_writer.hpp"
#include "sans_font.hpp"
#include <ctxsar/mission/parameter_timeline.hpp>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace ctxsar::mission {
namespace {

using nlohmann::json;

// ---- reading ----

class LineReader {
 public:
  LineReader(std::string file, int line, const json& j)
      : file_(std::move(file)), line_(line), j_(j) {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError(file_, line_, what); }

  double time() const {
    const auto it = j_.find("t");
    if (it == j_.end() || !it->is_number())
      fail("expected a number \"t\" (seconds since the mission's start)");
    const double t = it->get<double>();
    if (!std::isfinite(t) || t < 0.0)
      fail("expected a finite, non-negative \"t\", got " + it->dump());
    return t;
  }
  std::string string(const char* key) const {
    const auto it = j_.find(key);
    if (it == j_.end() || !it->is_string()) fail(std::string("expected a string \"") + key + "\"");
    return it->get<std::string>();
  }
  /// A string, or nullopt when the key is missing or null; anything else is an error.
  std::optional<std::string> optionalString(const char* key) const {
    const auto it = j_.find(key);
    if (it == j_.end() || it->is_null()) return std::nullopt;
    if (!it->is_string()) fail(std::string("expected \"") + key + "\" to be a string or null");
    return it->get<std::string>();
  }
  bool boolean(const char* key) const {
    const auto it = j_.find(key);
    if (it == j_.end() || !it->is_boolean())
      fail(std::string("expected a boolean \"") + key + "\"");
    return it->get<bool>();
  }

 private:
  std::string file_;
  int line_;
  const json& j_;
};

/// The rank of a value name read as a level, or -1 when it does not read as one.
int levelRank(const std::string& name) {
  std::string s;
  for (char c : name) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  auto starts = [&](const char* p) { return s.rfind(p, 0) == 0; };
  if (s == "false" || s == "off") return 0;
  if (s == "true" || s == "on") return 1;
  if (starts("null") || starts("none") || starts("zero")) return 0;
  if (starts("low")) return 1;
  if (starts("med") || starts("mid")) return 2;
  if (starts("high")) return 3;
  return -1;
}

void orderLevels(std::vector<std::string>& levels) {
  if (std::all_of(levels.begin(), levels.end(),
                  [](const std::string& l) { return levelRank(l) >= 0; }))
    std::stable_sort(levels.begin(), levels.end(), [](const std::string& a, const std::string& b) {
      return levelRank(a) < levelRank(b);
    });
}

// ---- drawing ----

constexpr int kTitleHeightPx = 36;
constexpr int kLabelColumnPx = 250;
constexpr int kRightMarginPx = 30;
constexpr int kLaneNamePx = 18;
constexpr int kLevelPx = 18;
constexpr int kLanePadPx = 10;
constexpr int kEventRowPx = 16;
constexpr int kEventRows = 3;  // reloads, stalls, cycle errors
constexpr int kAxisPx = 34;
constexpr int kLegendPx = 28;

struct Rgb {
  double r, g, b;
};
constexpr Rgb kLanePalette[] = {{0.0, 0.3, 0.85}, {0.75, 0.2, 0.0},  {0.0, 0.55, 0.3},
                                {0.55, 0.0, 0.6}, {0.1, 0.45, 0.55}, {0.6, 0.45, 0.0}};
constexpr Rgb kReloadOk{0.0, 0.65, 0.0};
constexpr Rgb kReloadFailed{0.85, 0.0, 0.0};
constexpr Rgb kStall{1.0, 0.5, 0.0};
constexpr Rgb kError{0.85, 0.0, 0.0};

void setColour(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

void font(cairo_t* cr, double size, bool bold = false) { selectSansFont(cr, size, bold); }

double textWidth(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

void text(cairo_t* cr, double x, double y, const std::string& s) {
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

/// Text whose right end is at x, shortened with "…" to fit `max_width`.
void textRight(cairo_t* cr, double x, double y, std::string s, double max_width) {
  if (textWidth(cr, s) > max_width) {
    while (!s.empty() && textWidth(cr, s + "...") > max_width) s.pop_back();
    s += "...";
  }
  text(cr, x - textWidth(cr, s), y, s);
}

/// A tick step (1, 2 or 5 × 10^k s) giving about `ticks` ticks over `span_s`.
double tickStep(double span_s, int ticks) {
  const double raw = span_s / std::max(1, ticks);
  const double k = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * k >= raw) return m * k;
  return 10.0 * k;
}

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", t);
  return buf;
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

int laneHeightPx(const TimelineLane& lane) {
  return kLaneNamePx + static_cast<int>(lane.levels.size()) * kLevelPx + kLanePadPx;
}

}  // namespace

ParameterTimeline readParameterTimeline(const std::filesystem::path& decisions_jsonl) {
  const std::string file = decisions_jsonl.string();
  std::ifstream in(decisions_jsonl, std::ios::binary);
  if (!in) throw InputError(file, 0, "cannot read the decisions log (expected a readable file)");
  ParameterTimeline out;
  std::map<std::string, std::size_t> lane_of;
  std::string text;
  int n = 0;
  while (std::getline(in, text)) {
    ++n;
    if (std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c) != 0; }))
      continue;
    json j;
    try {
      j = json::parse(text);
    } catch (const json::parse_error& e) {
      throw InputError(file, n, std::string("expected one JSON object per line: ") + e.what());
    }
    if (!j.is_object()) throw InputError(file, n, "expected a JSON object, got " + j.dump());
    const LineReader r(file, n, j);
    const std::string type = r.string("type");
    if (type == "change") {
      const double t = r.time();
      const std::string param = r.string("param");
      if (param.empty()) r.fail("expected a non-empty \"param\"");
      const std::optional<std::string> old = r.optionalString("old");
      const std::string value = r.string("new");
      const std::string rule = r.optionalString("rule").value_or("");
      auto [it, fresh] = lane_of.try_emplace(param, out.lanes.size());
      if (fresh) {
        out.lanes.push_back(TimelineLane{param, {}, {}});
        if (old) out.lanes.back().steps.push_back({0.0, *old, ""});
      }
      TimelineLane& lane = out.lanes[it->second];
      for (const std::string* v : {old ? &*old : nullptr, &value})
        if (v && std::find(lane.levels.begin(), lane.levels.end(), *v) == lane.levels.end())
          lane.levels.push_back(*v);
      lane.steps.push_back({t, value, rule});
      out.last_time_s = std::max(out.last_time_s, t);
    } else if (type == "cycle_error") {
      const double t = r.time();
      r.optionalString("error");  // checked, not drawn
      out.cycle_errors_s.push_back(t);
      out.last_time_s = std::max(out.last_time_s, t);
    } else if (type == "reload") {
      TimelineReload reload;
      reload.t_s = r.time();
      reload.ok = r.boolean("ok");
      reload.file = r.optionalString("file").value_or("");
      reload.error = r.optionalString("error").value_or("");
      out.reloads.push_back(reload);
      out.last_time_s = std::max(out.last_time_s, reload.t_s);
    }  // other types: a later writer's lines, not this picture's business
  }
  if (in.bad()) throw InputError(file, n, "read error");
  for (auto& lane : out.lanes) {
    std::stable_sort(lane.steps.begin(), lane.steps.end(),
                     [](const TimelineStep& a, const TimelineStep& b) { return a.t_s < b.t_s; });
    orderLevels(lane.levels);
  }
  return out;
}

double TimelineLayout::levelRow(const ParameterTimeline& timeline, std::size_t lane,
                                std::size_t level) const {
  if (level >= timeline.lanes.at(lane).levels.size())
    throw LogicError("TimelineLayout::levelRow: lane " + std::to_string(lane) + " has no level " +
                     std::to_string(level));
  // Level 0 at the bottom of the lane.
  return lane_bottom_px.at(lane) - kLanePadPx / 2.0 - (level + 0.5) * kLevelPx;
}

TimelineLayout parameterTimelineLayout(const ParameterTimeline& timeline,
                                       const TimelineMarks& marks) {
  if (marks.width_px < 400)
    throw LogicError("writeParameterTimeline: width_px must be at least 400, got " +
                     std::to_string(marks.width_px));
  TimelineLayout L;
  L.width_px = marks.width_px;
  L.plot_left_px = kLabelColumnPx;
  L.plot_right_px = marks.width_px - kRightMarginPx;
  double end = std::max(marks.end_time_s, timeline.last_time_s);
  for (double s : marks.stall_onsets_s)
    if (std::isfinite(s)) end = std::max(end, s);
  L.end_time_s = end > 0.0 ? end : 1.0;
  int y = kTitleHeightPx;
  for (const auto& lane : timeline.lanes) {
    L.lane_top_px.push_back(y);
    y += laneHeightPx(lane);
    L.lane_bottom_px.push_back(y);
  }
  if (timeline.lanes.empty()) y += 2 * kLevelPx;  // room for "no parameter changed"
  L.height_px = y + kEventRows * kEventRowPx + kAxisPx + kLegendPx;
  return L;
}

void writeParameterTimeline(const ParameterTimeline& tl, const std::filesystem::path& png,
                            const TimelineMarks& marks) {
  const TimelineLayout L = parameterTimelineLayout(tl, marks);
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, L.width_px, L.height_px));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw RuntimeError("writeParameterTimeline: cannot create a " + std::to_string(L.width_px) +
                       " x " + std::to_string(L.height_px) + " image");
  std::unique_ptr<cairo_t, ContextDeleter> owner(cairo_create(surface.get()));
  cairo_t* cr = owner.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  const int lanes_bottom =
      L.lane_bottom_px.empty() ? kTitleHeightPx + 2 * kLevelPx : L.lane_bottom_px.back();
  const int events_top = lanes_bottom;
  const int axis_y = events_top + kEventRows * kEventRowPx;
  const double left = L.plot_left_px, right = L.plot_right_px;

  // Title.
  cairo_set_source_rgb(cr, 0, 0, 0);
  font(cr, 17.0, true);
  text(cr, 10, kTitleHeightPx - 12,
       marks.title.empty() ? std::string("parameters over time") : marks.title);

  // Lanes: alternating background, the name, the level names and guide lines.
  for (std::size_t i = 0; i < tl.lanes.size(); ++i) {
    const auto& lane = tl.lanes[i];
    const Rgb colour = kLanePalette[i % std::size(kLanePalette)];
    if (i % 2 == 0) {
      cairo_set_source_rgb(cr, 0.95, 0.95, 0.97);
      cairo_rectangle(cr, 0, L.lane_top_px[i], L.width_px, L.lane_bottom_px[i] - L.lane_top_px[i]);
      cairo_fill(cr);
    }
    setColour(cr, colour);
    font(cr, 13.0, true);
    text(cr, 10, L.lane_top_px[i] + kLaneNamePx - 4, lane.param);
    font(cr, 12.0);
    for (std::size_t k = 0; k < lane.levels.size(); ++k) {
      const double y = L.levelRow(tl, i, k);
      cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
      textRight(cr, left - 8, y + 4, lane.levels[k], kLabelColumnPx - 30);
      cairo_set_source_rgb(cr, 0.82, 0.82, 0.85);
      cairo_set_line_width(cr, 1.0);
      const double dash[] = {2.0, 3.0};
      cairo_set_dash(cr, dash, 2, 0.0);
      cairo_move_to(cr, left, std::floor(y) + 0.5);
      cairo_line_to(cr, right, std::floor(y) + 0.5);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
    }
  }
  if (tl.lanes.empty()) {
    cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
    font(cr, 13.0);
    text(cr, left, kTitleHeightPx + kLevelPx + 4, "no parameter changed");
  }

  // Stall onsets and reloads: vertical lines over the lanes and their strip rows.
  const double lanes_top = kTitleHeightPx;
  auto vline = [&](double t, Rgb c, double alpha, double width, int row) {
    const double x = std::round(L.column(t)) + 0.5;
    setColour(cr, c, alpha);
    cairo_set_line_width(cr, width);
    cairo_move_to(cr, x, lanes_top);
    cairo_line_to(cr, x, lanes_bottom);
    cairo_stroke(cr);
    setColour(cr, c);
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, x, events_top + row * kEventRowPx + 3);
    cairo_line_to(cr, x, events_top + (row + 1) * kEventRowPx - 3);
    cairo_stroke(cr);
  };
  for (double s : marks.stall_onsets_s)
    if (std::isfinite(s)) vline(s, kStall, 0.45, 2.0, 1);
  for (const auto& r : tl.reloads) vline(r.t_s, r.ok ? kReloadOk : kReloadFailed, 0.85, 1.5, 0);
  // Failed cycles: red ticks in their strip row.
  setColour(cr, kError);
  cairo_set_line_width(cr, 1.5);
  for (double t : tl.cycle_errors_s) {
    const double x = std::round(L.column(t)) + 0.5;
    cairo_move_to(cr, x, events_top + 2 * kEventRowPx + 3);
    cairo_line_to(cr, x, events_top + 3 * kEventRowPx - 3);
  }
  cairo_stroke(cr);
  font(cr, 11.0);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  const char* row_names[kEventRows] = {"reloads", "stall onsets", "failed cycles"};
  for (int k = 0; k < kEventRows; ++k)
    textRight(cr, left - 8, events_top + (k + 1) * kEventRowPx - 4,
              row_names[k] + std::string(" (") +
                  std::to_string(k == 0   ? tl.reloads.size()
                                 : k == 1 ? marks.stall_onsets_s.size()
                                          : tl.cycle_errors_s.size()) +
                  ")",
              kLabelColumnPx - 30);

  // The values: a step line per lane.
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  for (std::size_t i = 0; i < tl.lanes.size(); ++i) {
    const auto& lane = tl.lanes[i];
    if (lane.steps.empty()) continue;
    auto rowOf = [&](const std::string& v) {
      const auto k = std::find(lane.levels.begin(), lane.levels.end(), v) - lane.levels.begin();
      return L.levelRow(tl, i, static_cast<std::size_t>(k));
    };
    setColour(cr, kLanePalette[i % std::size(kLanePalette)]);
    cairo_set_line_width(cr, 2.5);
    cairo_move_to(cr, L.column(lane.steps[0].t_s), rowOf(lane.steps[0].value));
    for (std::size_t s = 1; s < lane.steps.size(); ++s) {
      const double x = L.column(lane.steps[s].t_s);
      cairo_line_to(cr, x, rowOf(lane.steps[s - 1].value));
      cairo_line_to(cr, x, rowOf(lane.steps[s].value));
    }
    cairo_line_to(cr, right, rowOf(lane.steps.back().value));
    cairo_stroke(cr);
  }

  // Time axis.
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_move_to(cr, left, axis_y + 0.5);
  cairo_line_to(cr, right, axis_y + 0.5);
  cairo_stroke(cr);
  const double step = tickStep(L.end_time_s, std::max(2, static_cast<int>((right - left) / 110)));
  font(cr, 11.0);
  for (int k = 0;; ++k) {
    const double t = k * step;
    if (t > L.end_time_s * (1 + 1e-9)) break;
    const double x = std::round(L.column(t)) + 0.5;
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x, axis_y);
    cairo_line_to(cr, x, axis_y + 5);
    cairo_stroke(cr);
    const std::string label = seconds(t);
    text(cr, x - textWidth(cr, label) / 2, axis_y + 18, label);
  }
  {
    const std::string end = "end " + seconds(std::round(L.end_time_s * 10) / 10);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    text(cr, right - textWidth(cr, end), axis_y + 31, end);
  }

  // Legend (one row under the axis).
  double x = left;
  const double ly = axis_y + kAxisPx + kLegendPx / 2.0;
  font(cr, 12.0);
  auto item = [&](Rgb c, double alpha, const std::string& label) {
    setColour(cr, c, alpha);
    cairo_set_line_width(cr, 2.5);
    cairo_move_to(cr, x + 0.5, ly - 8);
    cairo_line_to(cr, x + 0.5, ly + 6);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    text(cr, x + 8, ly + 4, label);
    x += 8 + textWidth(cr, label) + 24;
  };
  item(kReloadOk, 1.0, "rules reloaded");
  item(kReloadFailed, 1.0, "reload failed (old rules kept)");
  item(kStall, 0.7, "stall onset");
  item(kError, 1.0, "failed context cycle (decisions unchanged)");

  owner.reset();
  if (!writeRgb24Png(surface.get(), png))
    throw InputError(png.string(), 0,
                     "cannot write the parameter timeline (expected a writable file path)");
}

void writeParameterTimeline(const std::filesystem::path& decisions_jsonl,
                            const std::filesystem::path& png, const TimelineMarks& marks) {
  const ParameterTimeline tl = readParameterTimeline(decisions_jsonl);
  TimelineMarks m = marks;
  if (m.title.empty()) m.title = "parameters over time: " + decisions_jsonl.filename().string();
  writeParameterTimeline(tl, png, m);
}

}  // namespace ctxsar::mission
