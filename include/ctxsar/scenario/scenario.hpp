#pragma once
/// @file
/// A scripted simulation test (docs/scenarios.md): a world (a folder, or a tiny inline grid),
/// the rules, the mission's length and seed, injected events and faults, and expectations on
/// the decided parameters and on the mission's metrics at given times.

#include <ctxsar/context/schema.hpp>
#include <ctxsar/sim/sim_event.hpp>
#include <ctxsar/sim/world.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ctxsar::scenario {

/// An inline world: rows of characters (legend in docs/scenarios.md and GridWorld). Row 0 is the
/// top (north) edge; cell (column i, row j) covers x in [i, i + 1) * cell_m and y in
/// [rows - 1 - j, rows - j) * cell_m, the world's origin at the lower-left corner.
struct GridSpec {
  double cell_m = 1.0;                ///< side of one character's cell, in [0.2, 5] m
  std::vector<std::string> rows;      ///< the true world (walls, terrain, victims, stations)
  std::vector<std::string> mobility;  ///< a priori mobility: e m h ? per cell (same size as rows)
  std::vector<std::string> victims;   ///< a priori victim difficulty: e m h ? per cell
  double comm_range_m = 15.0;         ///< range of every `C` station
};

/// One check. "At t" is the first context cycle at or after at_s; within_s > 0 makes it hold at
/// some cycle in [at_s, at_s + within_s], for_s > 0 at every cycle in [at_s, at_s + for_s].
struct Expectation {
  enum class Kind { kParam, kMetric };
  int line = 0;  ///< the line of the entry in the scenario file
  Kind kind = Kind::kParam;
  double at_s = 0.0;
  double within_s = 0.0;
  double for_s = 0.0;
  // kParam
  std::string param;
  std::string equals;
  std::optional<std::string> rule;  ///< "default", "file:line" (suffix-matched) or "line"
  // kMetric
  std::string metric;  ///< one of metricNames()
  std::string op;      ///< ==, !=, <, <=, >, >=
  double value = 0.0;

  /// "max_speed = lowSpeed (rule context.pl:31) at 6 s" and the like, for reports.
  std::string describe() const;
};

/// The metrics an expectation may name.
const std::vector<std::string>& metricNames();

/// A parsed scenario file. Paths are absolute or relative to the working directory.
struct Scenario {
  std::filesystem::path file;  ///< the scenario file, as given
  std::string name;            ///< `name`, or the file's stem
  std::optional<std::filesystem::path> world_dir;
  std::optional<GridSpec> grid;
  std::optional<sim::Pose2> start;  ///< required with `grid`; overrides the world's with `world`
  std::filesystem::path rules;      ///< empty: the runner's default
  double duration_s = 60.0;
  std::uint64_t seed = 1;
  std::vector<sim::SimEvent> events;
  std::vector<Expectation> expectations;

  /// Reads a scenario. Throws ctxsar::InputError "file:line: message" naming the bad key or
  /// value and what was expected: a missing file, a YAML syntax error, an unknown key, `world`
  /// and `grid` both or neither, a ragged grid or an unknown character, a start off the grid's
  /// floor, an unknown event type or field, an expectation with neither or both of param and
  /// metric, an unknown metric or operator, a time beyond duration_s.
  static Scenario load(const std::filesystem::path& file);

  /// Checks every param expectation against the schema (a known per-cycle parameter and a value
  /// of its domain). Throws ctxsar::InputError naming the expectation's line.
  void checkParams(const context::Schema& schema) const;
};

}  // namespace ctxsar::scenario
