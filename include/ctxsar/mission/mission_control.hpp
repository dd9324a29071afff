#pragma once
/// @file
/// Live control of a running mission (docs/live.md): pause, step, resume and stop, and what a
/// Prolog prompt reads of it (context::LiveRobot).

#include <ctxsar/context/live_robot.hpp>
#include <ctxsar/context/reasoner.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>

namespace ctxsar::mission {

class LiveContextSource;

/// Shared by a mission (which calls the "mission side" functions from run()'s thread) and any
/// number of query threads (the context::LiveRobot functions and requestStop()). Thread-safe.
/// Attach it to a mission with Mission::attach() before run(); it must outlive run().
///
/// The mission parks only at context-cycle boundaries: right after the decisions of the
/// snapshot at t were applied, before the S step that follows. Parked, the latest snapshot is
/// the one at t and the decisions in force are those computed on it.
class MissionControl final : public context::LiveRobot {
 public:
  MissionControl() = default;
  MissionControl(const MissionControl&) = delete;
  MissionControl& operator=(const MissionControl&) = delete;

  // --- the mission side (Mission::attach and run()) -------------------------------------
  /// What the mission publishes to; called by Mission::attach. Pointers are borrowed.
  void bind(const LiveContextSource* source, const context::Reasoner* reasoner,
            std::filesystem::path decisions_log, std::string mode);
  /// At a cycle boundary: true when the mission must park now (a pause, or a step's budget
  /// used up). Counts the boundary against a step's budget.
  bool parkNow();
  /// Parks until resume(), step() or requestStop(); returns the wall-clock seconds parked.
  double park(double t_s);
  /// The decisions of one cycle were applied to the modules.
  void applied(context::SnapshotPtr snapshot, const context::Decisions& decisions);
  /// The mission is over (its outputs are written); wakes every waiter.
  void ended();
  /// True once requestStop() was called: the mission ends at its next S step.
  bool stopRequested() const;

  // --- any thread ------------------------------------------------------------------------
  /// Ends the mission cleanly (it writes its outputs); wakes a parked mission.
  void requestStop();
  /// True once the mission has ended.
  bool hasEnded() const;

  context::SnapshotPtr snapshot() const override;
  context::InForce inForce() const override;
  /// Throws ctxsar::LogicError before bind().
  const context::Reasoner& reasoner() const override;
  std::vector<std::string> recentEvents(std::size_t n) const override;
  context::LiveStatus status() const override;
  void pause(const std::function<bool()>& cancelled) override;
  void step(int cycles, const std::function<bool()>& cancelled) override;
  void resume() override;

 private:
  /// Waits (polling `cancelled`) until parked with a park count above `after`, or ended.
  void waitParked(std::unique_lock<std::mutex>& lock, std::uint64_t after,
                  const std::function<bool()>& cancelled);

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  const LiveContextSource* source_ = nullptr;
  const context::Reasoner* reasoner_ = nullptr;
  std::filesystem::path log_;
  std::string mode_;
  int budget_ = -1;  ///< -1 run on; 0 park at the next boundary; n: park after n boundaries
  bool parked_ = false;
  bool ended_ = false;
  std::atomic<bool> stop_{false};
  std::uint64_t parks_ = 0;
  std::uint64_t cycles_ = 0;
  context::InForce in_force_;
};

}  // namespace ctxsar::mission
