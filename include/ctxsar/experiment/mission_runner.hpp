#pragma once
/// @file
/// Running many missions, each in its own child process (`ctxsar run ...`), up to J at once:
/// the engine under `ctxsar experiment` (campaign.hpp) and `ctxsar experiment sweep`
/// (sweep.hpp). A mission is finished when its folder holds a readable summary.json; finished
/// missions are skipped, unfinished folders are emptied and run again, failed children are
/// recorded with their exit status and the tail of their stderr, and a stop request (Ctrl-C)
/// sends SIGTERM to the running children's process groups and reaps them.
///
/// Used from one thread. It spawns and reaps only its own children (by pid).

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

/// One mission: where it writes and what it is told.
struct MissionJob {
  std::string label;       ///< what FailedRun::system gets (a system, a sweep setting)
  std::uint64_t seed = 0;  ///< what FailedRun::seed gets
  /// The mission's folder: the child runs with `--out dir`, stdout.log and stderr.log go there.
  std::filesystem::path dir;
  /// Arguments after the executable (and its prefix arguments), e.g. {"run", "--world", ...};
  /// `--out dir` is appended.
  std::vector<std::string> args;
};

/// How the children are started.
struct MissionRunnerOptions {
  std::size_t jobs = 1;  ///< children at once (≥ 1)
  /// The binary each job runs (the ctxsar command itself: /proc/self/exe).
  std::filesystem::path executable;
  /// Extra arguments put before the job's own (tests use a wrapper); normally empty.
  std::vector<std::string> executable_prefix_args;
};

/// Progress after each change: finished (including those already done), running, total, and the
/// estimated seconds left (negative while unknown).
struct Progress {
  std::size_t done = 0;
  std::size_t failed = 0;
  std::size_t running = 0;
  std::size_t total = 0;
  double eta_s = -1.0;
};

/// What happened to a list of jobs.
struct MissionBatch {
  std::vector<bool> finished;                 ///< by job: its summary.json is there and reads
  std::map<std::size_t, FailedRun> failures;  ///< by job index
  std::size_t spawned = 0;                    ///< children started by this call
  std::size_t skipped = 0;                    ///< jobs already finished before this call
  bool interrupted = false;                   ///< a stop came before every job had ended
  double wall_s = 0.0;
};

/// True when `dir`/summary.json exists and reads as a run summary.
bool runFinished(const std::filesystem::path& dir);

/// Runs every unfinished job, in order, up to options.jobs at once. Polls `stop` (set it from a
/// signal handler): once true, no child is started, running children (each leads its own process
/// group) get SIGTERM and are reaped, and their folders stay unfinished. `on_progress` is called
/// after every start and end and at least once a second.
/// @throws ctxsar::InputError when a folder cannot be created or a child cannot be spawned.
MissionBatch runMissions(const std::vector<MissionJob>& jobs, const MissionRunnerOptions& options,
                         const std::atomic<bool>& stop,
                         const std::function<void(const Progress&)>& on_progress = {});

/// "%.17g" of x: a number passed to a child exactly.
std::string exactNumber(double x);

/// The child's `FLAG KEY=VALUE` arguments (`--sim`, `--robot`) for these overrides, keys in
/// order, values as exactNumber(); none for an empty map.
std::vector<std::string> keyValueArgs(const std::string& flag,
                                      const std::map<std::string, double>& overrides);

/// keyValueArgs("--sim", sim_overrides).
inline std::vector<std::string> simArgs(const std::map<std::string, double>& sim_overrides) {
  return keyValueArgs("--sim", sim_overrides);
}

}  // namespace ctxsar::experiment
