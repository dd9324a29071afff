#pragma once
/// @file
/// The parameter timeline of a mission (docs/mission.md, "Pictures"): each parameter's value over
/// time, read from decisions.jsonl, with rule reloads, failed cycles and stalls marked. Drawn
/// with cairo.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace ctxsar::mission {

/// One value of a parameter from t_s on (until the next step or the end).
struct TimelineStep {
  double t_s = 0.0;
  std::string value;  ///< the symbol, e.g. "highSpeed"
  std::string rule;   ///< "file:line" of the deciding rule, "default", or "" (the value before
                      ///< the first change)
};

/// One parameter's lane.
struct TimelineLane {
  std::string param;
  /// Every value the parameter took, bottom to top: ordered low → high when every name reads as
  /// a level (null/low/medium/high, false/off → true/on), else in order of first appearance.
  std::vector<std::string> levels;
  std::vector<TimelineStep> steps;  ///< in time order; the first may be the old value at t = 0
};

/// A rule reload ({"type": "reload", ...}).
struct TimelineReload {
  double t_s = 0.0;
  bool ok = false;
  std::string file;
  std::string error;
};

/// What decisions.jsonl says.
struct ParameterTimeline {
  std::vector<TimelineLane> lanes;  ///< in order of each parameter's first appearance
  std::vector<TimelineReload> reloads;
  std::vector<double> cycle_errors_s;  ///< times of failed cycles
  double last_time_s = 0.0;            ///< the latest time of any line
};

/// Reads decisions.jsonl: one JSON object per line, {"type": "change", "t", "param", "old"
/// (string or null), "new", "rule"}, {"type": "cycle_error", "t", "error"} and {"type":
/// "reload", "t", "ok", "file", "error"}; blank lines and lines of another "type" are skipped.
/// A change whose "old" is a string starts its lane with that value at t = 0. Throws
/// ctxsar::InputError(file, line, what was expected) on a line that is not a JSON object, lacks
/// "type", or has a missing or ill-typed key, a non-finite or negative time; InputError(file, 0)
/// when the file cannot be read.
ParameterTimeline readParameterTimeline(const std::filesystem::path& decisions_jsonl);

/// Optional marks the log does not hold.
struct TimelineMarks {
  std::vector<double> stall_onsets_s;  ///< when stalls began (s)
  /// The mission's duration (s): the last values extend to it. 0 (or less than the log's last
  /// time) ends the picture at the latest time seen.
  double end_time_s = 0.0;
  std::string title;    ///< top line; "" gives "parameters over time: <file name>"
  int width_px = 1600;  ///< the image's width (pixels, >= 400)
};

/// Where things land in the timeline picture.
struct TimelineLayout {
  int width_px = 0;
  int height_px = 0;
  int plot_left_px = 0;   ///< image column of t = 0
  int plot_right_px = 0;  ///< image column of t = end_time_s
  double end_time_s = 0.0;
  std::vector<int> lane_top_px;     ///< per lane, the image row of its top edge
  std::vector<int> lane_bottom_px;  ///< per lane, the image row of its bottom edge
  /// Image column (pixels, continuous) of time t (s).
  double column(double t_s) const {
    return plot_left_px + (plot_right_px - plot_left_px) * (t_s / end_time_s);
  }
  /// Image row of the centre of level `level` (index into TimelineLane::levels) in lane `lane`.
  double levelRow(const ParameterTimeline& timeline, std::size_t lane, std::size_t level) const;
};

/// The layout writeParameterTimeline uses. Throws ctxsar::LogicError when marks.width_px < 400.
TimelineLayout parameterTimelineLayout(const ParameterTimeline& timeline,
                                       const TimelineMarks& marks = {});

/// Draws `timeline` as a PNG: one lane per parameter, its value a step line over the lane's
/// levels (level names at the lane's left), reloads as full-height vertical lines (green ok, red
/// failed), stall onsets as orange vertical lines, failed cycles as red ticks in the events strip
/// above the time axis. Throws ctxsar::InputError(png, 0, ...) when the file cannot be written,
/// ctxsar::LogicError as parameterTimelineLayout. Thread-safe (no shared state).
void writeParameterTimeline(const ParameterTimeline& timeline, const std::filesystem::path& png,
                            const TimelineMarks& marks = {});

/// readParameterTimeline(decisions_jsonl) drawn into `png` (the title names the file when
/// marks.title is empty). Throws as both.
void writeParameterTimeline(const std::filesystem::path& decisions_jsonl,
                            const std::filesystem::path& png, const TimelineMarks& marks = {});

}  // namespace ctxsar::mission
