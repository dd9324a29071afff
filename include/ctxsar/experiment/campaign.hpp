#pragma once
/// @file
/// Running an experiment: every mission in its own child process (`ctxsar run`), up to J at once,
/// each in OUT/runs/<system>/seed-<n>/; finished runs (summary.json present and readable) are
/// skipped on resume, failed children are recorded, a stop request (Ctrl-C) kills and reaps the
/// children. docs/experiments.md describes the layout.
///
/// A Campaign is used from one thread. It spawns and reaps only its own children (by pid).

#include <ctxsar/experiment/mission_runner.hpp>
#include <ctxsar/experiment/provenance.hpp>
#include <ctxsar/experiment/report.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace ctxsar::experiment {

/// What to run. Paths are passed to the children as given (relative to the working directory).
struct CampaignOptions {
  std::size_t runs = 10;  ///< seed pairs: run i (1-based) uses seed first_seed + i - 1
  std::size_t jobs = 1;   ///< children at once (≥ 1)
  std::filesystem::path world;
  std::filesystem::path rules_context;
  std::filesystem::path rules_free;
  double duration_s = 900.0;  ///< simulated seconds per mission
  double hazard_scale = 1.0;  ///< `ctxsar run --hazard-scale` of every mission (> 0)
  /// `ctxsar run --sim KEY=VALUE` of every mission: simulator constants, already checked
  /// (`ctxsar experiment` parses them with sim/sim_options_text.hpp before anything runs).
  std::map<std::string, double> sim_overrides;
  /// `ctxsar run --robot KEY=VALUE` of every mission: S module options (the robot), already
  /// checked by `ctxsar experiment` (robot/robot_options_text.hpp).
  std::map<std::string, double> robot_overrides;
  std::uint64_t first_seed = 1;
  std::filesystem::path out_dir;
  std::size_t shard_index = 1;  ///< 1-based shard I of shard_count
  std::size_t shard_count = 1;
  /// The binary run as `<executable> run --world ... --rules ... --duration ... --hazard-scale ...
  /// --seed ... --out ...` (the ctxsar command itself: /proc/self/exe).
  std::filesystem::path executable;
  /// Extra arguments put before "run" (tests use a wrapper); normally empty.
  std::vector<std::string> executable_prefix_args;
  /// The build that starts the experiment, recorded in campaign.json's "provenance" with the
  /// SHA-256 of the rule files and the world's files (`ctxsar experiment` passes its own).
  BuildInfo build;

  /// @throws ctxsar::InputError when runs, jobs or the shard are out of range, the duration or the
  ///         hazard scale is not positive, or the world folder or a rule file does not exist.
  void validate() const;
};

/// True when seed pair `i` (1-based) belongs to shard `shard_index` of `shard_count`:
/// (i - 1) mod N = I - 1.
bool inShard(std::size_t i, std::size_t shard_index, std::size_t shard_count);

/// Parses "I/N" (1 ≤ I ≤ N). @throws ctxsar::InputError otherwise.
std::pair<std::size_t, std::size_t> parseShard(const std::string& text);

/// One mission to run.
struct PlannedRun {
  std::string system;  ///< kContext or kContextFree
  std::uint64_t seed = 0;
  std::filesystem::path rules;
  std::filesystem::path dir;  ///< OUT/runs/<system>/seed-<seed>
};

/// The missions of this shard, pair by pair (context, then context-free, for each seed).
std::vector<PlannedRun> planRuns(const CampaignOptions& options);

/// What happened.
struct CampaignResult {
  ExperimentData data;       ///< the finished runs of this shard, the failures, the settings
  std::size_t spawned = 0;   ///< children started by this call
  std::size_t skipped = 0;   ///< runs already finished before this call
  bool interrupted = false;  ///< a stop was requested before every run was done
  double wall_s = 0.0;
};

/// Runs an experiment.
class Campaign {
 public:
  /// @throws ctxsar::InputError as CampaignOptions::validate.
  explicit Campaign(CampaignOptions options);

  /// Runs every unfinished mission of the shard. Polls `stop` (set it from a signal handler):
  /// once true, no child is started, running children (each its own process group) get SIGTERM and
  /// are reaped, and their folders stay unfinished. `on_progress` is called after every start and
  /// end. Writes OUT/campaign.json (the settings) first.
  /// @throws ctxsar::InputError when OUT/campaign.json exists with other settings (world, rules,
  ///         duration, hazard scale), or a folder cannot be created or a child cannot be spawned.
  CampaignResult run(const std::atomic<bool>& stop,
                     const std::function<void(const Progress&)>& on_progress = {});

  const CampaignOptions& options() const { return options_; }

 private:
  CampaignOptions options_;
};

/// Combines the outputs of several experiments (shards) into one: their settings must agree on
/// world, rules, duration and hazard scale; runs are read from each DIR/runs/<system>/seed-<n>/summary.json,
/// failures from each DIR/summary.json (a failure another shard finished is dropped).
/// @throws ctxsar::InputError when a folder lacks summary.json or the settings disagree (the
///         message names both folders and the setting).
ExperimentData mergeExperiments(const std::vector<std::filesystem::path>& dirs);

}  // namespace ctxsar::experiment
