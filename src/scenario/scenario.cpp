#include <algorithm>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/scenario/grid_world.hpp>
#include <ctxsar/scenario/scenario.hpp>
#include <set>
#include <sstream>

#include "world/yaml_util.hpp"

namespace ctxsar::scenario {

namespace fs = std::filesystem;
namespace wd = world::detail;

namespace {

const std::vector<std::string> kOps = {"==", "!=", "<", "<=", ">", ">="};

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string num(double v) { return wd::formatNumber(v); }

double nonNegative(const wd::YamlDoc& doc, const YAML::Node& n, const std::string& what) {
  const double v = wd::asFinite(doc, n, what);
  if (v < 0.0) doc.fail(n, what + " must be >= 0, got " + num(v));
  return v;
}

double positive(const wd::YamlDoc& doc, const YAML::Node& n, const std::string& what) {
  const double v = wd::asFinite(doc, n, what);
  if (!(v > 0.0)) doc.fail(n, what + " must be > 0, got " + num(v));
  return v;
}

/// Rows of a layer; `chars` the allowed characters.
std::vector<std::string> readRows(const wd::YamlDoc& doc, const YAML::Node& n,
                                  const std::string& what, std::string_view chars) {
  if (!n.IsSequence() || n.size() == 0)
    doc.fail(n, what + " must be a list of rows (quoted strings, the top row first)");
  std::vector<std::string> rows;
  for (const auto& r : n) {
    const std::string row = wd::asString(doc, r, what + " row");
    if (row.empty()) doc.fail(r, what + ": an empty row");
    const auto bad = row.find_first_not_of(chars);
    if (bad != std::string::npos)
      doc.fail(r, what + ": unknown character '" + row.substr(bad, 1) + "' at column " +
                      std::to_string(bad + 1) + "; expected one of \"" + std::string(chars) +
                      "\" (docs/scenarios.md, the grid legend)");
    if (!rows.empty() && row.size() != rows[0].size())
      doc.fail(r, what + ": this row has " + std::to_string(row.size()) +
                      " characters, the first has " + std::to_string(rows[0].size()) +
                      "; every row must be as long");
    rows.push_back(row);
  }
  return rows;
}

/// An a priori layer: rows as big as the grid, or one zone letter for the whole grid.
std::vector<std::string> readZones(const wd::YamlDoc& doc, const YAML::Node& n,
                                   const std::string& what, std::size_t rows, std::size_t cols) {
  if (!n.IsDefined() || n.IsNull()) return std::vector<std::string>(rows, std::string(cols, 'e'));
  if (n.IsScalar()) {
    const std::string z = n.Scalar();
    if (z.size() != 1 || kGridZoneChars.find(z[0]) == std::string_view::npos)
      doc.fail(n, what +
                      " must be rows of e m h ? or one of these letters for the whole grid, "
                      "got '" +
                      z + "'");
    return std::vector<std::string>(rows, std::string(cols, z[0]));
  }
  auto zones = readRows(doc, n, what, kGridZoneChars);
  if (zones.size() != rows || zones[0].size() != cols)
    doc.fail(n, what + " is " + std::to_string(zones[0].size()) + " x " +
                    std::to_string(zones.size()) + " cells, the grid's rows are " +
                    std::to_string(cols) + " x " + std::to_string(rows) + "; they must match");
  return zones;
}

GridSpec readGrid(const wd::YamlDoc& doc, const YAML::Node& n) {
  wd::requireMap(doc, n, "'grid'");
  wd::rejectUnknownKeys(doc, n, {"cell_m", "rows", "mobility", "victims", "comm_range_m"},
                        "'grid'");
  GridSpec g;
  if (n["cell_m"]) {
    g.cell_m = wd::asFinite(doc, n["cell_m"], "'cell_m'");
    if (!(g.cell_m >= 0.2 && g.cell_m <= 5.0))
      doc.fail(n["cell_m"], "'cell_m' must be in [0.2, 5] m, got " + num(g.cell_m));
  }
  if (n["comm_range_m"]) g.comm_range_m = positive(doc, n["comm_range_m"], "'comm_range_m'");
  g.rows = readRows(doc, wd::requireKey(doc, n, "rows"), "'rows'", kGridRowChars);
  g.mobility = readZones(doc, n["mobility"], "'mobility'", g.rows.size(), g.rows[0].size());
  g.victims = readZones(doc, n["victims"], "'victims'", g.rows.size(), g.rows[0].size());
  return g;
}

unsigned readSensors(const wd::YamlDoc& doc, const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return sim::kSensorAll;
  std::vector<YAML::Node> items;
  if (n.IsSequence())
    for (const auto& x : n) items.push_back(x);
  else
    items.push_back(n);
  unsigned mask = 0;
  for (const auto& x : items) {
    const std::string s = wd::asString(doc, x, "'sensors'");
    if (s == "laser")
      mask |= sim::kSensorLaser;
    else if (s == "tilted_laser")
      mask |= sim::kSensorTiltedLaser;
    else if (s == "victim_sensor")
      mask |= sim::kSensorVictim;
    else if (s == "all")
      mask |= sim::kSensorAll;
    else
      doc.fail(x, "unknown sensor '" + s + "'; expected laser, tilted_laser, victim_sensor or all");
  }
  if (mask == 0) doc.fail(n, "'sensors' names no sensor");
  return mask;
}

sim::SimEvent readEvent(const wd::YamlDoc& doc, const YAML::Node& n) {
  sim::SimEvent e;
  std::string type = "obstacle_falls";  // world.yaml's shape has no type
  if (n["type"]) type = wd::asString(doc, n["type"], "'type'");
  const auto t = sim::simEventTypeFromString(type);
  if (!t)
    doc.fail(n["type"], "unknown event type '" + type +
                            "'; expected obstacle_falls, stall, battery_drop, victim_appears, "
                            "sensor_dropout, localization_jump, planner_failure or comm_blackout");
  e.type = *t;
  e.at_s = nonNegative(doc, wd::requireKey(doc, n, "at_s"), "'at_s'");
  const std::string what = "a " + type + " event";
  switch (e.type) {
    case sim::SimEventType::kObstacleFalls: {
      wd::rejectUnknownKeys(doc, n, {"at_s", "type", "block", "width_m"}, what);
      const YAML::Node b = wd::requireKey(doc, n, "block");
      if (!b.IsSequence() || b.size() != 2)
        doc.fail(b, "'block' must be [[x0, y0], [x1, y1]] (metres, world frame)");
      const auto p0 = wd::asFiniteVector(doc, b[0], 2, "'block' start", "[x_m, y_m]");
      const auto p1 = wd::asFiniteVector(doc, b[1], 2, "'block' end", "[x_m, y_m]");
      e.block = {e.at_s, p0[0], p0[1],
                 p1[0],  p1[1], positive(doc, wd::requireKey(doc, n, "width_m"), "'width_m'")};
      break;
    }
    case sim::SimEventType::kStall:
    case sim::SimEventType::kPlannerFailure:
    case sim::SimEventType::kCommBlackout:
      wd::rejectUnknownKeys(doc, n, {"at_s", "type", "duration_s"}, what);
      e.duration_s = positive(doc, wd::requireKey(doc, n, "duration_s"), "'duration_s'");
      break;
    case sim::SimEventType::kSensorDropout:
      wd::rejectUnknownKeys(doc, n, {"at_s", "type", "duration_s", "sensors"}, what);
      e.duration_s = positive(doc, wd::requireKey(doc, n, "duration_s"), "'duration_s'");
      e.sensors = readSensors(doc, n["sensors"]);
      break;
    case sim::SimEventType::kBatteryDrop: {
      wd::rejectUnknownKeys(doc, n, {"at_s", "type", "to", "by"}, what);
      if (static_cast<bool>(n["to"]) == static_cast<bool>(n["by"]))
        doc.fail(n,
                 "a battery_drop needs exactly one of 'to' (the level it drops to) and 'by' "
                 "(the amount it loses), both in [0, 1]");
      const YAML::Node v = n["to"] ? n["to"] : n["by"];
      const double x = wd::asFinite(doc, v, n["to"] ? "'to'" : "'by'");
      if (!(x >= 0.0 && x <= 1.0) || (n["by"] && x == 0.0))
        doc.fail(v, std::string(n["to"] ? "'to'" : "'by'") + " must be in " +
                        (n["to"] ? "[0, 1]" : "(0, 1]") + ", got " + num(x));
      if (n["to"])
        e.to_level = x;
      else
        e.by_amount = x;
      break;
    }
    case sim::SimEventType::kVictimAppears: {
      wd::rejectUnknownKeys(doc, n, {"at_s", "type", "pos", "z", "occlusion"}, what);
      const auto p =
          wd::asFiniteVector(doc, wd::requireKey(doc, n, "pos"), 2, "'pos'", "[x_m, y_m]");
      e.victim.x_m = p[0];
      e.victim.y_m = p[1];
      if (n["z"]) e.victim.z_m = nonNegative(doc, n["z"], "'z'");
      if (n["occlusion"]) {
        e.victim.occlusion = wd::asFinite(doc, n["occlusion"], "'occlusion'");
        if (!(e.victim.occlusion >= 0.0 && e.victim.occlusion <= 1.0))
          doc.fail(n["occlusion"], "'occlusion' must be in [0, 1]");
      }
      break;
    }
    case sim::SimEventType::kLocalizationJump:
      wd::rejectUnknownKeys(doc, n, {"at_s", "type", "dx_m", "dy_m", "dyaw_rad"}, what);
      if (n["dx_m"]) e.dx_m = wd::asFinite(doc, n["dx_m"], "'dx_m'");
      if (n["dy_m"]) e.dy_m = wd::asFinite(doc, n["dy_m"], "'dy_m'");
      if (n["dyaw_rad"]) e.dyaw_rad = wd::asFinite(doc, n["dyaw_rad"], "'dyaw_rad'");
      if (e.dx_m == 0.0 && e.dy_m == 0.0 && e.dyaw_rad == 0.0)
        doc.fail(n, "a localization_jump needs a non-zero dx_m, dy_m or dyaw_rad");
      break;
  }
  return e;
}

Expectation readExpectation(const wd::YamlDoc& doc, const YAML::Node& n, double duration_s) {
  wd::rejectUnknownKeys(
      doc, n, {"at_s", "param", "equals", "rule", "metric", "op", "value", "within_s", "for_s"},
      "an expectation");
  Expectation x;
  x.line = wd::lineOf(n);
  x.at_s = nonNegative(doc, wd::requireKey(doc, n, "at_s"), "'at_s'");
  if (n["within_s"]) x.within_s = positive(doc, n["within_s"], "'within_s'");
  if (n["for_s"]) x.for_s = positive(doc, n["for_s"], "'for_s'");
  if (n["within_s"] && n["for_s"])
    doc.fail(n,
             "an expectation takes 'within_s' (holds at some cycle) or 'for_s' (holds at "
             "every cycle), not both");
  const double end = x.at_s + x.within_s + x.for_s;
  if (end > duration_s + 1e-9)
    doc.fail(n, "this expectation reaches t = " + num(end) + " s, after the mission's end (" +
                    "duration_s = " + num(duration_s) + " s)");
  const bool param = static_cast<bool>(n["param"]), metric = static_cast<bool>(n["metric"]);
  if (param == metric)
    doc.fail(n,
             "an expectation needs exactly one of 'param' (with 'equals', optional 'rule') and "
             "'metric' (with 'op' and 'value')");
  if (param) {
    x.kind = Expectation::Kind::kParam;
    if (n["op"] || n["value"]) doc.fail(n, "'op' and 'value' go with 'metric', not 'param'");
    x.param = wd::asString(doc, n["param"], "'param'");
    x.equals = wd::asString(doc, wd::requireKey(doc, n, "equals"), "'equals'");
    if (n["rule"]) x.rule = wd::asString(doc, n["rule"], "'rule'");
  } else {
    x.kind = Expectation::Kind::kMetric;
    if (n["equals"] || n["rule"]) doc.fail(n, "'equals' and 'rule' go with 'param', not 'metric'");
    x.metric = wd::asString(doc, n["metric"], "'metric'");
    const auto& names = metricNames();
    if (std::find(names.begin(), names.end(), x.metric) == names.end())
      doc.fail(n["metric"], "unknown metric '" + x.metric + "'; expected one of " + joined(names));
    x.op = wd::asString(doc, wd::requireKey(doc, n, "op"), "'op'");
    if (std::find(kOps.begin(), kOps.end(), x.op) == kOps.end())
      doc.fail(n["op"], "unknown operator '" + x.op + "'; expected one of " + joined(kOps));
    const YAML::Node v = wd::requireKey(doc, n, "value");
    if (v.IsScalar() && (v.Scalar() == "true" || v.Scalar() == "false"))
      x.value = v.Scalar() == "true" ? 1.0 : 0.0;
    else
      x.value = wd::asFinite(doc, v, "'value'");
  }
  return x;
}

}  // namespace

const std::vector<std::string>& metricNames() {
  static const std::vector<std::string> names = {"explored_m2",      "victims_photographed",
                                                 "victims_detected", "battery",
                                                 "stalled",          "stalls",
                                                 "distance_m",       "alive",
                                                 "in_comm"};
  return names;
}

std::string Expectation::describe() const {
  std::string s;
  if (kind == Kind::kParam) {
    s = param + " = " + equals;
    if (rule) s += " (rule " + *rule + ")";
  } else {
    s = metric + " " + op + " " + num(value);
  }
  s += " at " + num(at_s) + " s";
  if (within_s > 0) s += " within " + num(within_s) + " s";
  if (for_s > 0) s += " for " + num(for_s) + " s";
  return s;
}

Scenario Scenario::load(const fs::path& file) {
  const wd::YamlDoc doc = wd::loadYamlFile(file);
  const YAML::Node& root = doc.root;
  wd::requireMap(doc, root, "the scenario");
  wd::rejectUnknownKeys(doc, root,
                        {"name", "description", "world", "grid", "start", "rules", "duration_s",
                         "seed", "events", "expect"},
                        "the scenario");
  Scenario s;
  s.file = file;
  s.name = root["name"] ? wd::asString(doc, root["name"], "'name'") : file.stem().string();
  if (static_cast<bool>(root["world"]) == static_cast<bool>(root["grid"]))
    doc.fail(root,
             "a scenario needs exactly one of 'world' (a world folder) and 'grid' (an "
             "inline world)");
  if (root["world"]) {
    const YAML::Node w = root["world"];
    const fs::path dir = wd::resolvePath(doc, wd::asString(doc, w, "'world'"));
    std::error_code ec;
    if (!fs::is_regular_file(dir / "world.yaml", ec))
      doc.fail(w, "'world' '" + dir.string() + "' holds no world.yaml; expected a world folder");
    s.world_dir = dir;
  } else {
    s.grid = readGrid(doc, root["grid"]);
  }
  if (root["start"]) {
    const YAML::Node st = root["start"];
    if (!st.IsSequence() || (st.size() != 2 && st.size() != 3))
      doc.fail(st, "'start' must be [x_m, y_m] or [x_m, y_m, yaw_rad]");
    const auto v = wd::asFiniteVector(doc, st, st.size(), "'start'", "[x_m, y_m, yaw_rad]");
    s.start = sim::Pose2{v[0], v[1], v.size() == 3 ? v[2] : 0.0};
    if (s.grid) {
      const auto& g = *s.grid;
      const double fx = v[0] / g.cell_m, fy = v[1] / g.cell_m;
      const int rows = static_cast<int>(g.rows.size()), cols = static_cast<int>(g.rows[0].size());
      const bool on = fx >= 0 && fy >= 0 && fx < cols && fy < rows;
      const char c = on ? g.rows[rows - 1 - static_cast<int>(fy)][static_cast<int>(fx)] : '#';
      if (c == '#' || c == 'H')
        doc.fail(st, "'start' (" + num(v[0]) + ", " + num(v[1]) + ") is " +
                         (on ? (c == '#' ? "in a wall" : "in a hole") : "off the grid") +
                         "; expected a floor cell (x in [0, " + num(cols * g.cell_m) +
                         "), y in [0, " + num(rows * g.cell_m) +
                         "), the origin at the grid's "
                         "lower-left corner)");
    }
  } else if (s.grid) {
    doc.fail(root, "missing key 'start' ([x_m, y_m, yaw_rad]: where the robot starts on the grid)");
  }
  if (root["rules"]) s.rules = wd::resolvePath(doc, wd::asString(doc, root["rules"], "'rules'"));
  if (root["duration_s"]) s.duration_s = positive(doc, root["duration_s"], "'duration_s'");
  if (root["seed"]) {
    const int seed = wd::asInt(doc, root["seed"], "'seed'");
    if (seed < 0) doc.fail(root["seed"], "'seed' must be >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
  }
  if (const YAML::Node ev = root["events"]; ev && !ev.IsNull()) {
    if (!ev.IsSequence()) doc.fail(ev, "'events' must be a list of - {at_s: ..., type: ...}");
    for (const auto& e : ev) {
      wd::requireMap(doc, e, "each entry of 'events'");
      s.events.push_back(readEvent(doc, e));
      if (s.events.back().at_s > s.duration_s)
        doc.fail(e, "this event is at " + num(s.events.back().at_s) +
                        " s, after the mission's end (duration_s = " + num(s.duration_s) + " s)");
    }
  }
  const YAML::Node ex = root["expect"];
  if (!ex || ex.IsNull() || !ex.IsSequence() || ex.size() == 0)
    doc.fail(ex ? ex : root,
             "'expect' must be a non-empty list of expectations: "
             "- {at_s, param, equals, rule?} or - {at_s, metric, op, value}");
  for (const auto& e : ex) {
    wd::requireMap(doc, e, "each entry of 'expect'");
    s.expectations.push_back(readExpectation(doc, e, s.duration_s));
  }
  return s;
}

void Scenario::checkParams(const context::Schema& schema) const {
  for (const auto& x : expectations) {
    if (x.kind != Expectation::Kind::kParam) continue;
    const int p = schema.indexOf(x.param);
    if (p < 0) {
      std::string names;
      for (int i : schema.cycleParams()) names += (names.empty() ? "" : ", ") + schema.at(i).name;
      throw InputError(file.string(), x.line,
                       "unknown parameter '" + x.param + "'; expected one of " + names);
    }
    const auto& spec = schema.at(p);
    if (spec.scope != context::ParamScope::Cycle)
      throw InputError(file.string(), x.line,
                       "'" + x.param +
                           "' is decided per frontier; expectations take per-cycle "
                           "parameters only");
    if (spec.indexOf(x.equals) < 0) {
      std::string vals;
      for (const auto& v : spec.domain) vals += (vals.empty() ? "" : ", ") + v.symbol;
      throw InputError(
          file.string(), x.line,
          "'" + x.equals + "' is not a value of " + x.param + "; expected one of " + vals);
    }
  }
}

}  // namespace ctxsar::scenario
