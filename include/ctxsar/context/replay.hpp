#pragma once
/// @file
/// Replay of a recorded mission's context: other rules evaluated on the snapshots a mission
/// recorded in snapshots.jsonl (DESIGN §3.3), compared with the decisions it recorded.

#include <ctxsar/context/reasoner.hpp>
#include <ctxsar/context/snapshot_json.hpp>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ctxsar::context {

/// One decision on which the replayed rules and the recording disagree: their values differ (the
/// same value decided by another rule or line is not a difference).
struct ReplayDifference {
  double time_s = 0.0;  ///< the snapshot's time, seconds of mission time
  int line = 0;         ///< the line of the log that holds the snapshot (1-based)
  std::string param;    ///< the parameter's name, e.g. "max_speed"
  /// The frontier, for a per-frontier parameter (invalidate_frontier); empty for a per-cycle one.
  std::optional<int> frontier_id;
  /// The values, as symbols: the values the robot acts on. A side that holds no decision for a
  /// frontier (its cycle failed, and the decisions kept in force are those of a cycle that did
  /// not see this frontier) counts as the parameter's default, as the explorer takes it.
  std::string recorded, replayed;
  /// "file:line" of the deciding rule, "default" for the schema's default, "" when that side
  /// holds no decision for the frontier.
  std::string recorded_rule, replayed_rule;
};

/// What a replay did so far.
struct ReplayReport {
  std::size_t cycles = 0;    ///< log lines replayed (one context cycle each)
  std::size_t compared = 0;  ///< decisions compared: per-cycle parameters, and per-frontier
                             ///< parameters once per frontier
  std::size_t failed_cycles =
      0;  ///< replayed cycles in which the rules raised or exceeded their
          ///< bound (the previous decisions stayed in force, as in a mission)
  std::vector<ReplayDifference> differences;  ///< in log order, per-cycle parameters first
};

/// Replays a snapshots.jsonl line by line with one Reasoner, so that what a mission carries from
/// cycle to cycle carries over in the replay too: a failed cycle keeps the previous cycle's
/// decisions (Reasoner::cycle), exactly as it did in the mission. Each cycle decides every
/// parameter and every frontier of the snapshot, as the mission's cycles do.
///
/// Not thread-safe: one thread replays. The reasoner is borrowed and must outlive the replayer;
/// replaying changes its decisions in force.
class Replayer {
 public:
  /// @param reasoner  holds the rules to replay (loaded before the first line)
  /// @param loader    loads the snapshots' a priori maps (cachingMapLoader(): once per map)
  Replayer(Reasoner& reasoner, MapLoader loader);

  /// Replays one line of a log: parses {"snapshot": {...}, "decisions": {...}}, runs a cycle on
  /// the snapshot and compares its decisions with the recorded ones, adding to report().
  /// `source` and `line_no` name the line in messages; a relative snapshot `map` is resolved
  /// against `base_dir`. Throws ctxsar::InputError "source:line_no: ..." on malformed JSON, a
  /// malformed snapshot (the key path under /snapshot), or recorded decisions that are not in
  /// the shape of `rules eval --json` for the reasoner's schema (a parameter missing or unknown,
  /// a value that is not a string); report() is then unchanged by this line. Throws
  /// ctxsar::LogicError when the reasoner has no rules loaded.
  void replayLine(std::string_view text, const std::string& source, int line_no,
                  const std::filesystem::path& base_dir);

  /// Replays every line of a log file in order (blank lines are skipped). Throws
  /// ctxsar::InputError at the first malformed line, or when the file cannot be read or holds
  /// no line; report() then still holds the lines replayed before it.
  const ReplayReport& replayFile(const std::filesystem::path& log);

  const ReplayReport& report() const { return report_; }

  /// Called with each failed replayed cycle's time (s) and error message. Set before replaying.
  void onCycleError(std::function<void(double time_s, const std::string& message)> handler);

 private:
  Reasoner& reasoner_;
  MapLoader loader_;
  ReplayReport report_;
  std::function<void(double, const std::string&)> on_cycle_error_;
};

/// The log a `replay` argument names: the file itself, or `snapshots.jsonl` in a mission output
/// folder. Throws ctxsar::InputError when neither exists.
std::filesystem::path resolveReplayLog(const std::filesystem::path& file_or_folder);

}  // namespace ctxsar::context
