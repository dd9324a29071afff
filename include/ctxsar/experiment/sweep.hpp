#pragma once
/// @file
/// The strongest fixed baseline (issue 4): a sweep over fixed, context-free parameter settings.
/// Each setting is a generated rule file of context_free.pl's shape — no contextual rule, one
/// unconditional rule `if true then [p1 = v1, ...]` fixing the swept parameters, every other
/// parameter at its default — run on the same seeds; the settings are ranked by the mean explored
/// area at the last checkpoint every run reached (900 s for a full sweep). docs/experiments.md,
/// "The strongest fixed baseline", describes the outputs.
///
/// Pure functions are thread-safe; Sweep is used from one thread and spawns only its own children
/// (mission_runner.hpp).

#include <ctxsar/experiment/mission_runner.hpp>
#include <ctxsar/experiment/report.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace ctxsar::experiment {

/// One swept parameter: its Table 2 name and the values to try, in order.
struct SweepParameter {
  std::string name;                 ///< e.g. "max_speed" (prolog/lib/schema.pl)
  std::vector<std::string> values;  ///< e.g. {"lowSpeed", "mediumSpeed"}
};

/// Parses `NAME=V1,V2,...` (the `--param` option). Names and values must be Prolog atoms
/// (a lower-case letter, then letters, digits or `_`); whether they are Table 2's is the rule
/// loader's to say, when the generated files are loaded.
/// @throws ctxsar::InputError (file "") on another shape, an empty list or a repeated value.
SweepParameter parseSweepParameter(const std::string& text);

/// One fixed setting: a value for each swept parameter.
struct SweepSetting {
  /// The values joined by "_" in parameter order, e.g. "lowSpeed_mediumJog_finePlanner": the
  /// name of its rule file and run folders.
  std::string id;
  std::vector<std::pair<std::string, std::string>> assignments;  ///< (parameter, value)
};

/// Every combination of the parameters' values (the first parameter varies slowest).
/// @throws ctxsar::InputError when there is no parameter, a parameter is named twice, or two
///         settings would get the same id.
std::vector<SweepSetting> sweepSettings(const std::vector<SweepParameter>& parameters);

/// The rule file of a setting: a comment naming the setting and one rule
/// `if true then [p1 = v1, p2 = v2, ...].` (docs/rules.md §1); no parameter is set conditionally,
/// so the robot is context-free, as context_free.pl, with the swept parameters fixed.
std::string sweepRuleFile(const SweepSetting& setting);

/// What to sweep.
struct SweepOptions {
  std::vector<SweepParameter> parameters;
  std::size_t runs = 4;  ///< seeds per setting: first_seed ... first_seed + runs - 1
  std::size_t jobs = 1;  ///< missions at once (≥ 1)
  std::filesystem::path world;
  double duration_s = 900.0;
  double hazard_scale = 1.0;
  std::map<std::string, double> sim_overrides;    ///< as CampaignOptions::sim_overrides
  std::map<std::string, double> robot_overrides;  ///< as CampaignOptions::robot_overrides
  std::uint64_t first_seed = 1;
  std::filesystem::path out_dir;
  std::filesystem::path executable;  ///< as CampaignOptions::executable
  std::vector<std::string> executable_prefix_args;

  /// @throws ctxsar::InputError as sweepSettings, and when runs or jobs are 0, the duration or
  ///         hazard scale is not positive, the world folder does not exist or out_dir is empty.
  void validate() const;
};

/// One setting's results.
struct SweepRow {
  SweepSetting setting;
  std::filesystem::path rules;  ///< OUT/rules/<id>.pl
  std::vector<RunRecord> runs;  ///< finished runs, by seed
  std::size_t failed = 0;       ///< runs that failed
  double mean_m2 = 0.0;         ///< of the ranking sample (NaN without a finished run)
  double mad_m2 = 0.0;          ///< mean absolute deviation around the mean
  double sd_m2 = 0.0;           ///< n - 1 denominator (NaN with fewer than 2 runs)
  std::size_t stalled = 0;      ///< runs that ended in an unsolvable stall
  std::size_t fatal = 0;        ///< runs that ended before the duration (any fate but alive)
  double victims_mean = 0.0;    ///< victims photographed per run
  double time_to_live_mean_s = 0.0;
};

/// The ranked sweep.
struct SweepResult {
  std::vector<SweepRow> rows;  ///< best first: mean area descending, then fewer stalls, then id
  /// The ranking sample: "900" (explored_m2 at 900 s) or another checkpoint, or "final".
  std::string sample;
  std::vector<std::uint64_t> seeds;
  std::vector<FailedRun> failed;  ///< FailedRun::system is the setting's id
  bool interrupted = false;
  std::size_t spawned = 0, skipped = 0;
  double wall_s = 0.0;
};

/// Ranks the settings' runs (the pure half of Sweep::run; tests call it on synthetic runs).
SweepResult rankSweep(std::vector<SweepRow> rows);

/// sweep.csv: a header and one row per setting, best first: rank, setting, one column per swept
/// parameter, runs, mean_m2, mad_m2, sd_m2, stalled, fatal, victims_mean, time_to_live_mean_s,
/// failed (the area columns are of SweepResult::sample).
std::string sweepCsv(const SweepResult& result, const SweepOptions& options);

/// sweep_runs.csv: one row per finished run: setting, seed, explored_300, explored_600,
/// explored_900, explored_final, victims_photographed, time_to_live_s, stalled, fate, distance_m.
std::string sweepRunsCsv(const SweepResult& result);

/// sweep.md: the settings of the sweep, the ranked table, the best setting and the command that
/// runs it against context.pl on distinct seeds.
std::string sweepMarkdown(const SweepResult& result, const SweepOptions& options);

/// A sweep: writes OUT/rules/<id>.pl, runs every setting on the same seeds in
/// OUT/runs/<id>/seed-<n>/, ranks them, and writes sweep.csv, sweep_runs.csv, sweep.md and
/// best.pl (a copy of the best setting's rule file).
class Sweep {
 public:
  /// @throws ctxsar::InputError as SweepOptions::validate.
  explicit Sweep(SweepOptions options);

  /// Writes OUT/rules/<id>.pl for every setting (creating the folders) and OUT/sweep.json (the
  /// settings, for resume). Returns the rule files in setting order.
  /// @throws ctxsar::InputError when OUT/sweep.json exists with other settings (world, duration,
  ///         hazard scale, parameters), or a file cannot be written.
  std::vector<std::filesystem::path> writeRuleFiles() const;

  /// Runs every unfinished mission (writeRuleFiles first), as runMissions; then ranks and writes
  /// the outputs (also after a stop: they cover the finished runs).
  SweepResult run(const std::atomic<bool>& stop,
                  const std::function<void(const Progress&)>& on_progress = {}) const;

  const SweepOptions& options() const { return options_; }
  const std::vector<SweepSetting>& settings() const { return settings_; }

 private:
  SweepOptions options_;
  std::vector<SweepSetting> settings_;
};

}  // namespace ctxsar::experiment
