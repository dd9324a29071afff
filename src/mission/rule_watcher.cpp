#include <ctxsar/mission/rule_watcher.hpp>

#include <nlohmann/json.hpp>

#include <sys/stat.h>

namespace ctxsar::mission {

std::string ReloadRecord::toJson() const {
  nlohmann::ordered_json j;
  j["type"] = "reload";
  j["t"] = t_s;
  j["file"] = file;
  j["ok"] = ok;
  if (!ok) {
    j["error"] = errors.empty() ? std::string("the rule file does not load") : errors.front();
    j["errors"] = errors;
  }
  return j.dump();
}

RuleWatcher::RuleWatcher(std::filesystem::path file) : file_(std::move(file)), last_(stamp()) {}

bool RuleWatcher::changed() {
  const Stamp now = stamp();
  if (now == last_) return false;
  last_ = now;
  return true;
}

RuleWatcher::Stamp RuleWatcher::stamp() const {
  struct stat st {};
  Stamp s;
  if (::stat(file_.c_str(), &st) != 0) return s;
  s.exists = true;
  s.mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  s.size = static_cast<std::uintmax_t>(st.st_size);
  return s;
}

}  // namespace ctxsar::mission
