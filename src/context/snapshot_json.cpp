#include <ctxsar/context/context_source.hpp>
#include <ctxsar/context/json_text.hpp>
#include <ctxsar/context/snapshot_json.hpp>
#include <ctxsar/core/error.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

namespace ctxsar::context {
namespace {

using nlohmann::json;

int lineOfByte(std::string_view text, std::size_t byte);

// The line of the value at a JSON pointer path ("/battery/1/0"), found by re-reading the text
// with nlohmann's SAX interface through an iterator that counts the characters consumed. Only
// used on the error path, so a good snapshot is parsed once. 0 when the path is not found.
class LineFinder : public nlohmann::json_sax<nlohmann::json> {
 public:
  LineFinder(std::string_view text, std::string path) : text_(text), target_(std::move(path)) {}

  int find() {
    Counting first{text_.data(), &consumed_}, last{text_.data() + text_.size(), &consumed_};
    nlohmann::json::sax_parse(first, last, this, nlohmann::json::input_format_t::json, false);
    return found_ ? lineOfByte(text_, byte_) : 0;
  }

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    if (!value(true)) return false;
    stack_.push_back({false, 0, {}});
    return true;
  }
  bool key(string_t& k) override {
    stack_.back().key = k;
    return true;
  }
  bool end_object() override { return pop(); }
  bool start_array(std::size_t) override {
    if (!value(true)) return false;
    stack_.push_back({true, 0, {}});
    return true;
  }
  bool end_array() override { return pop(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

 private:
  // An input iterator over the text that counts how far the parser has read.
  struct Counting {
    using iterator_category = std::input_iterator_tag;
    using value_type = char;
    using difference_type = std::ptrdiff_t;
    using pointer = const char*;
    using reference = const char&;
    const char* p;
    std::size_t* consumed;
    reference operator*() const { return *p; }
    Counting& operator++() {
      ++p;
      ++*consumed;
      return *this;
    }
    bool operator==(const Counting& o) const { return p == o.p; }
    bool operator!=(const Counting& o) const { return p != o.p; }
  };
  struct Level {
    bool array;
    std::size_t index;
    std::string key;
  };

  std::string path() const {
    std::string out;
    for (const auto& l : stack_) out += "/" + (l.array ? std::to_string(l.index) : l.key);
    return out.empty() ? "/" : out;
  }
  // A value starts (or, for a scalar, has just been read) at the current position. An array's
  // index moves on after a scalar here, after a container when it closes (pop).
  bool value(bool container = false) {
    if (!stack_.empty() && path() == target_) {
      found_ = true;
      byte_ = consumed_ > 0 ? consumed_ - 1 : 0;
      return false;  // stop parsing
    }
    if (!container && !stack_.empty() && stack_.back().array) ++stack_.back().index;
    return true;
  }
  bool pop() {
    stack_.pop_back();
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
    return true;
  }

  std::string_view text_;
  std::string target_;
  std::vector<Level> stack_;
  std::size_t consumed_ = 0, byte_ = 0;
  bool found_ = false;
};

// Reads one snapshot with a running JSON pointer, so that every error names the key path and,
// found from the text on the error path, its line.
class Reader {
 public:
  Reader(std::string_view source, std::string_view text) : source_(source), text_(text) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    // A missing key has no position of its own: name the line of its object instead.
    std::string at = path;
    int line = LineFinder(text_, at).find();
    while (line == 0 && at.size() > 1) {
      at = at.substr(0, at.rfind('/'));
      line = at.empty() ? 0 : LineFinder(text_, at).find();
    }
    throw InputError(std::string(source_), line > 0 ? line : 1, path + ": " + what);
  }

  static std::string shown(const json& v) {
    std::string s = v.dump();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return s;
  }

  double number(const json& v, const std::string& path) const {
    if (!v.is_number()) fail(path, "expected a number, got " + shown(v));
    double d = v.get<double>();
    if (!std::isfinite(d)) fail(path, "expected a finite number");
    return d;
  }

  int integer(const json& v, const std::string& path) const {
    if (!v.is_number_integer()) fail(path, "expected an integer, got " + shown(v));
    auto i = v.get<std::int64_t>();
    if (i < INT32_MIN || i > INT32_MAX) fail(path, "integer out of range");
    return static_cast<int>(i);
  }

  bool boolean(const json& v, const std::string& path) const {
    if (!v.is_boolean()) fail(path, "expected true or false, got " + shown(v));
    return v.get<bool>();
  }

  const json& array(const json& v, const std::string& path, std::size_t min_size = 0,
                    std::size_t max_size = SIZE_MAX) const {
    if (!v.is_array()) fail(path, "expected an array, got " + shown(v));
    if (v.size() < min_size || v.size() > max_size) {
      std::string want = min_size == max_size ? std::to_string(min_size)
                                              : std::to_string(min_size) + ".." +
                                                    (max_size == SIZE_MAX ? std::string("") : std::to_string(max_size));
      fail(path, "expected an array of " + want + " elements, got " + std::to_string(v.size()));
    }
    return v;
  }

  Point2 point(const json& v, const std::string& path) const {
    array(v, path, 2, 2);
    return {number(v[0], path + "/0"), number(v[1], path + "/1")};
  }

 private:
  std::string_view source_;
  std::string_view text_;
};

int lineOfByte(std::string_view text, std::size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(byte), '\n'));
}

template <typename T, typename Less>
void requireSorted(const Reader& r, const std::vector<T>& v, const std::string& path, Less less) {
  for (std::size_t i = 1; i < v.size(); ++i)
    if (less(v[i], v[i - 1])) r.fail(path + "/" + std::to_string(i), "samples must be in time order");
}

}  // namespace

MapLoader cachingMapLoader() {
  struct Cache {
    std::mutex mutex;
    std::map<std::filesystem::path, std::shared_ptr<const world::AprioriMap>> maps;
  };
  auto cache = std::make_shared<Cache>();
  return [cache](const std::filesystem::path& file) {
    std::lock_guard lock(cache->mutex);
    auto& slot = cache->maps[file];
    if (!slot) slot = std::make_shared<const world::AprioriMap>(world::AprioriMap::load(file));
    return slot;
  };
}

ContextSnapshot parseSnapshot(std::string_view text, std::string_view source,
                              const std::filesystem::path& base_dir, const MapLoader& loader) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    if (auto pos = what.find("parse error"); pos != std::string::npos) what = what.substr(pos);
    throw InputError(std::string(source), lineOfByte(text, e.byte > 0 ? e.byte - 1 : 0), "malformed JSON: " + what);
  } catch (const json::out_of_range& e) {
    // A number beyond double's range ("1e999"): nlohmann names the literal but not its offset.
    std::string what = e.what();
    int line = 0;
    if (auto q = what.find('\''); q != std::string::npos) {
      const std::string literal = what.substr(q + 1, what.rfind('\'') - q - 1);
      if (auto at = text.find(literal); !literal.empty() && at != std::string_view::npos) line = lineOfByte(text, at);
    }
    if (auto pos = what.find("number overflow"); pos != std::string::npos) what = what.substr(pos);
    throw InputError(std::string(source), line, "malformed JSON: " + what + " (expected a number within double's range)");
  }
  Reader r(source, text);
  if (!doc.is_object()) r.fail("/", "expected a JSON object {\"time\": ..., \"robot_pose\": ..., \"map\": ...}");

  static const char* kKnown[] = {"time",   "map",        "robot_pose", "pose_history", "battery",  "stalls",
                                 "plan",   "detections", "current_victim", "elevation", "critical", "frontiers"};
  for (const auto& [key, value] : doc.items()) {
    (void)value;
    if (std::find(std::begin(kKnown), std::end(kKnown), key) == std::end(kKnown))
      r.fail("/" + key, "unknown key (expected one of time, map, robot_pose, pose_history, battery, stalls, plan, "
                        "detections, current_victim, elevation, critical, frontiers)");
  }
  for (const char* required : {"time", "robot_pose", "map"})
    if (!doc.contains(required)) r.fail(std::string("/") + required, "missing required key");

  ContextSnapshot s;
  s.time_s = r.number(doc["time"], "/time");
  const json& pose = r.array(doc["robot_pose"], "/robot_pose", 3, 3);
  s.robot_pose = {r.number(pose[0], "/robot_pose/0"), r.number(pose[1], "/robot_pose/1"),
                  r.number(pose[2], "/robot_pose/2")};

  if (!doc["map"].is_string()) r.fail("/map", "expected a path string, got " + Reader::shown(doc["map"]));
  std::filesystem::path map_path = doc["map"].get<std::string>();
  if (map_path.is_relative()) map_path = base_dir / map_path;
  map_path = map_path.lexically_normal();
  s.map_path = map_path.string();
  if (loader) {
    try {
      s.map = loader(map_path);
    } catch (const InputError& e) {
      r.fail("/map", std::string("cannot load the a priori map: ") + e.what());
    }
  }

  if (doc.contains("pose_history")) {
    const json& a = r.array(doc["pose_history"], "/pose_history");
    for (std::size_t i = 0; i < a.size(); ++i) {
      std::string p = "/pose_history/" + std::to_string(i);
      r.array(a[i], p, 4, 4);
      s.pose_history.push_back({r.number(a[i][0], p + "/0"),
                                {r.number(a[i][1], p + "/1"), r.number(a[i][2], p + "/2"), r.number(a[i][3], p + "/3")}});
    }
    requireSorted(r, s.pose_history, "/pose_history", [](auto& a1, auto& b1) { return a1.time_s < b1.time_s; });
  }
  if (doc.contains("battery")) {
    const json& a = r.array(doc["battery"], "/battery");
    for (std::size_t i = 0; i < a.size(); ++i) {
      std::string p = "/battery/" + std::to_string(i);
      r.array(a[i], p, 2, 2);
      double level = r.number(a[i][1], p + "/1");
      if (level < 0.0 || level > 1.0) r.fail(p + "/1", "a battery level is in [0, 1]");
      s.battery.push_back({r.number(a[i][0], p + "/0"), level});
    }
    requireSorted(r, s.battery, "/battery", [](auto& a1, auto& b1) { return a1.time_s < b1.time_s; });
  }
  if (doc.contains("stalls")) {
    const json& a = r.array(doc["stalls"], "/stalls");
    for (std::size_t i = 0; i < a.size(); ++i) {
      std::string p = "/stalls/" + std::to_string(i);
      r.array(a[i], p, 2, 2);
      StallInterval st{r.number(a[i][0], p + "/0"), std::nullopt};
      if (!a[i][1].is_null()) {
        st.to_s = r.number(a[i][1], p + "/1");
        if (*st.to_s < st.from_s) r.fail(p, "a stall ends after it starts");
      }
      s.stalls.push_back(st);
    }
  }
  if (doc.contains("plan")) {
    const json& a = r.array(doc["plan"], "/plan");
    for (std::size_t i = 0; i < a.size(); ++i) s.plan.push_back(r.point(a[i], "/plan/" + std::to_string(i)));
  }
  if (doc.contains("detections")) {
    const json& a = r.array(doc["detections"], "/detections");
    for (std::size_t i = 0; i < a.size(); ++i) {
      std::string p = "/detections/" + std::to_string(i);
      if (!a[i].is_object()) r.fail(p, "expected {\"id\": N, \"pos\": [x, y], \"z\": h}");
      for (const char* k : {"id", "pos"})
        if (!a[i].contains(k)) r.fail(p + "/" + k, "missing required key");
      Detection d{r.integer(a[i]["id"], p + "/id"), r.point(a[i]["pos"], p + "/pos"), 0.0};
      if (a[i].contains("z")) d.z_m = r.number(a[i]["z"], p + "/z");
      if (s.detection(d.id)) r.fail(p + "/id", "duplicate detection id " + std::to_string(d.id));
      s.detections.push_back(d);
    }
  }
  if (doc.contains("current_victim") && !doc["current_victim"].is_null())
    s.current_victim = r.integer(doc["current_victim"], "/current_victim");
  if (doc.contains("elevation")) {
    const json& e = doc["elevation"];
    if (!e.is_object()) r.fail("/elevation", "expected {\"small_ramp\": bool, \"big_ramp\": bool, \"hole_ahead\": bool}");
    for (const auto& [key, value] : e.items()) {
      if (key == "small_ramp") s.elevation.small_ramp = r.boolean(value, "/elevation/small_ramp");
      else if (key == "big_ramp") s.elevation.big_ramp = r.boolean(value, "/elevation/big_ramp");
      else if (key == "hole_ahead") s.elevation.hole_ahead = r.boolean(value, "/elevation/hole_ahead");
      else r.fail("/elevation/" + key, "unknown key (expected small_ramp, big_ramp, hole_ahead)");
    }
  }
  if (doc.contains("critical")) {
    const json& a = r.array(doc["critical"], "/critical");
    for (std::size_t i = 0; i < a.size(); ++i) s.critical.push_back(r.point(a[i], "/critical/" + std::to_string(i)));
  }
  if (doc.contains("frontiers")) {
    const json& a = r.array(doc["frontiers"], "/frontiers");
    for (std::size_t i = 0; i < a.size(); ++i) {
      std::string p = "/frontiers/" + std::to_string(i);
      if (!a[i].is_object()) r.fail(p, "expected {\"id\": N, \"pos\": [x, y]}");
      for (const char* k : {"id", "pos"})
        if (!a[i].contains(k)) r.fail(p + "/" + k, "missing required key");
      FrontierInfo f{r.integer(a[i]["id"], p + "/id"), r.point(a[i]["pos"], p + "/pos")};
      if (s.frontier(f.id)) r.fail(p + "/id", "duplicate frontier id " + std::to_string(f.id));
      s.frontiers.push_back(f);
    }
  }
  return s;
}

ContextSnapshot loadSnapshotFile(const std::filesystem::path& file, const MapLoader& loader) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, "cannot open the snapshot file");
  std::ostringstream text;
  text << in.rdbuf();
  auto base = std::filesystem::absolute(file).parent_path();
  return parseSnapshot(text.str(), file.string(), base, loader);
}

namespace {

namespace jt = json_text;

/// Bit-for-bit equal samples write the same text (== would equate 0.0 and -0.0).
template <typename Sample>
bool sameBits(const Sample& a, const Sample& b) {
  return std::memcmp(&a, &b, sizeof(Sample)) == 0;
}
static_assert(sizeof(PoseSample) == 4 * sizeof(double) &&
                  sizeof(BatterySample) == 2 * sizeof(double),
              "sameBits compares the samples' doubles and nothing else");

/// `[v0,v1,...]`: a fixed tuple of numbers (a point, a pose, a sample).
void appendNumbers(std::string& out, std::initializer_list<double> values) {
  out += '[';
  for (const double* v = values.begin(); v != values.end(); ++v) {
    if (v != values.begin()) out += ',';
    jt::appendNumber(out, *v);
  }
  out += ']';
}

void appendPoint(std::string& out, const Point2& p) { appendNumbers(out, {p.x_m, p.y_m}); }

/// `"key":[item,...],` with each item written by `write(out, item)`.
template <typename T, typename Write>
void appendArray(std::string& out, std::string_view key, const std::vector<T>& items,
                 Write write) {
  jt::appendKey(out, key);
  out += '[';
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ',';
    write(out, items[i]);
  }
  out += "],";
}

/// `"key":[sample,...]`, each sample's text taken from `cache` (the samples written last time,
/// in order) where it holds the same sample, else from `format`; `cache` then holds these.
template <typename Sample, typename Format>
void appendHistory(std::string& out, std::string_view key, const std::vector<Sample>& samples,
                   std::vector<std::pair<Sample, std::string>>& cache, Format format) {
  jt::appendKey(out, key);
  out += '[';
  std::vector<std::pair<Sample, std::string>> next;
  next.reserve(samples.size());
  std::size_t j = 0;  // the window slides: find where the new samples begin in the old ones
  if (!samples.empty())
    while (j < cache.size() && !sameBits(cache[j].first, samples.front())) ++j;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (k > 0) out += ',';
    std::string text;
    if (j < cache.size() && sameBits(cache[j].first, samples[k])) {
      text = std::move(cache[j++].second);
    } else {
      format(text, samples[k]);
    }
    out += text;
    next.emplace_back(samples[k], std::move(text));
  }
  out += ']';
  cache = std::move(next);
}

}  // namespace

std::string toJson(const ContextSnapshot& s) { return SnapshotJsonWriter().write(s); }

std::string SnapshotJsonWriter::write(const ContextSnapshot& s) {
  std::string out;
  append(out, s);
  return out;
}

void SnapshotJsonWriter::append(std::string& out, const ContextSnapshot& s) {
  // The keys in nlohmann::json's order (std::map: sorted), written only where toJson's tree had
  // them; every value as dump() writes it (tests/unit/context/json_text_test.cpp compares with
  // the tree built and dumped).
  out += '{';
  if (!s.battery.empty()) {
    appendHistory(out, "battery", s.battery, battery_, [](std::string& t, const BatterySample& b) {
      appendNumbers(t, {b.time_s, b.level});
    });
    out += ',';
  } else {
    battery_.clear();
  }
  if (!s.critical.empty()) appendArray(out, "critical", s.critical, appendPoint);
  if (s.current_victim) {
    jt::appendKey(out, "current_victim");
    jt::appendNumber(out, *s.current_victim);
    out += ',';
  }
  if (!s.detections.empty()) {
    appendArray(out, "detections", s.detections, [](std::string& o, const Detection& d) {
      o += "{\"id\":";
      jt::appendNumber(o, d.id);
      o += ",\"pos\":";
      appendPoint(o, d.pos);
      o += ",\"z\":";
      jt::appendNumber(o, d.z_m);
      o += '}';
    });
  }
  out += "\"elevation\":{\"big_ramp\":";
  jt::appendBool(out, s.elevation.big_ramp);
  out += ",\"hole_ahead\":";
  jt::appendBool(out, s.elevation.hole_ahead);
  out += ",\"small_ramp\":";
  jt::appendBool(out, s.elevation.small_ramp);
  out += "},";
  if (!s.frontiers.empty()) {
    appendArray(out, "frontiers", s.frontiers, [](std::string& o, const FrontierInfo& f) {
      o += "{\"id\":";
      jt::appendNumber(o, f.id);
      o += ",\"pos\":";
      appendPoint(o, f.pos);
      o += '}';
    });
  }
  jt::appendKey(out, "map");
  jt::appendString(out, s.map_path);
  out += ',';
  if (!s.plan.empty()) appendArray(out, "plan", s.plan, appendPoint);
  if (!s.pose_history.empty()) {
    appendHistory(out, "pose_history", s.pose_history, poses_,
                  [](std::string& t, const PoseSample& p) {
                    appendNumbers(t, {p.time_s, p.pose.x_m, p.pose.y_m, p.pose.yaw_rad});
                  });
    out += ',';
  } else {
    poses_.clear();
  }
  jt::appendKey(out, "robot_pose");
  appendNumbers(out, {s.robot_pose.x_m, s.robot_pose.y_m, s.robot_pose.yaw_rad});
  out += ',';
  if (!s.stalls.empty()) {
    appendArray(out, "stalls", s.stalls, [](std::string& o, const StallInterval& st) {
      o += '[';
      jt::appendNumber(o, st.from_s);
      o += ',';
      jt::appendNumber(o, st.to_s);  // null while the stall lasts
      o += ']';
    });
  }
  jt::appendKey(out, "time");
  jt::appendNumber(out, s.time_s);
  out += '}';
}

JsonContextSource::JsonContextSource(const std::filesystem::path& file, const MapLoader& loader)
    : snapshot_(std::make_shared<const ContextSnapshot>(loadSnapshotFile(file, loader))) {}

}  // namespace ctxsar::context
