#pragma once
/// @file
/// Reading and writing context snapshots as JSON (DESIGN §3.3).

#include <ctxsar/context/snapshot.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ctxsar::context {

/// Loads a priori maps by absolute path; the JSON reader asks it for the snapshot's `map`.
/// Implementations cache, so that a million-cell map is loaded once per process.
using MapLoader = std::function<std::shared_ptr<const world::AprioriMap>(const std::filesystem::path&)>;

/// A MapLoader that caches maps by absolute path (thread-safe).
MapLoader cachingMapLoader();

/// Parses a snapshot. `source` names the input in messages (a file name); `base_dir` resolves a
/// relative `map`. Throws ctxsar::InputError "source:line: ..." on malformed JSON, a missing
/// required key (time, robot_pose, map), or a value of the wrong type or shape (the message
/// names the key path, e.g. /battery/1, and what was expected), and when the map fails to load.
/// A null `loader` leaves ContextSnapshot::map empty (the path is still checked to be a string).
ContextSnapshot parseSnapshot(std::string_view json_text, std::string_view source,
                              const std::filesystem::path& base_dir, const MapLoader& loader);

/// Reads a snapshot file (relative `map` against the file's folder).
ContextSnapshot loadSnapshotFile(const std::filesystem::path& file, const MapLoader& loader);

/// Writes a snapshot as one line of JSON (map_path written as held): nlohmann::json's compact
/// dump of the snapshot object, keys in its (sorted) order, byte for byte.
std::string toJson(const ContextSnapshot& snapshot);

/// Writes snapshots exactly as toJson() does, remembering the text of the history samples it
/// wrote last: a mission's consecutive snapshots share most of their pose and battery histories
/// (windows that slide by a sample a cycle), so a sample is formatted once rather than once per
/// cycle it stays in the window. Not thread-safe; one writer per stream of snapshots.
class SnapshotJsonWriter {
 public:
  std::string write(const ContextSnapshot& snapshot);
  /// Appends the JSON of `snapshot` to `out`.
  void append(std::string& out, const ContextSnapshot& snapshot);

 private:
  std::vector<std::pair<PoseSample, std::string>> poses_;
  std::vector<std::pair<BatterySample, std::string>> battery_;
};

}  // namespace ctxsar::context
