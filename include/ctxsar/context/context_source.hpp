#pragma once
/// @file
/// Where a context cycle gets its snapshot: a JSON file now, the live simulator, or a recorded
/// mission for replay.

#include <ctxsar/context/snapshot.hpp>
#include <ctxsar/context/snapshot_json.hpp>

#include <filesystem>

namespace ctxsar::context {

/// A source of immutable context snapshots. snapshot() is thread-safe.
class ContextSource {
 public:
  virtual ~ContextSource() = default;
  /// The latest snapshot; never null.
  virtual SnapshotPtr snapshot() const = 0;
};

/// A snapshot read once from a JSON file.
class JsonContextSource final : public ContextSource {
 public:
  /// Throws ctxsar::InputError (see parseSnapshot).
  JsonContextSource(const std::filesystem::path& file, const MapLoader& loader);
  SnapshotPtr snapshot() const override { return snapshot_; }

 private:
  SnapshotPtr snapshot_;
};

}  // namespace ctxsar::context
