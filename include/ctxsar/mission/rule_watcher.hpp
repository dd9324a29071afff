#pragma once
/// @file
/// Hot reload of a rule file (docs/live.md): notices that the file was saved again by polling
/// its modification time and size, once per context cycle.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ctxsar::mission {

/// One reload of the rules during a mission, as decisions.jsonl records it:
/// {"type": "reload", "t", "file", "ok", "error" (the first error, on failure), "errors"}.
struct ReloadRecord {
  double t_s = 0.0;  ///< the context cycle's time (simulated seconds)
  std::string file;
  bool ok = false;                  ///< true: the new rules are in force from this cycle on
  std::vector<std::string> errors;  ///< "file:line: message" each, when !ok (old rules kept)
  /// The line of decisions.jsonl.
  std::string toJson() const;
};

/// Polls one file. Polling at cycle boundaries, rather than inotify, keeps a stepped mission
/// reproducible: a save is seen at the first cycle after it, on the mission's own thread.
/// Owned by one thread.
class RuleWatcher {
 public:
  /// Remembers the file's current modification time and size (a missing file counts as a state).
  explicit RuleWatcher(std::filesystem::path file);
  /// True when the modification time or the size differs from the last call (or construction).
  bool changed();
  const std::filesystem::path& file() const { return file_; }

 private:
  struct Stamp {
    bool exists = false;
    std::int64_t mtime_ns = 0;
    std::uintmax_t size = 0;
    bool operator==(const Stamp&) const = default;
  };
  Stamp stamp() const;

  std::filesystem::path file_;
  Stamp last_;
};

}  // namespace ctxsar::mission
