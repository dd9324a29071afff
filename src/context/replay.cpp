#include <ctxsar/context/replay.hpp>
#include <ctxsar/core/error.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <set>

namespace ctxsar::context {
namespace {

using nlohmann::json;

/// One recorded decision: its symbol and "file:line" or "default".
struct Recorded {
  std::string value;
  std::string rule;
};

/// A log line's recorded decisions, checked against the schema.
struct RecordedDecisions {
  std::vector<Recorded> params;                    ///< by schema index (per-frontier ones unused)
  std::vector<std::map<int, Recorded>> frontiers;  ///< by schema index: frontier id -> decision
};

std::string shown(const json& v) {
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

class LineReader {
 public:
  LineReader(const std::string& source, int line) : source_(source), line_(line) {}
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(source_, line_, path + ": " + what);
  }
  const std::string& string(const json& obj, const std::string& key,
                            const std::string& path) const {
    auto it = obj.find(key);
    if (it == obj.end()) fail(path + "/" + key, "missing required key");
    if (!it->is_string()) fail(path + "/" + key, "expected a string, got " + shown(*it));
    return it->get_ref<const std::string&>();
  }
  Recorded decision(const json& obj, const std::string& path) const {
    if (!obj.is_object()) fail(path, "expected {\"value\": ..., \"rule\": ...}, got " + shown(obj));
    return {string(obj, "value", path), string(obj, "rule", path)};
  }

 private:
  const std::string& source_;
  int line_;
};

RecordedDecisions readRecorded(const json& d, const Schema& schema, const LineReader& r) {
  if (!d.is_object())
    r.fail("/decisions",
           "expected an object keyed by parameter name (the shape of `rules eval --json`), got " +
               shown(d));
  for (const auto& [key, value] : d.items()) {
    (void)value;
    if (schema.indexOf(key) < 0)
      r.fail("/decisions/" + key, "unknown parameter (not in the schema)");
  }
  RecordedDecisions out;
  out.params.resize(schema.params().size());
  out.frontiers.resize(schema.params().size());
  for (int p = 0; p < static_cast<int>(schema.params().size()); ++p) {
    const ParamSpec& spec = schema.at(p);
    const std::string path = "/decisions/" + spec.name;
    auto it = d.find(spec.name);
    if (it == d.end())
      r.fail(path, "missing: the recorded decisions name every parameter of the schema");
    out.params[static_cast<std::size_t>(p)] = r.decision(*it, path);
    if (spec.scope != ParamScope::Frontier) continue;
    auto fs = it->find("frontiers");
    if (fs == it->end())
      r.fail(path + "/frontiers", "missing required key (a per-frontier parameter)");
    if (!fs->is_array()) r.fail(path + "/frontiers", "expected an array, got " + shown(*fs));
    auto& by_id = out.frontiers[static_cast<std::size_t>(p)];
    for (std::size_t i = 0; i < fs->size(); ++i) {
      const std::string fp = path + "/frontiers/" + std::to_string(i);
      const json& f = (*fs)[i];
      Recorded rec = r.decision(f, fp);
      auto id = f.find("id");
      if (id == f.end()) r.fail(fp + "/id", "missing required key");
      if (!id->is_number_integer()) r.fail(fp + "/id", "expected an integer, got " + shown(*id));
      if (!by_id.emplace(id->get<int>(), std::move(rec)).second)
        r.fail(fp + "/id", "duplicate frontier id " + std::to_string(id->get<int>()));
    }
  }
  return out;
}

// The byte ranges of the top-level values of a one-line JSON object, found by a scan that
// tracks strings and nesting only, so that the snapshot is parsed once, by parseSnapshot. Empty
// when the text is not such an object: the caller then parses it whole for nlohmann's message.
std::optional<std::map<std::string, std::string_view>> topLevelValues(std::string_view t) {
  std::size_t i = 0;
  auto ws = [&] {
    while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
  };
  auto skipString = [&]() -> bool {  // at '"'; leaves i after the closing quote
    for (++i; i < t.size(); ++i) {
      if (t[i] == '\\')
        ++i;
      else if (t[i] == '"')
        return ++i, true;
    }
    return false;
  };
  std::map<std::string, std::string_view> out;
  ws();
  if (i >= t.size() || t[i] != '{') return std::nullopt;
  ++i;
  for (;;) {
    ws();
    if (i >= t.size() || t[i] != '"') return std::nullopt;
    const std::size_t key_from = i + 1;
    if (!skipString()) return std::nullopt;
    std::string key(t.substr(key_from, i - 1 - key_from));
    if (key.find('\\') != std::string::npos) return std::nullopt;
    ws();
    if (i >= t.size() || t[i] != ':') return std::nullopt;
    ++i;
    ws();
    const std::size_t from = i;
    int depth = 0;
    for (; i < t.size(); ++i) {
      const char c = t[i];
      if (c == '"') {
        if (!skipString()) return std::nullopt;
        --i;
      } else if (c == '{' || c == '[') {
        ++depth;
      } else if (c == '}' || c == ']') {
        if (depth == 0) break;
        --depth;
      } else if (c == ',' && depth == 0) {
        break;
      }
    }
    if (i >= t.size() || depth != 0) return std::nullopt;
    std::size_t to = i;
    while (to > from && std::isspace(static_cast<unsigned char>(t[to - 1]))) --to;
    out[key] = t.substr(from, to - from);
    if (t[i] == '}') {
      ++i;
      ws();
      return i == t.size() ? std::optional(out) : std::nullopt;
    }
    ++i;  // ','
  }
}

}  // namespace

Replayer::Replayer(Reasoner& reasoner, MapLoader loader)
    : reasoner_(reasoner), loader_(std::move(loader)) {}

void Replayer::onCycleError(std::function<void(double, const std::string&)> handler) {
  on_cycle_error_ = std::move(handler);
}

void Replayer::replayLine(std::string_view text, const std::string& source, int line_no,
                          const std::filesystem::path& base_dir) {
  if (reasoner_.rulesFile().empty())
    throw LogicError("Replayer::replayLine: the reasoner has no rules loaded");
  const LineReader r(source, line_no);
  // Malformed JSON anywhere on the line: nlohmann's message for the whole line says where.
  auto malformed = [&]() -> InputError {
    json whole;
    try {
      whole = json::parse(text.begin(), text.end());
    } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1e999
      std::string what = e.what();
      if (auto pos = what.find("parse error"); pos != std::string::npos) what = what.substr(pos);
      return InputError(source, line_no,
                        "malformed JSON (expected one {\"snapshot\": ..., \"decisions\": ...} "
                        "object per line): " +
                            what);
    }
    return InputError(source, line_no,
                      "expected {\"snapshot\": {...}, \"decisions\": {...}}, got " + shown(whole));
  };
  const auto values = topLevelValues(text);
  if (!values) throw malformed();
  for (const auto& [key, value] : *values) {
    (void)value;
    if (key != "snapshot" && key != "decisions")
      r.fail("/" + key, "unknown key (expected snapshot, decisions)");
  }
  for (const char* key : {"snapshot", "decisions"})
    if (!values->contains(key)) r.fail(std::string("/") + key, "missing required key");
  json decisions;
  try {
    const std::string_view d = values->at("decisions");
    decisions = json::parse(d.begin(), d.end());
  } catch (const json::exception&) {
    throw malformed();
  }

  // The snapshot goes through the one snapshot reader (its checks and messages); its key paths
  // are prefixed with /snapshot and placed on the log's line.
  ContextSnapshot snapshot;
  try {
    snapshot = parseSnapshot(values->at("snapshot"), source, base_dir, loader_);
  } catch (const InputError& e) {
    if (e.message().starts_with("malformed JSON")) throw malformed();
    throw InputError(source, line_no,
                     e.message().starts_with("/") ? "/snapshot" + e.message() : e.message());
  }
  const auto schema = reasoner_.schema();
  const RecordedDecisions recorded = readRecorded(decisions, *schema, r);

  const CycleResult result = reasoner_.cycle(snapshot, EvalOptions{false, true, true});
  if (!result.ok) {
    ++report_.failed_cycles;
    if (on_cycle_error_) on_cycle_error_(snapshot.time_s, result.error);
  }
  const Decisions& ds = result.decisions;

  auto add = [&](const ParamSpec& spec, std::optional<int> frontier, const Recorded* rec,
                 const Decision* d) {
    ++report_.compared;
    // No decision for a frontier: the explorer takes the default.
    const std::string& dflt = spec.domain.at(static_cast<std::size_t>(spec.default_index)).symbol;
    const std::string& recorded_value = rec ? rec->value : dflt;
    const std::string& replayed_value = d ? ds.value(*d).symbol : dflt;
    if (recorded_value == replayed_value) return;
    ReplayDifference diff;
    diff.time_s = snapshot.time_s;
    diff.line = line_no;
    diff.param = spec.name;
    diff.frontier_id = frontier;
    diff.recorded = recorded_value;
    diff.replayed = replayed_value;
    diff.recorded_rule = rec ? rec->rule : "";
    diff.replayed_rule = d ? ds.ruleOf(*d) : "";
    report_.differences.push_back(std::move(diff));
  };

  for (const Decision& d : ds.params)
    add(ds.spec(d), std::nullopt, &recorded.params[static_cast<std::size_t>(d.param)], &d);
  for (int p : schema->frontierParams()) {
    const auto& rec_by_id = recorded.frontiers[static_cast<std::size_t>(p)];
    std::set<int> ids;  // both sides' frontiers: they differ only when a cycle failed
    for (const auto& [id, rec] : rec_by_id) ids.insert(id);
    for (const auto& f : ds.frontiers) ids.insert(f.frontier_id);
    for (int id : ids) {
      auto it = rec_by_id.find(id);
      const Decision* d = ds.frontierDecision(id, schema->at(p).name);
      add(schema->at(p), id, it == rec_by_id.end() ? nullptr : &it->second, d);
    }
  }
  ++report_.cycles;
}

const ReplayReport& Replayer::replayFile(const std::filesystem::path& log) {
  std::ifstream in(log, std::ios::binary);
  if (!in) throw InputError(log.string(), 0, "cannot open the log");
  const std::string source = log.string();
  const std::filesystem::path base = std::filesystem::absolute(log).parent_path();
  std::string line;
  int line_no = 0, replayed = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (std::all_of(line.begin(), line.end(), [](unsigned char c) { return std::isspace(c); }))
      continue;
    replayLine(line, source, line_no, base);
    ++replayed;
  }
  if (in.bad()) throw InputError(source, line_no, "read error");
  if (replayed == 0)
    throw InputError(source, 0, "no cycle recorded (expected one JSON line per context cycle)");
  return report_;
}

std::filesystem::path resolveReplayLog(const std::filesystem::path& file_or_folder) {
  std::error_code ec;
  if (std::filesystem::is_directory(file_or_folder, ec)) {
    auto log = file_or_folder / "snapshots.jsonl";
    if (!std::filesystem::is_regular_file(log, ec))
      throw InputError(file_or_folder.string(), 0,
                       "no snapshots.jsonl in this folder (expected a mission output folder or a "
                       "snapshots.jsonl)");
    return log;
  }
  if (!std::filesystem::exists(file_or_folder, ec))
    throw InputError(
        file_or_folder.string(), 0,
        "no such file or folder (expected a snapshots.jsonl or a mission output folder)");
  return file_or_folder;
}

}  // namespace ctxsar::context
