#include <ctxsar/core/error.hpp>
#include <ctxsar/mission/live_context_source.hpp>

namespace ctxsar::mission {

LiveContextSource::LiveContextSource(context::SnapshotPtr initial) : latest_(std::move(initial)) {
  if (!latest_) throw LogicError("LiveContextSource: the initial snapshot is null");
}

void LiveContextSource::publish(context::SnapshotPtr snapshot) {
  if (!snapshot) throw LogicError("LiveContextSource::publish: null snapshot");
  std::lock_guard lock(mutex_);
  latest_.swap(snapshot);  // the old one is released outside the lock, below, by `snapshot`
}

context::SnapshotPtr LiveContextSource::snapshot() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

}  // namespace ctxsar::mission
