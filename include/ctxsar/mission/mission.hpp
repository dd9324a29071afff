#pragma once
/// @file
/// A whole search-and-rescue mission: the S loop (simulator, mapper, scan matcher, elevation
/// mapper, explorer, victim manager, navigator) at 10 Hz and the context loop (snapshot → R →
/// Tc/d) at 1 Hz of simulated time, recorded to an output folder (docs/mission.md).

#include <ctxsar/context/decisions.hpp>
#include <ctxsar/context/prolog_runtime.hpp>
#include <ctxsar/context/snapshot.hpp>
#include <ctxsar/mission/live_context_source.hpp>
#include <ctxsar/mission/module_params.hpp>
#include <ctxsar/sim/sim_event.hpp>
#include <ctxsar/robot/robot_options_text.hpp>
#include <ctxsar/sim/sim_options_text.hpp>
#include <ctxsar/mission/rule_watcher.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ctxsar::context {
class Reasoner;
class SnapshotJsonWriter;
}  // namespace ctxsar::context

namespace ctxsar::mission {

class MissionControl;

struct MissionOptions {
  std::filesystem::path world_dir;   ///< holds world.yaml (its apriori.yaml is the robot's map)
  std::filesystem::path rules_file;  ///< a rule file (prolog/rules/context.pl, context_free.pl)
  double duration_s = 900.0;         ///< simulated seconds
  std::uint64_t seed = 1;            ///< seeds the simulator and the navigator
  double s_step_s = 0.1;             ///< the S loop's period (the simulator's dt)
  double context_period_s = 1.0;     ///< the context loop's period, simulated seconds
  /// 0: as fast as possible. X > 0: paced at X simulated seconds per wall second (the loop
  /// sleeps after each S step until the wall clock catches up). Either way the context loop is
  /// stepped in simulated time on run()'s thread, so the mission is the same (deterministic);
  /// a loop that cannot keep the pace just runs late. validate() refuses X < 0.
  double realtime = 0.0;
  /// sim::SimOptions::hazard_scale: stalls this many times as likely and as hard to escape (the
  /// sensitivity study, docs/experiments.md). validate() refuses X <= 0.
  double hazard_scale = 1.0;
  /// Simulator constants set by name (`ctxsar run --sim KEY=VALUE`, sim/sim_options_text.hpp):
  /// the same for every rule set, recorded in summary.json. validate() checks their ranges.
  sim::SimOverrides sim_overrides;
  /// S module options set by name (`ctxsar run --robot KEY=VALUE`, robot/robot_options_text.hpp):
  /// the robot's configuration, the same for every rule set, recorded in summary.json.
  /// validate() checks them.
  robot::RobotOverrides robot_overrides;
  /// Where the mission comes from, as a JSON object written as summary.json's "provenance": the
  /// build of the program and the SHA-256 of the files it read (`ctxsar run` fills it with
  /// experiment::provenanceJson). Empty: summary.json has no "provenance".
  std::string provenance_json;
  /// Live mode (docs/mission.md, "Timing"): the context loop (R, logging, reloads) runs on its
  /// own thread; the S loop posts each snapshot and applies each cycle's decisions at the first
  /// S step after they are ready, never waiting for R. Not reproducible. Requires realtime > 0
  /// (`ctxsar run` sets it whenever --realtime > 0).
  bool threaded_context = false;
  /// Hot reload: the rule file is polled (modification time and size) at each context cycle;
  /// a changed file is reloaded, validated first, and a {"type": "reload"} line is logged.
  bool watch_rules = true;
  std::filesystem::path out_dir;  ///< empty: nothing is written
  /// Events and faults injected into the simulator on top of the world's own (docs/simulation.md).
  std::vector<sim::SimEvent> events;
  /// Replaces the world's start (world frame); it must be on the floor (InputError otherwise).
  std::optional<sim::Pose2> start;
  /// Throws ctxsar::InputError naming the first bad field.
  void validate() const;
};

/// Ground truth and the robot's counters at a context cycle's snapshot (for scenario checks).
struct CycleMetrics {
  double explored_m2 = 0.0;  ///< known area of the robot's map
  std::size_t victims_photographed = 0;
  std::size_t victims_detected = 0;  ///< confirmed detections (false positives included)
  double battery = 1.0;              ///< in [0, 1]
  bool stalled = false;              ///< the true robot is stalled (the simulator's truth)
  std::size_t stalls = 0;            ///< true stalls so far
  double distance_m = 0.0;           ///< driven by the true robot
  bool alive = true;
  bool in_comm = false;  ///< within a station's range now
};

/// What one context cycle saw, decided, and what the modules run with afterwards.
struct CycleRecord {
  context::SnapshotPtr snapshot;
  context::Decisions decisions;
  bool ok = true;  ///< false: the cycle failed and the previous decisions stayed in force
  std::string error;
  ModuleParams applied;  ///< read back from the modules once the decisions were applied
  CycleMetrics metrics;  ///< taken with the snapshot
};

/// Period of MissionSummary::explored_timeline (simulated seconds).
inline constexpr double kTimelinePeriodS = 10.0;

/// Where a mission's wall-clock time went (seconds of run()'s thread, measured with
/// steady_clock around each module's call; reported, never used by the mission).
struct MissionProfile {
  double sim_s = 0.0;         ///< Simulator::step: physics, hazards, every sensor
  double scan_match_s = 0.0;  ///< ScanMatcher::update
  double mapping_s = 0.0;     ///< OccupancyMapper::integrate
  double elevation_s = 0.0;   ///< OctoMap integration and detection ahead
  double frontiers_s = 0.0;   ///< FrontierExplorer::update
  double navigation_s = 0.0;  ///< Navigator::update: planning, path checks, following
  double victims_s = 0.0;     ///< VictimManager::update (photos included)
  double snapshot_s = 0.0;    ///< building the context snapshot (S → Td/c)
  double reasoning_s = 0.0;   ///< Reasoner::cycle (R)
  double logging_s = 0.0;     ///< snapshots.jsonl and decisions.jsonl
  std::size_t plans = 0;      ///< planner calls (Navigator::stats)
  std::size_t plans_failed = 0;
  std::map<std::string, std::size_t> plans_by_status;  ///< "no_path_found": n, ... (non-zero)
  std::uint64_t plan_iterations = 0;
  std::size_t frontier_updates = 0;
  std::size_t frontiers_timed_out = 0;  ///< frontier goals given up for lack of progress
  std::size_t recoveries = 0;  ///< the navigator's failure recoveries (clear, spin, back up)
};

/// The outcome of run().
struct MissionSummary {
  std::uint64_t seed = 0;
  std::string rules;
  std::string world;
  double duration_s = 0.0;
  double hazard_scale = 1.0;  ///< MissionOptions::hazard_scale
  sim::SimOverrides sim_overrides;  ///< MissionOptions::sim_overrides (summary.json: sim_options)
  robot::RobotOverrides robot_overrides;  ///< MissionOptions::robot_overrides (summary.json: robot_options)
  std::string provenance_json;      ///< MissionOptions::provenance_json (summary.json: provenance)
  double end_time_s = 0.0;  ///< when the loop stopped (duration, or the robot's end)
  /// Known area of the robot's map (m²) at the checkpoints 300, 600, 900 s that the mission
  /// reached or outlived (a dead robot's map stays as it was).
  std::map<int, double> explored_m2;
  double explored_final_m2 = 0.0;
  /// (t_s, explored m²) every kTimelinePeriodS of simulated time, from t = 0 to the end.
  std::vector<std::pair<double, double>> explored_timeline;
  /// Confirmed detections (the robot's count; false positives included, as a robot would).
  std::size_t victims_detected = 0;
  std::size_t victims_photographed = 0;
  /// Photographed victims whose photo reached a communication station: the robot was within a
  /// station's range at some step after the photo.
  std::size_t victims_reported = 0;
  std::size_t victims_confirmed = 0;  ///< = victims_detected (kept for older scripts)
  std::size_t photos_taken = 0;
  double time_to_live_s = 0.0;  ///< the onset of the fatal hazard, or end_time_s if it survived
  bool alive = true;
  std::string fate;      ///< "alive", "fell_in_hole", "rolled_over", "stall_timeout"
  bool stalled = false;  ///< the mission ended in an unsolvable stall
  std::size_t stalls = 0;
  double distance_m = 0.0;
  double battery = 1.0;
  std::size_t cycles = 0;
  std::size_t failed_cycles = 0;
  std::size_t parameter_changes = 0;  ///< lines of type "change" in decisions.jsonl
  std::size_t reloads = 0;            ///< rule reloads tried (lines of type "reload")
  std::size_t failed_reloads = 0;     ///< of which refused (the last good rules stayed)
  /// Threaded context loop only: snapshots replaced before R could start on them.
  std::size_t skipped_cycles = 0;
  double wall_s = 0.0;                ///< wall-clock time of run() (reported, never used)
  double pictures_s = 0.0;            ///< of which drawing map.png and timeline.png
  /// Outputs that could not be written (a picture); the data files are written regardless.
  std::vector<std::string> warnings;
  MissionProfile profile;
  /// One JSON object (the shape of summary.json).
  std::string toJson() const;
};

/// One S step of a mission: the simulator's ground truth next to the robot's estimate (for
/// invariant tests and tools; nothing in the mission reads it back).
struct StepRecord {
  double time_s = 0.0;    ///< simulated time of the step
  double true_x_m = 0.0;  ///< the simulator's true pose (world frame, m, rad)
  double true_y_m = 0.0;
  double true_yaw_rad = 0.0;
  double estimated_x_m = 0.0;  ///< the robot's estimate (scan matcher on odometry)
  double estimated_y_m = 0.0;
  double explored_m2 = 0.0;  ///< OccupancyMapper::exploredAreaM2 after the step
  bool alive = true;         ///< false once a fatal hazard ended the mission
};

/// One mission. Owned by the thread that calls run().
class Mission {
 public:
  /// Loads the world, its a priori map and the rules. Throws ctxsar::InputError for a missing
  /// or bad world, or a rule file that does not load (the message lists file:line
  /// diagnostics). The runtime must outlive the mission.
  Mission(const context::PrologRuntime& runtime, MissionOptions options);
  ~Mission();
  Mission(const Mission&) = delete;
  Mission& operator=(const Mission&) = delete;

  /// Called after every context cycle, on run()'s thread.
  void onCycle(std::function<void(const CycleRecord&)> callback);
  /// Called after every simulator step (not at time 0), on run()'s thread.
  void onStep(std::function<void(const StepRecord&)> callback);

  /// Called after every reload of the rule file (hot reload), on the thread that runs the
  /// context loop (run()'s, or the context thread in live mode). Set before run().
  void onReload(std::function<void(const ReloadRecord&)> callback);

  /// Live control (pause, step, resume, stop; docs/live.md). Call before run(); the control
  /// must outlive run(). run() calls control.ended() when it returns or throws.
  void attach(MissionControl& control);

  /// The reasoner holding the rules in force (thread-safe evaluate(), for a prompt's why/1).
  const context::Reasoner& reasoner() const;

  /// Runs the mission to its end and writes snapshots.jsonl, decisions.jsonl (each line
  /// flushed as written), map.png, timeline.png and, last, summary.json to out_dir. Call once.
  /// Throws ctxsar::InputError when out_dir cannot be written.
  MissionSummary run();

  /// The latest snapshot (a snapshot at time 0 before run()).
  const LiveContextSource& contextSource() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// One line of snapshots.jsonl: {"snapshot": ..., "decisions": ...}, the decisions in the shape
/// of `ctxsar rules eval --json`.
std::string cycleRecordJson(const context::ContextSnapshot& snapshot,
                            const context::Decisions& decisions);
/// The same line, through a writer that keeps the text of the history samples it wrote before
/// (one writer per snapshots.jsonl; context::SnapshotJsonWriter).
std::string cycleRecordJson(const context::ContextSnapshot& snapshot,
                            const context::Decisions& decisions,
                            context::SnapshotJsonWriter& writer);

}  // namespace ctxsar::mission
