#pragma once
// Internal to the mission: the threaded context loop of live mode (docs/mission.md, "Timing").
// The S loop posts snapshots and takes finished cycles; it never waits for R.

#include <ctxsar/context/snapshot.hpp>

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

namespace ctxsar::mission {

/// Runs `Job` on its own thread, one snapshot at a time. post() and take() only swap a pointer
/// under a mutex the worker never holds while a job runs.
template <typename Result>
class ContextWorker {
 public:
  using Job = std::function<Result(const context::SnapshotPtr&)>;

  explicit ContextWorker(Job job) : job_(std::move(job)), thread_([this] { run(); }) {}
  ~ContextWorker() { finish(); }
  ContextWorker(const ContextWorker&) = delete;
  ContextWorker& operator=(const ContextWorker&) = delete;

  /// Hands a snapshot to the context loop. A snapshot posted before and not started yet is
  /// replaced (the context loop could not keep up: that cycle is skipped and counted).
  void post(context::SnapshotPtr snapshot) {
    std::lock_guard lock(mutex_);
    if (next_) ++skipped_;
    next_ = std::move(snapshot);
    cv_.notify_all();
  }

  /// The latest finished cycle not taken yet, if any (an older untaken one is dropped).
  std::optional<Result> take() {
    std::lock_guard lock(mutex_);
    std::optional<Result> out = std::move(done_);
    done_.reset();
    return out;
  }

  /// Waits until every posted snapshot has been processed (used when parking and at the end).
  void drain() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return !next_ && !busy_; });
  }

  /// Drains, then stops and joins the thread. Idempotent.
  void finish() {
    if (!thread_.joinable()) return;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return !next_ && !busy_; });
      stop_ = true;
      cv_.notify_all();
    }
    thread_.join();
  }

  std::size_t skipped() const {
    std::lock_guard lock(mutex_);
    return skipped_;
  }

 private:
  void run() {
    std::unique_lock lock(mutex_);
    for (;;) {
      cv_.wait(lock, [&] { return stop_ || next_; });
      if (!next_) return;  // stop_, nothing left
      context::SnapshotPtr snap = std::move(next_);
      next_.reset();
      busy_ = true;
      lock.unlock();
      Result r = job_(snap);
      lock.lock();
      done_ = std::move(r);
      busy_ = false;
      cv_.notify_all();
    }
  }

  Job job_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  context::SnapshotPtr next_;
  std::optional<Result> done_;
  bool busy_ = false;
  bool stop_ = false;
  std::size_t skipped_ = 0;
  std::thread thread_;  // last: started once the members above exist
};

}  // namespace ctxsar::mission
