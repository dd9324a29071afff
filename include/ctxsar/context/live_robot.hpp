#pragma once
/// @file
/// What a Prolog prompt sees of a running robot (docs/live.md): its latest snapshot, the
/// decisions in force, the rules, and pause / step / resume. Implemented by the mission layer
/// (mission::MissionControl); read by the prompt and the loopback server (PrologShell).

#include <ctxsar/context/decisions.hpp>
#include <ctxsar/context/snapshot.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ctxsar::context {

class Reasoner;

/// A robot's state as a prompt reports it.
struct LiveStatus {
  double time_s = 0.0;       ///< the latest published snapshot's time (simulated s)
  bool paused = false;       ///< parked at a context-cycle boundary by pause/0 or step/0,1
  bool ended = false;        ///< the mission is over (its outputs are written)
  std::uint64_t cycles = 0;  ///< context cycles applied so far
  std::string rules_file;    ///< the rule file in force
  std::uint64_t rules_generation = 0;  ///< successful loads (1 + reloads)
  std::string mode;                    ///< "stepped" or "threaded" (docs/mission.md)
};

/// The decisions the robot's modules run with, and the snapshot they were decided on.
struct InForce {
  SnapshotPtr snapshot;  ///< null before the first cycle (then the decisions are the defaults)
  Decisions decisions;
};

/// A live robot, queried from any thread. Every function is thread-safe and returns without
/// waiting for the robot's loops, except pause() and step(), which wait until the robot is
/// parked (documented there). No implementation may hold a lock the robot's loops need while
/// a caller's query runs: callers get copies and shared pointers to immutable snapshots.
class LiveRobot {
 public:
  virtual ~LiveRobot() = default;

  /// The latest published snapshot; never null.
  virtual SnapshotPtr snapshot() const = 0;
  /// The decisions in force and their snapshot.
  virtual InForce inForce() const = 0;
  /// The reasoner holding the rules in force (its evaluate() is thread-safe).
  virtual const Reasoner& reasoner() const = 0;
  /// The last `n` lines of the mission's decisions.jsonl (changes, reloads, failed cycles).
  virtual std::vector<std::string> recentEvents(std::size_t n) const = 0;
  virtual LiveStatus status() const = 0;

  /// Asks the robot to park at its next context-cycle boundary and waits until it has (or the
  /// mission ended, or `cancelled()` returns true; it is polled every few tens of ms).
  virtual void pause(const std::function<bool()>& cancelled) = 0;
  /// Lets the robot run `cycles` (>= 1) more context periods, then park; waits as pause().
  virtual void step(int cycles, const std::function<bool()>& cancelled) = 0;
  /// Lets the robot run on. Returns at once.
  virtual void resume() = 0;
};

}  // namespace ctxsar::context
