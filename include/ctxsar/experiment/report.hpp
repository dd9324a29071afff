#pragma once
/// @file
/// The outputs of an experiment (docs/experiments.md): the runs of the two systems as read from
/// the missions' summary.json files, and the builders of runs.csv, summary.json and report.md —
/// the analogs of the paper's Tables 5 and 6 (Calisi et al. 2009, §5) beside the paper's own
/// numbers, with the statistics of stats.hpp.
///
/// Everything here is pure and thread-safe: functions take data and return text or JSON; only
/// readRunSummary and writeOutputs touch files.

#include <ctxsar/experiment/stats.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ctxsar::experiment {

/// The systems of the experiment, in report order, as named in summary.json and in
/// OUT/runs/<system>/: the context-based and the context-free one, and, with `ctxsar experiment
/// --baseline FILE`, a third: a fixed rule file (typically the winner of `experiment sweep`).
inline constexpr const char* kContext = "context";
inline constexpr const char* kContextFree = "context_free";
inline constexpr const char* kBaseline = "baseline";

/// ExperimentSettings::world of `ctxsar experiment --worlds generated`: every seed pair (or every
/// `--pairs-per-world` of them) on a world of its own; each RunRecord::world names its folder.
inline constexpr const char* kGeneratedWorlds = "generated";

/// The version of what a mission measures: bumped when a change of the simulator's or the robot's
/// models changes the missions of every seed (2: the photo model and the navigator's stall
/// recovery of 2026-12-22; 3: roll-over from the base's stability, stalls drawn by place and a
/// random stream per source, also 2026-12-22). campaign.json and sweep.json record it (a folder
/// without it is version 1), and a resume of a folder of another version is refused, so that one
/// folder never mixes missions of two models.
inline constexpr int kModelVersion = 3;

/// The paper's checkpoints: 5, 10 and 15 minutes, in seconds.
inline constexpr int kCheckpointsS[] = {300, 600, 900};

/// One finished mission, as `ctxsar run` wrote it in its summary.json.
struct RunRecord {
  std::uint64_t seed = 0;
  /// Explored area (m²) at each checkpoint (s) the mission reached: only checkpoints ≤ its
  /// duration are present.
  std::map<int, double> explored_m2;
  double explored_final_m2 = 0.0;  ///< explored area at the end of the mission (m²)
  /// (time s, explored area m²) every 10 s of simulated time.
  std::vector<std::pair<double, double>> explored_timeline;
  int victims_photographed = 0;
  int victims_reported = 0;
  double time_to_live_s = 0.0;  ///< onset of the fatal hazard, or the end time if it survived
  bool stalled = false;         ///< the mission ended in an unsolvable stall
  std::string fate;             ///< "alive", "fell_in_hole", "rolled_over", "stall_timeout"
  double distance_m = 0.0;
  double wall_s = 0.0;      ///< the mission's own wall-clock time
  double duration_s = 0.0;  ///< the mission's requested duration (s)
  std::string world;        ///< as the mission recorded it
  std::string rules;        ///< as the mission recorded it
  /// Its "provenance" (experiment/provenance.hpp): the build's commit, "" when the mission
  /// recorded none (an older ctxsar); whether the tree was modified; "build type, compiler,
  /// flags"; and each file read with its SHA-256.
  std::string commit;
  bool tree_modified = false;
  std::string build;
  std::map<std::string, std::string> file_sha256;
  /// The run's folder (OUT/runs/<system>/seed-<n>/), empty for synthetic records; figures look
  /// for map.png there.
  std::filesystem::path dir;
};

/// A run that did not finish: its child exited non-zero or died by a signal.
struct FailedRun {
  std::string system;
  std::uint64_t seed = 0;
  int exit_code = -1;       ///< the child's exit status, -1 when it died by a signal
  int signal = 0;           ///< the signal that killed it, 0 when it exited
  std::string stderr_tail;  ///< the last lines of its stderr
};

/// What the experiment was asked to do (recorded in summary.json "settings"; shards must agree
/// on world, rules, duration and hazard scale to be merged).
struct ExperimentSettings {
  std::string world;                ///< the world folder, or kGeneratedWorlds
  std::size_t pairs_per_world = 1;  ///< with kGeneratedWorlds: seed pairs on each world
  std::string rules_context;
  std::string rules_free;
  std::string rules_baseline;  ///< the third system's rules, "" when there is none
  double duration_s = 900.0;
  double hazard_scale = 1.0;                    ///< `ctxsar run --hazard-scale` of every mission
  std::map<std::string, double> sim_overrides;  ///< `ctxsar run --sim KEY=VALUE` of every mission
  std::map<std::string, double>
      robot_overrides;               ///< `ctxsar run --robot KEY=VALUE` of every mission
  std::vector<std::uint64_t> seeds;  ///< the seeds this output covers, ascending
  std::string shard;                 ///< "I/N", or "" for a whole experiment or a merge
};

/// The data every output is built from.
struct ExperimentData {
  ExperimentSettings settings;
  std::vector<RunRecord> context;       ///< finished runs of the context-based system, by seed
  std::vector<RunRecord> context_free;  ///< finished runs of the context-free system, by seed
  std::vector<RunRecord> baseline;      ///< finished runs of the baseline (empty without one)
  std::vector<FailedRun> failed;
  bool interrupted = false;  ///< the experiment was stopped before every run was done
};

/// Reads one mission's summary.json (the keys `ctxsar run` writes, docs/mission.md).
/// @throws ctxsar::InputError naming the file when it cannot be read, is not JSON, or lacks a
///         key or has one of the wrong type.
RunRecord readRunSummary(const std::filesystem::path& summary_json);

/// The checkpoints (s) present in every run of every system, ascending (300, 600, 900 for a full
/// experiment; fewer when the duration is shorter).
std::vector<int> commonCheckpoints(const ExperimentData& data);

/// The sample the headline statistics are about: the explored area at the last common checkpoint,
/// or the final explored area when no checkpoint is common. Returns (label, values by run).
std::pair<std::string, std::vector<double>> headlineSample(const std::vector<RunRecord>& runs,
                                                           const std::vector<int>& checkpoints);

/// runs.csv: a header and one row per run (context runs first, then context-free, then the
/// baseline's, by seed):
/// system, seed, explored_300, explored_600, explored_900 (empty when absent),
/// victims_photographed, victims_reported, time_to_live_s, stalled, fate, distance_m, wall_s.
std::string runsCsv(const ExperimentData& data);

/// summary.json: {"systems": {"context": {"runs": [...]}, "context_free": {"runs": [...]}},
/// "stats": {...} (the `ctxsar stats --json` shape, on the headline sample; null with
/// "stats_note" when a sample has fewer than 3 runs or no spread), "stats_sample",
/// "stats_by_checkpoint", "stats_victims", "stats_time_to_live", "settings", "failed",
/// "interrupted"}.
nlohmann::json summaryJson(const ExperimentData& data, const LillieforsOptions& options = {});

/// The seed of the paired bootstrap intervals (docs/statistics.md), fixed so that a report is the
/// same on every run.
inline constexpr std::uint64_t kBootstrapSeed = 20090102;
/// The minimal effect the paired design is powered for: 10 % of the context-free mean area.
inline constexpr double kMinimalAreaEffect = 0.10;

/// summary.json's "paired": the per-seed analysis of the seeds both systems finished. The primary
/// outcome, stated in advance, is the explored area at the last common checkpoint (15 min in a
/// full experiment); the secondary ones are the area at the other checkpoints, the time to live
/// and the victims photographed. "outcomes" is an array in that order, each {"name", "role",
/// "pairs", "mean_c", "mean_nc", "paired_t", "wilcoxon", "correlation", "sd_diff",
/// "relative_effect" (areas, time to live) or "difference" (victims) with its bootstrap 95 %
/// interval (seed kBootstrapSeed + its position), "p_holm" (secondary outcomes: Holm over them),
/// "note" (what could not be computed)}. Also "primary", "power" (for kMinimalAreaEffect of the
/// context-free mean, from the measured spread; "power_note" when it cannot be computed) and
/// "note" when fewer than 2 seeds are paired. "against" names the system compared with context
/// ("context_free"). With a baseline, "baseline" holds the same analysis of context against the
/// baseline ("against": "baseline"; its "mean_nc" is then the baseline's mean).
nlohmann::json pairedJson(const ExperimentData& data);

/// One world of an experiment on several worlds (`--worlds generated`): the primary outcome (the
/// headline sample's area) of the seeds both systems finished on it.
struct WorldRow {
  std::string world;  ///< the world folder's name (world-<seed>)
  std::size_t pairs = 0;
  double mean_c = 0.0, mean_nc = 0.0;
  double mean_diff = 0.0;        ///< mean of the per-seed C - NC
  double relative_effect = 0.0;  ///< (mean C - mean NC) / mean NC; NaN when mean NC is 0
};

/// The worlds of the paired seeds, in the order of their first seed; empty when every run has
/// one world.
std::vector<WorldRow> worldRows(const ExperimentData& data);

/// summary.json's "worlds" (with several worlds): {"rows": [{"world", "pairs", "mean_c",
/// "mean_nc", "mean_diff", "relative_effect"}...], "worlds", "mean_relative_effect",
/// "sd_relative_effect" (between worlds), "sd_diff_between_worlds" (of the worlds' mean
/// differences), "sd_diff_within_worlds" (pooled sd of the per-seed differences around their
/// world's mean; null with one pair per world)}.
nlohmann::json worldsJson(const ExperimentData& data);

/// summary.json's "provenance": {"commits": {commit: missions}, "builds": {build: missions},
/// "files": {path: sha256, or "differs between missions"}, "missions_without_provenance": n}.
/// A commit whose tree was modified is listed as "<commit>+modified".
nlohmann::json provenanceSummary(const ExperimentData& data);

/// Reads back the settings and failures of a summary.json written by summaryJson (for merge).
/// @throws ctxsar::InputError naming `where` when keys are missing.
std::pair<ExperimentSettings, std::vector<FailedRun>> settingsFromSummary(
    const nlohmann::json& summary, const std::string& where);

/// report.md: the Table 5 and Table 6 analogs beside the paper's numbers, the statistics of
/// `summary` (as summaryJson built it), the failed runs, and the figures (file names relative to
/// the report) as images.
std::string reportMarkdown(const ExperimentData& data, const nlohmann::json& summary,
                           const std::vector<std::string>& figures);

/// Writes runs.csv, summary.json, report.md and the figures (figures.hpp) into `out_dir`
/// (created if missing). Returns the paths of the figures written.
/// @throws ctxsar::InputError when a file cannot be written.
std::vector<std::filesystem::path> writeOutputs(const ExperimentData& data,
                                                const std::filesystem::path& out_dir,
                                                const LillieforsOptions& options = {});

/// The paper's Table 5 (explored area at 5, 10 and 15 min, victims, "(stalled)" marks) and
/// Table 6 (mean time to live), as printed. The paper does not print each run's time to live: a
/// record marked "(stalled)" holds the first checkpoint so marked as its time_to_live_s (which
/// reproduces the marks), an unmarked one 900.
struct PaperTables {
  std::vector<RunRecord> context;
  std::vector<RunRecord> context_free;
  double mean_time_to_live_context_s;
  double mean_time_to_live_free_s;
};

/// The paper's numbers (Calisi et al. 2009, Tables 5 and 6).
const PaperTables& paperTables();

/// "14 min 20 s" for 860.
std::string minutesSeconds(double seconds);

}  // namespace ctxsar::experiment
