#pragma once
/// @file
/// The live context source: the mission publishes the latest snapshot, readers (the context
/// loop, a REPL) take it.

#include <ctxsar/context/context_source.hpp>

#include <mutex>

namespace ctxsar::mission {

/// Holds the latest published snapshot (a shared_ptr swapped under a mutex). publish() and
/// snapshot() are thread-safe; a reader keeps the snapshot it took alive for as long as it
/// holds the pointer.
class LiveContextSource final : public context::ContextSource {
 public:
  /// `initial` must not be null (throws ctxsar::LogicError).
  explicit LiveContextSource(context::SnapshotPtr initial);
  /// Replaces the latest snapshot; null is refused (throws ctxsar::LogicError).
  void publish(context::SnapshotPtr snapshot);
  context::SnapshotPtr snapshot() const override;

 private:
  mutable std::mutex mutex_;
  context::SnapshotPtr latest_;
};

}  // namespace ctxsar::mission
