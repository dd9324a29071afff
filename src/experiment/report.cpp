// The experiment's outputs: runs.csv, summary.json, report.md (docs/experiments.md).

#include <ctxsar/experiment/report.hpp>

#include <ctxsar/core/error.hpp>
#include <ctxsar/core/number_text.hpp>
#include <ctxsar/experiment/figures.hpp>
#include <ctxsar/experiment/paired.hpp>
#include <ctxsar/experiment/stats_json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

namespace ctxsar::experiment {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const json& need(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) {
    throw InputError(where, 0, std::string("missing key \"") + key + "\"");
  }
  return j.at(key);
}

double needNumber(const json& j, const char* key, const std::string& where) {
  const json& v = need(j, key, where);
  if (!v.is_number()) throw InputError(where, 0, std::string("\"") + key + "\" must be a number");
  return v.get<double>();
}

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::vector<double> values(const std::vector<RunRecord>& runs, auto&& field) {
  std::vector<double> v;
  v.reserve(runs.size());
  for (const RunRecord& r : runs) v.push_back(field(r));
  return v;
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double meanAbsDev(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += std::abs(x - m);
  return s / static_cast<double>(v.size());
}

/// "6305.43 (±973.07)", the paper's Average row.
std::string meanMad(const std::vector<double>& v, int decimals) {
  if (v.empty()) return "–";
  return fixed(mean(v), decimals) + " (±" + fixed(meanAbsDev(v), decimals) + ")";
}

/// The statistics of two samples, or null with a reason when they cannot be computed.
json statsOrNote(const std::vector<double>& a, const std::vector<double>& b,
                 const LillieforsOptions& options, std::string* note) {
  try {
    return toJson(compareSamples(a, b, options));
  } catch (const InputError& e) {
    *note = e.message() + " (context " + std::to_string(a.size()) + " runs, context-free " +
            std::to_string(b.size()) + " runs)";
    return nullptr;
  }
}

json runJson(const RunRecord& r) {
  json e = json::object();
  for (const auto& [t, a] : r.explored_m2) e[std::to_string(t)] = a;
  json timeline = json::array();
  for (const auto& [t, a] : r.explored_timeline) timeline.push_back({t, a});
  return {{"seed", r.seed},
          {"explored_m2", e},
          {"explored_final_m2", r.explored_final_m2},
          {"explored_timeline", timeline},
          {"victims_photographed", r.victims_photographed},
          {"victims_reported", r.victims_reported},
          {"time_to_live_s", r.time_to_live_s},
          {"stalled", r.stalled},
          {"fate", r.fate},
          {"distance_m", r.distance_m},
          {"wall_s", r.wall_s}};
}

/// "0.0123" for p, "< 0.0001" below it.
std::string pText(double p) { return p < 1e-4 ? std::string("< 0.0001") : fixed(p, 4); }

/// The paired table of one comparison (pairedJson() or its "baseline"), the other system called
/// `other` ("NC", "B") and described as `other_name`.
std::string pairedMarkdown(const json& paired, const std::string& other = "NC",
                           const std::string& other_name = "context-free") {
  std::ostringstream out;
  if (!paired.contains("outcomes")) {
    out << paired.value("note", std::string("no paired seeds")) << ".\n\n";
    return out.str();
  }
  out << "Both systems ran the same seeds, so each seed is a pair and the per-seed differences "
         "C − "
      << other
      << " are tested: Student's paired t and Wilcoxon's signed-rank test. The primary "
         "outcome, fixed in advance, is **"
      << paired["primary"].get<std::string>()
      << "**; the others are secondary, their p-values Holm-corrected over them. Effects "
         "with a paired bootstrap 95 % interval ("
      << kBootstrapSeed
      << "+k seeds, 10 000 "
         "resamples); r is the correlation of the two systems' values across seeds.\n\n";
  out << "| outcome | role | pairs | mean C | mean " << other << " | C − " << other
      << " (95 % CI) | effect (95 % bootstrap CI) "
         "| paired t p | Wilcoxon p | Holm p | r "
         "|\n|---|---|---:|---:|---:|---|---|---:|---:|---:|---:|\n";
  for (const json& o : paired["outcomes"]) {
    out << "| " << o["name"].get<std::string>() << " | " << o["role"].get<std::string>() << " | "
        << o["pairs"].get<int>() << " | " << fixed(o["mean_c"].get<double>(), 2) << " | "
        << fixed(o["mean_nc"].get<double>(), 2) << " | ";
    if (!o.contains("paired_t")) {
      out << o.value("note", std::string()) << " | | | | | |\n";
      continue;
    }
    const std::string note = o.value("note", std::string());  // a statistic after the t-test failed
    const json& t = o["paired_t"];
    out << fixed(t["mean_diff"].get<double>(), 2) << " (" << fixed(t["ci_low"].get<double>(), 2)
        << ", " << fixed(t["ci_high"].get<double>(), 2) << ") | ";
    if (o.contains("relative_effect")) {
      const json& e = o["relative_effect"];
      out << fixed(100.0 * e["estimate"].get<double>(), 1) << " % ("
          << fixed(100.0 * e["low"].get<double>(), 1) << ", "
          << fixed(100.0 * e["high"].get<double>(), 1) << ") | ";
    } else if (o.contains("difference")) {
      const json& e = o["difference"];
      out << fixed(e["estimate"].get<double>(), 2) << " (" << fixed(e["low"].get<double>(), 2)
          << ", " << fixed(e["high"].get<double>(), 2) << ") | ";
    } else {
      out << note << " | ";
    }
    out << pText(t["p"].get<double>()) << " | "
        << (o.contains("wilcoxon") ? pText(o["wilcoxon"]["p"].get<double>()) : std::string("n/a"))
        << " | " << (o.contains("p_holm") ? pText(o["p_holm"].get<double>()) : std::string("—"))
        << " | "
        << (!o.contains("correlation") || o["correlation"].is_null()
                ? std::string("n/a")
                : fixed(o["correlation"].get<double>(), 2))
        << " |\n";
  }
  out << "\n";
  if (paired.contains("power")) {
    const json& p = paired["power"];
    out << "Power of the paired t-test (α = 0.05) to detect a true difference of "
        << fixed(100.0 * p["minimal_effect_fraction"].get<double>(), 0) << " % of the "
        << other_name << " mean area (" << fixed(p["minimal_effect"].get<double>(), 0)
        << " m²) with the measured spread of the differences (sd "
        << fixed(p["sd_diff"].get<double>(), 0) << " m²): **" << fixed(p["power"].get<double>(), 2)
        << "** with " << p["pairs"].get<int>() << " pairs; 80 % needs "
        << (p["pairs_for_80"].is_null() ? std::string("more than 100 000")
                                        : std::to_string(p["pairs_for_80"].get<int>()))
        << " pairs.\n\n";
  } else if (paired.contains("power_note")) {
    out << paired["power_note"].get<std::string>() << ".\n\n";
  }
  return out.str();
}

/// The report's provenance section, from provenanceSummary().
std::string provenanceMarkdown(const json& p) {
  std::ostringstream out;
  out << "## Provenance\n\n";
  const int without = p.value("missions_without_provenance", 0);
  if (p["commits"].empty()) {
    out << "No mission recorded its provenance (written by an older ctxsar).\n\n";
    return out.str();
  }
  out << "| code | missions |\n|---|---:|\n";
  for (const auto& [commit, n] : p["commits"].items()) {
    const bool modified = commit.size() > 9 && commit.ends_with("+modified");
    out << "| commit `" << commit.substr(0, modified ? commit.size() - 9 : commit.size()) << "`"
        << (modified ? " with uncommitted changes" : "") << " | " << n.get<int>() << " |\n";
  }
  for (const auto& [build, n] : p["builds"].items()) {
    out << "| build " << build << " | " << n.get<int>() << " |\n";
  }
  if (without > 0) out << "| (no provenance recorded) | " << without << " |\n";
  out << "\n| file read | SHA-256 |\n|---|---|\n";
  for (const auto& [file, hash] : p["files"].items()) {
    out << "| `" << file << "` | `" << hash.get<std::string>() << "` |\n";
  }
  out << "\n";
  return out.str();
}

std::string checkpointLabel(int t) { return std::to_string(t / 60) + " min"; }

/// The report's section on the worlds (`--worlds generated`), from worldsJson().
std::string worldsMarkdown(const json& w, const ExperimentSettings& s) {
  std::ostringstream out;
  out << "## Worlds\n\n";
  out << w["worlds"].get<std::size_t>()
      << " worlds, each generated with the default world's "
         "generator settings from its own seed (`OUT/worlds/world-<seed>/`), "
      << s.pairs_per_world << " seed pair" << (s.pairs_per_world == 1 ? "" : "s")
      << " on each; both systems of a pair ran on the same world. The primary outcome per world "
         "(`fig_worlds.png` shows the differences):\n\n";
  out << "| world | pairs | mean C | mean NC | C − NC | (C − NC) / NC "
         "|\n|---|---:|---:|---:|---:|---:|\n";
  for (const json& r : w["rows"]) {
    out << "| " << r["world"].get<std::string>() << " | " << r["pairs"].get<std::size_t>() << " | "
        << fixed(r["mean_c"].get<double>(), 0) << " | " << fixed(r["mean_nc"].get<double>(), 0)
        << " | " << fixed(r["mean_diff"].get<double>(), 0) << " | "
        << (r["relative_effect"].is_null()
                ? std::string("n/a")
                : fixed(100.0 * r["relative_effect"].get<double>(), 1) + " %")
        << " |\n";
  }
  out << "\n";
  const auto num = [](const json& v, double scale, int decimals, const char* unit) {
    return v.is_null() ? std::string("n/a") : fixed(scale * v.get<double>(), decimals) + unit;
  };
  out << "Over the worlds the relative effect has mean "
      << num(w["mean_relative_effect"], 100, 1, " %") << " and standard deviation "
      << num(w["sd_relative_effect"], 100, 1, " %")
      << "; the worlds' mean differences vary with sd "
      << num(w["sd_diff_between_worlds"], 1, 0, " m²");
  if (!w["sd_diff_within_worlds"].is_null()) {
    out << ", the per-seed differences within a world with sd "
        << num(w["sd_diff_within_worlds"], 1, 0, " m²")
        << " (a between-world sd well above it says the world matters beyond the seed)";
  }
  out << ".\n\n";
  return out.str();
}

/// The report's section on the third system (`--baseline FILE`): the three systems' means side by
/// side, then context against the baseline, paired.
std::string baselineMarkdown(const ExperimentData& data, const json& paired) {
  std::ostringstream out;
  out << "## Against the strongest fixed baseline\n\n";
  out << "A third system, B, ran the fixed rules `" << data.settings.rules_baseline
      << "` on the same seeds: typically the winner of `ctxsar experiment sweep`, a robot tuned "
         "without a context layer. Means over the finished runs:\n\n";
  out << "| | context-based (C) | context-free (NC) | baseline (B) |\n|---|---:|---:|---:|\n";
  const std::vector<int> checkpoints = commonCheckpoints(data);
  const auto row = [&](const std::string& label, auto&& f, int decimals) {
    out << "| " << label;
    for (const auto* runs : {&data.context, &data.context_free, &data.baseline})
      out << " | " << (runs->empty() ? std::string("–") : fixed(mean(values(*runs, f)), decimals));
    out << " |\n";
  };
  for (int t : checkpoints)
    row(
        "area at " + checkpointLabel(t) + " (m²)",
        [t](const RunRecord& r) { return r.explored_m2.at(t); }, 0);
  row(
      "time to live (s)", [](const RunRecord& r) { return r.time_to_live_s; }, 0);
  row(
      "victims photographed", [](const RunRecord& r) { return double(r.victims_photographed); }, 2);
  row(
      "alive at the end (share)", [](const RunRecord& r) { return r.fate == "alive" ? 1.0 : 0.0; },
      2);
  out << "\n### Context-based against the baseline, paired\n\n";
  out << pairedMarkdown(paired.contains("baseline") ? paired["baseline"] : json::object(), "B",
                        "baseline's");
  return out.str();
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// A cell of the Table 5 analog: the area at checkpoint t, "(stalled)" when the run's unsolvable
/// stall happened by then.
std::string areaCell(const RunRecord& r, int t) {
  const auto it = r.explored_m2.find(t);
  if (it == r.explored_m2.end()) return "–";
  std::string s = fixed(it->second, 2);
  if (r.stalled && r.time_to_live_s <= t + 1e-9) s += " (stalled)";
  return s;
}

const RunRecord* bySeed(const std::vector<RunRecord>& runs, std::uint64_t seed) {
  for (const RunRecord& r : runs) {
    if (r.seed == seed) return &r;
  }
  return nullptr;
}

void table5(std::ostream& out, const std::vector<RunRecord>& c, const std::vector<RunRecord>& nc,
            const std::vector<int>& checkpoints, bool final_column, const char* c_name,
            const char* nc_name) {
  std::vector<std::uint64_t> seeds;
  for (const auto* runs : {&c, &nc}) {
    for (const RunRecord& r : *runs) seeds.push_back(r.seed);
  }
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());

  out << "| seed |";
  for (const char* sys : {c_name, nc_name}) {
    for (int t : checkpoints) out << " " << sys << " " << checkpointLabel(t) << " |";
    if (final_column) out << " " << sys << " final |";
    out << " " << sys << " victims |";
  }
  out << "\n|---|";
  for (int k = 0; k < 2; ++k) {
    for (std::size_t i = 0; i < checkpoints.size() + (final_column ? 2 : 1); ++i) out << "---:|";
  }
  out << "\n";
  for (std::uint64_t seed : seeds) {
    out << "| " << seed << " |";
    for (const auto* runs : {&c, &nc}) {
      const RunRecord* r = bySeed(*runs, seed);
      for (int t : checkpoints) out << " " << (r ? areaCell(*r, t) : "–") << " |";
      if (final_column) {
        std::string fin = r ? fixed(r->explored_final_m2, 2) : "–";
        if (r && r->stalled) fin += " (stalled)";
        out << " " << fin << " |";
      }
      out << " " << (r ? std::to_string(r->victims_photographed) : "–") << " |";
    }
    out << "\n";
  }
  out << "| **average (± MAD)** |";
  for (const auto* runs : {&c, &nc}) {
    for (int t : checkpoints) {
      out << " "
          << meanMad(values(*runs, [t](const RunRecord& r) { return r.explored_m2.at(t); }), 2)
          << " |";
    }
    if (final_column) {
      out << " "
          << meanMad(values(*runs, [](const RunRecord& r) { return r.explored_final_m2; }), 2)
          << " |";
    }
    out << " "
        << meanMad(values(*runs, [](const RunRecord& r) { return double(r.victims_photographed); }),
                   2)
        << " |";
  }
  out << "\n";
}

void statsBlock(std::ostream& out, const json& s) {
  out << "| | context | context-free |\n|---|---:|---:|\n";
  const json& a = s.at("a");
  const json& b = s.at("b");
  auto num = [](const json& v, int d) { return v.is_number() ? fixed(v.get<double>(), d) : "n/a"; };
  out << "| n | " << a.at("n") << " | " << b.at("n") << " |\n";
  out << "| mean (m²) | " << num(a.at("mean"), 2) << " | " << num(b.at("mean"), 2) << " |\n";
  out << "| mean absolute deviation | " << num(a.at("mad"), 2) << " | " << num(b.at("mad"), 2)
      << " |\n";
  out << "| standard deviation (n − 1) | " << num(a.at("sd"), 2) << " | " << num(b.at("sd"), 2)
      << " |\n";
  out << "| Lilliefors p (Monte Carlo) | " << num(a.at("lilliefors_p"), 4) << " | "
      << num(b.at("lilliefors_p"), 4) << " |\n";
  out << "| Lilliefors p (capped at 0.5, as MATLAB) | " << num(a.at("lilliefors").at("p_capped"), 4)
      << " | " << num(b.at("lilliefors").at("p_capped"), 4) << " |\n";
  const json& ga = a.at("grubbs");
  const json& gb = b.at("grubbs");
  out << "| Grubbs candidate (run #, value) | " << ga.at("index") << ", " << num(ga.at("value"), 2)
      << " | " << gb.at("index") << ", " << num(gb.at("value"), 2) << " |\n";
  out << "| Grubbs G | " << num(ga.at("G"), 4) << " | " << num(gb.at("G"), 4) << " |\n";
  out << "| Grubbs U | " << num(ga.at("U"), 4) << " | " << num(gb.at("U"), 4) << " |\n";
  out << "| Grubbs p (one-sided) | " << num(ga.at("p"), 4) << " | " << num(gb.at("p"), 4)
      << " |\n\n";
  out << "| Welch's t-test, context vs context-free | t | df | p (two-sided) "
         "|\n|---|---:|---:|---:|\n";
  for (const char* key : {"welch", "welch_trimmed"}) {
    const json& w = s.at(key);
    out << "| " << (std::string(key) == "welch" ? "full samples" : "without each Grubbs candidate")
        << " | " << num(w.at("t"), 4) << " | " << num(w.at("df"), 3) << " | " << num(w.at("p"), 4)
        << " |\n";
  }
  out << "\n";
}

RunRecord paperRun(std::uint64_t i, double a5, double a10, double a15, int victims,
                   int stalled_at) {
  RunRecord r;
  r.seed = i;
  r.explored_m2 = {{300, a5}, {600, a10}, {900, a15}};
  r.explored_final_m2 = a15;
  r.victims_photographed = victims;
  r.stalled = stalled_at > 0;
  r.time_to_live_s = stalled_at > 0 ? stalled_at : 900.0;
  r.fate = r.stalled ? "stalled" : "alive";
  r.duration_s = 900.0;
  return r;
}

}  // namespace

RunRecord readRunSummary(const fs::path& summary_json) {
  const std::string where = summary_json.string();
  std::ifstream in(summary_json);
  if (!in) throw InputError(where, 0, "cannot open the run summary");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(where, 0, std::string("not JSON: ") + e.what());
  }
  RunRecord r;
  try {
    const json& seed = need(j, "seed", where);
    if (!seed.is_number_unsigned())
      throw InputError(where, 0, "\"seed\" must be an unsigned integer");
    r.seed = seed.get<std::uint64_t>();
    for (const auto& [k, v] : need(j, "explored_m2", where).items()) {
      int t = 0;
      if (std::sscanf(k.c_str(), "%d", &t) != 1 || !v.is_number()) {
        throw InputError(where, 0,
                         "\"explored_m2\" must map seconds to numbers, got \"" + k + "\"");
      }
      r.explored_m2[t] = v.get<double>();
    }
    r.explored_final_m2 = needNumber(j, "explored_final_m2", where);
    for (const json& p : need(j, "explored_timeline", where)) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
        throw InputError(where, 0, "\"explored_timeline\" must hold [t_s, m2] pairs");
      }
      r.explored_timeline.emplace_back(p[0].get<double>(), p[1].get<double>());
    }
    r.victims_photographed = static_cast<int>(needNumber(j, "victims_photographed", where));
    r.victims_reported = static_cast<int>(needNumber(j, "victims_reported", where));
    r.time_to_live_s = needNumber(j, "time_to_live_s", where);
    const json& stalled = need(j, "stalled", where);
    if (!stalled.is_boolean()) throw InputError(where, 0, "\"stalled\" must be true or false");
    r.stalled = stalled.get<bool>();
    const json& fate = need(j, "fate", where);
    if (!fate.is_string()) throw InputError(where, 0, "\"fate\" must be a string");
    r.fate = fate.get<std::string>();
    r.distance_m = needNumber(j, "distance_m", where);
    r.wall_s = j.contains("wall_s") && j["wall_s"].is_number() ? j["wall_s"].get<double>() : 0.0;
    r.duration_s = needNumber(j, "duration_s", where);
    if (j.contains("world") && j["world"].is_string()) r.world = j["world"];
    if (j.contains("rules") && j["rules"].is_string()) r.rules = j["rules"];
    if (j.contains("provenance")) {
      const json& p = j["provenance"];
      if (!p.is_object()) throw InputError(where, 0, "\"provenance\" must be an object");
      r.commit = need(p, "commit", where).get<std::string>();
      r.tree_modified = need(p, "tree_modified", where).get<bool>();
      r.build = need(p, "build_type", where).get<std::string>() + ", " +
                need(p, "compiler", where).get<std::string>() + ", " +
                need(p, "cxx_flags", where).get<std::string>();
      for (const auto& [file, hash] : need(p, "files", where).items()) {
        r.file_sha256[file] = hash.get<std::string>();
      }
    }
  } catch (const json::exception& e) {
    throw InputError(where, 0, std::string("unexpected value: ") + e.what());
  }
  r.dir = summary_json.parent_path();
  return r;
}

std::vector<int> commonCheckpoints(const ExperimentData& data) {
  std::vector<int> out;
  for (int t : kCheckpointsS) {
    bool all = !data.context.empty() || !data.context_free.empty();
    for (const auto* runs : {&data.context, &data.context_free, &data.baseline}) {
      for (const RunRecord& r : *runs) all = all && r.explored_m2.contains(t);
    }
    if (all) out.push_back(t);
  }
  return out;
}

std::pair<std::string, std::vector<double>> headlineSample(const std::vector<RunRecord>& runs,
                                                           const std::vector<int>& checkpoints) {
  if (checkpoints.empty()) {
    return {"final", values(runs, [](const RunRecord& r) { return r.explored_final_m2; })};
  }
  const int t = checkpoints.back();
  return {std::to_string(t), values(runs, [t](const RunRecord& r) { return r.explored_m2.at(t); })};
}

std::string runsCsv(const ExperimentData& data) {
  std::ostringstream out;
  out << "system,seed,explored_300,explored_600,explored_900,victims_photographed,"
         "victims_reported,time_to_live_s,stalled,fate,distance_m,wall_s\n";
  for (const auto& [system, runs] :
       {std::pair{kContext, &data.context}, std::pair{kContextFree, &data.context_free},
        std::pair{kBaseline, &data.baseline}}) {
    for (const RunRecord& r : *runs) {
      out << system << "," << r.seed;
      for (int t : kCheckpointsS) {
        out << ",";
        if (const auto it = r.explored_m2.find(t); it != r.explored_m2.end()) {
          out << fixed(it->second, 2);
        }
      }
      out << "," << r.victims_photographed << "," << r.victims_reported << ","
          << fixed(r.time_to_live_s, 1) << "," << (r.stalled ? "true" : "false") << ","
          << csvField(r.fate) << "," << fixed(r.distance_m, 2) << "," << fixed(r.wall_s, 3) << "\n";
    }
  }
  return out.str();
}

namespace {

/// One outcome of the paired analysis; `relative` selects the relative effect over the difference.
json pairedOutcome(const std::vector<double>& c, const std::vector<double>& nc, bool relative,
                   std::uint64_t seed) {
  json o;
  o["pairs"] = c.size();
  o["mean_c"] = mean(c);
  o["mean_nc"] = mean(nc);
  try {
    const PairedTTest t = pairedTTest(c, nc);
    o["paired_t"] = {{"mean_diff", t.mean_diff},
                     {"ci_low", t.ci_low},
                     {"ci_high", t.ci_high},
                     {"t", std::isfinite(t.t) ? json(t.t) : json(nullptr)},
                     {"df", t.df},
                     {"p", t.p}};
    o["sd_diff"] = t.sd_diff;
    const WilcoxonResult w = wilcoxonSignedRank(c, nc);
    o["wilcoxon"] = {{"n", w.n}, {"w_plus", w.w_plus}, {"z", w.z}, {"p", w.p}};
    const double r = pearson(c, nc);
    o["correlation"] = std::isfinite(r) ? json(r) : json(nullptr);
    const auto interval = [](const BootstrapInterval& b) {
      return json{{"estimate", b.estimate},   {"low", b.low},  {"high", b.high}, {"level", b.level},
                  {"resamples", b.resamples}, {"seed", b.seed}};
    };
    if (relative) {
      o["relative_effect"] = interval(bootstrapRelativeEffect(c, nc, seed));
    } else {
      o["difference"] = interval(bootstrapDifference(c, nc, seed));
    }
  } catch (const InputError& e) {
    o["note"] = e.what();
  }
  return o;
}

}  // namespace

namespace {

/// The paired analysis of context against `other` (pairedJson's shape).
json pairedAgainst(const ExperimentData& data, const std::vector<RunRecord>& other,
                   const char* other_name) {
  std::map<std::uint64_t, const RunRecord*> nc_by_seed;
  for (const RunRecord& r : other) nc_by_seed[r.seed] = &r;
  std::vector<std::pair<const RunRecord*, const RunRecord*>> pairs;
  for (const RunRecord& r : data.context) {
    if (const auto it = nc_by_seed.find(r.seed); it != nc_by_seed.end())
      pairs.emplace_back(&r, it->second);
  }
  json j;
  j["against"] = other_name;
  j["pairs"] = pairs.size();
  if (pairs.size() < 2) {
    j["note"] = "fewer than 2 seeds finished in both systems";
    return j;
  }
  const auto sample = [&](auto&& f) {
    std::pair<std::vector<double>, std::vector<double>> s;
    for (const auto& [c, nc] : pairs) s.first.push_back(f(*c)), s.second.push_back(f(*nc));
    return s;
  };
  const std::vector<int> checkpoints = commonCheckpoints(data);
  // Outcomes in report order; the primary first.
  struct Outcome {
    std::string name;
    std::pair<std::vector<double>, std::vector<double>> values;
    bool relative;
  };
  std::vector<Outcome> outcomes;
  if (checkpoints.empty()) {
    outcomes.push_back({"explored_final_m2",
                        sample([](const RunRecord& r) { return r.explored_final_m2; }), true});
  } else {
    for (auto it = checkpoints.rbegin(); it != checkpoints.rend(); ++it) {
      const int t = *it;
      outcomes.push_back({"explored_m2." + std::to_string(t),
                          sample([t](const RunRecord& r) { return r.explored_m2.at(t); }), true});
    }
  }
  outcomes.push_back(
      {"time_to_live_s", sample([](const RunRecord& r) { return r.time_to_live_s; }), true});
  outcomes.push_back({"victims_photographed",
                      sample([](const RunRecord& r) { return double(r.victims_photographed); }),
                      false});
  json list = json::array();  // in report order, the primary first
  std::vector<double> secondary_p;
  std::vector<std::size_t> secondary;
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    const Outcome& o = outcomes[k];
    json e = pairedOutcome(o.values.first, o.values.second, o.relative, kBootstrapSeed + k);
    e["name"] = o.name;
    e["role"] = k == 0 ? "primary" : "secondary";
    if (k > 0 && e.contains("paired_t")) {
      secondary_p.push_back(e["paired_t"]["p"].get<double>());
      secondary.push_back(k);
    }
    list.push_back(e);
  }
  const std::vector<double> adjusted = holm(secondary_p);
  for (std::size_t i = 0; i < secondary.size(); ++i) list[secondary[i]]["p_holm"] = adjusted[i];
  j["primary"] = outcomes.front().name;
  j["outcomes"] = list;
  const json& primary = list.front();
  if (primary.contains("sd_diff") && primary["sd_diff"].get<double>() > 0.0) {
    const double effect = kMinimalAreaEffect * primary["mean_nc"].get<double>();
    try {
      const PowerResult p = pairedPower(effect, primary["sd_diff"].get<double>(), pairs.size());
      j["power"] = {{"minimal_effect_fraction", kMinimalAreaEffect},
                    {"minimal_effect", effect},
                    {"sd_diff", p.sd_diff},
                    {"pairs", p.n},
                    {"power", p.power},
                    {"pairs_for_80", p.pairs_for_80 > 0 ? json(p.pairs_for_80) : json(nullptr)}};
    } catch (const std::exception& e) {  // Boost.Math's noncentral t at an extreme spread
      j["power_note"] = std::string("power not computed: ") + e.what();
    }
  }
  return j;
}

}  // namespace

json pairedJson(const ExperimentData& data) {
  json j = pairedAgainst(data, data.context_free, kContextFree);
  if (!data.baseline.empty() || !data.settings.rules_baseline.empty())
    j["baseline"] = pairedAgainst(data, data.baseline, kBaseline);
  return j;
}

std::vector<WorldRow> worldRows(const ExperimentData& data) {
  const std::vector<int> checkpoints = commonCheckpoints(data);
  const auto primary = [&](const RunRecord& r) {
    return checkpoints.empty() ? r.explored_final_m2 : r.explored_m2.at(checkpoints.back());
  };
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::pair<double, double>>> by_world;
  std::set<std::string> worlds;
  for (const auto* runs : {&data.context, &data.context_free})
    for (const RunRecord& r : *runs)
      worlds.insert(fs::path(r.world).lexically_normal().filename().string());
  if (worlds.size() < 2 && data.settings.world != kGeneratedWorlds) return {};
  for (const RunRecord& c : data.context) {
    const RunRecord* f = bySeed(data.context_free, c.seed);
    const std::string name = fs::path(c.world).lexically_normal().filename().string();
    if (f == nullptr || fs::path(f->world).lexically_normal().filename().string() != name) continue;
    if (!by_world.contains(name)) order.push_back(name);
    by_world[name].emplace_back(primary(c), primary(*f));
  }
  std::vector<WorldRow> rows;
  for (const std::string& name : order) {
    const auto& v = by_world[name];
    WorldRow w;
    w.world = name;
    w.pairs = v.size();
    for (const auto& [c, f] : v) {
      w.mean_c += c / v.size();
      w.mean_nc += f / v.size();
    }
    w.mean_diff = w.mean_c - w.mean_nc;
    w.relative_effect = w.mean_nc != 0.0 ? w.mean_diff / w.mean_nc : std::nan("");
    rows.push_back(w);
  }
  return rows;
}

json worldsJson(const ExperimentData& data) {
  const std::vector<WorldRow> rows = worldRows(data);
  json j;
  json list = json::array();
  std::vector<double> effects, diffs;
  for (const WorldRow& w : rows) {
    list.push_back({{"world", w.world},
                    {"pairs", w.pairs},
                    {"mean_c", w.mean_c},
                    {"mean_nc", w.mean_nc},
                    {"mean_diff", w.mean_diff},
                    {"relative_effect",
                     std::isfinite(w.relative_effect) ? json(w.relative_effect) : json(nullptr)}});
    if (std::isfinite(w.relative_effect)) effects.push_back(w.relative_effect);
    diffs.push_back(w.mean_diff);
  }
  const auto sd = [](const std::vector<double>& v) {
    if (v.size() < 2) return json(nullptr);
    const double m = mean(v);
    double ss = 0.0;
    for (double x : v) ss += (x - m) * (x - m);
    return json(std::sqrt(ss / (v.size() - 1)));
  };
  j["rows"] = list;
  j["worlds"] = rows.size();
  j["mean_relative_effect"] = effects.empty() ? json(nullptr) : json(mean(effects));
  j["sd_relative_effect"] = sd(effects);
  j["sd_diff_between_worlds"] = sd(diffs);
  // Within worlds: the per-seed differences around their world's mean difference, pooled.
  const std::vector<int> checkpoints = commonCheckpoints(data);
  const auto primary = [&](const RunRecord& r) {
    return checkpoints.empty() ? r.explored_final_m2 : r.explored_m2.at(checkpoints.back());
  };
  std::map<std::string, double> world_mean;
  for (const WorldRow& w : rows) world_mean[w.world] = w.mean_diff;
  double ss = 0.0;
  std::size_t n = 0;
  for (const RunRecord& c : data.context) {
    const RunRecord* f = bySeed(data.context_free, c.seed);
    const std::string name = fs::path(c.world).lexically_normal().filename().string();
    if (f == nullptr || fs::path(f->world).lexically_normal().filename().string() != name) continue;
    const auto it = world_mean.find(name);
    if (it == world_mean.end()) continue;
    const double d = primary(c) - primary(*f) - it->second;
    ss += d * d;
    ++n;
  }
  const std::size_t dof = n - std::min(n, rows.size());
  j["sd_diff_within_worlds"] = dof > 0 ? json(std::sqrt(ss / dof)) : json(nullptr);
  return j;
}

json provenanceSummary(const ExperimentData& data) {
  json commits = json::object(), builds = json::object(), files = json::object();
  int without = 0;
  for (const auto* runs : {&data.context, &data.context_free, &data.baseline}) {
    for (const RunRecord& r : *runs) {
      if (r.commit.empty()) {
        ++without;
        continue;
      }
      const std::string commit = r.commit + (r.tree_modified ? "+modified" : "");
      commits[commit] = commits.value(commit, 0) + 1;
      builds[r.build] = builds.value(r.build, 0) + 1;
      for (const auto& [file, hash] : r.file_sha256) {
        if (!files.contains(file)) {
          files[file] = hash;
        } else if (files[file] != hash) {
          files[file] = "differs between missions";
        }
      }
    }
  }
  return {{"commits", commits},
          {"builds", builds},
          {"files", files},
          {"missions_without_provenance", without}};
}

json summaryJson(const ExperimentData& data, const LillieforsOptions& options) {
  json j;
  for (const auto& [system, runs] :
       {std::pair{kContext, &data.context}, std::pair{kContextFree, &data.context_free}}) {
    json arr = json::array();
    for (const RunRecord& r : *runs) arr.push_back(runJson(r));
    j["systems"][system]["runs"] = arr;
  }
  if (!data.settings.rules_baseline.empty()) {
    json arr = json::array();
    for (const RunRecord& r : data.baseline) arr.push_back(runJson(r));
    j["systems"][kBaseline]["runs"] = arr;
  }
  const std::vector<int> checkpoints = commonCheckpoints(data);
  const auto [label, a] = headlineSample(data.context, checkpoints);
  const auto b = headlineSample(data.context_free, checkpoints).second;
  std::string note;
  j["stats"] = statsOrNote(a, b, options, &note);
  j["stats_sample"] = label == "final" ? "explored_final_m2" : "explored_m2." + label;
  if (!note.empty()) j["stats_note"] = note;

  json by_cp = json::object();
  for (int t : checkpoints) {
    std::string n;
    const auto sa = values(data.context, [t](const RunRecord& r) { return r.explored_m2.at(t); });
    const auto sb =
        values(data.context_free, [t](const RunRecord& r) { return r.explored_m2.at(t); });
    by_cp[std::to_string(t)] = statsOrNote(sa, sb, options, &n);
  }
  j["stats_by_checkpoint"] = by_cp;
  {
    std::string n;
    const auto victims = [](const RunRecord& r) { return double(r.victims_photographed); };
    j["stats_victims"] =
        statsOrNote(values(data.context, victims), values(data.context_free, victims), options, &n);
    const auto ttl = [](const RunRecord& r) { return r.time_to_live_s; };
    j["stats_time_to_live"] =
        statsOrNote(values(data.context, ttl), values(data.context_free, ttl), options, &n);
  }
  const ExperimentSettings& s = data.settings;
  j["settings"] = {{"world", s.world},
                   {"pairs_per_world", s.pairs_per_world},
                   {"rules_context", s.rules_context},
                   {"rules_free", s.rules_free},
                   {"rules_baseline", s.rules_baseline},
                   {"duration_s", s.duration_s},
                   {"hazard_scale", s.hazard_scale},
                   {"sim_options", s.sim_overrides},
                   {"robot_options", s.robot_overrides},
                   {"seeds", s.seeds},
                   {"runs", s.seeds.size()},
                   {"shard", s.shard},
                   {"checkpoints_s", checkpoints}};
  json failed = json::array();
  for (const FailedRun& f : data.failed) {
    failed.push_back({{"system", f.system},
                      {"seed", f.seed},
                      {"exit_code", f.exit_code},
                      {"signal", f.signal},
                      {"stderr_tail", f.stderr_tail}});
  }
  j["failed"] = failed;
  j["interrupted"] = data.interrupted;
  j["paired"] = pairedJson(data);
  if (const json worlds = worldsJson(data); worlds["worlds"].get<std::size_t>() > 0)
    j["worlds"] = worlds;
  j["provenance"] = provenanceSummary(data);
  return j;
}

namespace {
/// settings.KEY as key → number, empty when absent (an older summary).
std::map<std::string, double> keyValues(const json& settings, const char* key,
                                        const std::string& where) {
  std::map<std::string, double> out;
  if (!settings.contains(key)) return out;
  const json& o = settings[key];
  if (!o.is_object())
    throw InputError(where, 0, std::string("settings.") + key + ": expected an object");
  for (const auto& [k, v] : o.items()) {
    if (!v.is_number())
      throw InputError(where, 0, std::string("settings.") + key + "." + k + ": expected a number");
    out[k] = v.get<double>();
  }
  return out;
}
}  // namespace

std::pair<ExperimentSettings, std::vector<FailedRun>> settingsFromSummary(
    const json& summary, const std::string& where) {
  try {
    const json& st = need(summary, "settings", where);
    ExperimentSettings s;
    s.world = need(st, "world", where).get<std::string>();
    if (st.contains("pairs_per_world"))
      s.pairs_per_world = need(st, "pairs_per_world", where).get<std::size_t>();
    s.rules_context = need(st, "rules_context", where).get<std::string>();
    s.rules_free = need(st, "rules_free", where).get<std::string>();
    // Older summaries have no baseline.
    if (st.contains("rules_baseline"))
      s.rules_baseline = need(st, "rules_baseline", where).get<std::string>();
    s.duration_s = needNumber(st, "duration_s", where);
    // Older summaries have no hazard scale: their missions ran at 1.
    if (st.contains("hazard_scale")) s.hazard_scale = needNumber(st, "hazard_scale", where);
    // ... and no simulator constants or robot options: their missions ran with the documented
    // ones.
    s.sim_overrides = keyValues(st, "sim_options", where);
    s.robot_overrides = keyValues(st, "robot_options", where);
    s.seeds = need(st, "seeds", where).get<std::vector<std::uint64_t>>();
    if (st.contains("shard") && st["shard"].is_string()) s.shard = st["shard"];
    std::vector<FailedRun> failed;
    for (const json& f : need(summary, "failed", where)) {
      failed.push_back({need(f, "system", where).get<std::string>(),
                        need(f, "seed", where).get<std::uint64_t>(),
                        need(f, "exit_code", where).get<int>(), need(f, "signal", where).get<int>(),
                        need(f, "stderr_tail", where).get<std::string>()});
    }
    return {s, failed};
  } catch (const json::exception& e) {
    throw InputError(where, 0,
                     std::string("unexpected value in the experiment summary: ") + e.what());
  }
}

std::string minutesSeconds(double seconds) {
  if (!std::isfinite(seconds)) return "n/a";
  const long total = std::lround(seconds);
  return std::to_string(total / 60) + " min " + std::to_string(total % 60) + " s";
}

const PaperTables& paperTables() {
  // Calisi et al. 2009, Table 5 ("Explored area (m2) and number of detected victims"): runs
  // C1..C10 and NC1..NC10, area at Check1 (5 min), Check2 (10 min), Check3 (15 min), victims. The
  // last argument is the first checkpoint the paper marks "(stalled)" (0: never).
  // Table 6 ("Mean time to live for a robot before an unsolvable stall condition"): context-based
  // 14 min 20 s, context-free 8 min 12 s.
  static const PaperTables tables{
      {paperRun(1, 7146.27, 10164.5, 10276.7, 3, 0), paperRun(2, 7613.97, 8538.87, 8541.6, 1, 0),
       paperRun(3, 6918.8, 7589, 7589, 2, 600), paperRun(4, 4502.93, 5686.27, 5947.27, 1, 0),
       paperRun(5, 5657.4, 8160.17, 8766.03, 1, 0), paperRun(6, 6753.07, 8109.8, 8109.8, 3, 0),
       paperRun(7, 6663.03, 9232.87, 11071.57, 3, 0), paperRun(8, 6287.63, 6943.8, 7520.93, 2, 0),
       paperRun(9, 3908.43, 4627.73, 8094.13, 1, 0),
       paperRun(10, 7602.77, 10395.73, 11389.77, 2, 0)},
      {paperRun(1, 5692.4, 10030.2, 10723.23, 1, 900),
       paperRun(2, 6562.4, 6641.47, 6641.47, 1, 600), paperRun(3, 3134.07, 3721.5, 4426.9, 1, 900),
       paperRun(4, 7055.73, 7342.63, 7342.63, 1, 600), paperRun(5, 6437.57, 6853.93, 9341.5, 1, 0),
       paperRun(6, 7960.6, 7968.27, 7968.27, 1, 600),
       paperRun(7, 5908.93, 6103.77, 6103.77, 1, 600), paperRun(8, 4934.7, 4935.9, 4935.9, 1, 600),
       paperRun(9, 6730.97, 8267.7, 8267.7, 1, 600),
       paperRun(10, 6084.87, 6088.57, 6088.57, 1, 600)},
      14 * 60 + 20.0,
      8 * 60 + 12.0};
  return tables;
}

std::string reportMarkdown(const ExperimentData& data, const json& summary,
                           const std::vector<std::string>& figures) {
  std::ostringstream out;
  const ExperimentSettings& s = data.settings;
  const std::vector<int> checkpoints = commonCheckpoints(data);
  out << "# ctxsar experiment: context-based vs context-free\n\n";
  out << "Reproduces the experiment of Calisi et al. 2009 (§5, Tables 5 and 6) on the ctxsar "
         "simulator. Generated by `ctxsar experiment`; docs/experiments.md explains every "
         "number.\n\n";
  out << "| setting | value |\n|---|---|\n";
  out << "| world | `" << s.world << "` |\n";
  out << "| context rules | `" << s.rules_context << "` |\n";
  out << "| context-free rules | `" << s.rules_free << "` |\n";
  if (!s.rules_baseline.empty()) out << "| baseline rules | `" << s.rules_baseline << "` |\n";
  out << "| mission duration | " << fixed(s.duration_s, 0) << " s |\n";
  if (s.hazard_scale != 1.0) {
    out << "| hazard scale | " << s.hazard_scale
        << " (stalls this many times as likely and as slow to escape) |\n";
  }
  if (!s.sim_overrides.empty()) {
    out << "| simulator constants (`--sim`) | `" << keyValuesText(s.sim_overrides)
        << "` (the others as in docs/simulation.md) |\n";
  }
  if (!s.robot_overrides.empty()) {
    out << "| robot options (`--robot`) | `" << keyValuesText(s.robot_overrides)
        << "` (the others as in docs/navigation.md) |\n";
  }
  out << "| seeds | " << s.seeds.size();
  if (!s.seeds.empty()) out << " (" << s.seeds.front() << " … " << s.seeds.back() << ")";
  out << " |\n";
  if (!s.shard.empty()) out << "| shard | " << s.shard << " |\n";
  out << "| finished runs | context " << data.context.size() << ", context-free "
      << data.context_free.size();
  if (!s.rules_baseline.empty()) out << ", baseline " << data.baseline.size();
  out << " |\n";
  out << "| failed runs | " << data.failed.size() << " |\n\n";
  if (data.interrupted) {
    out << "> **Interrupted**: the experiment was stopped before every run finished. This report "
           "covers the finished runs only; run the same command again to resume.\n\n";
  }
  std::vector<int> missing;
  for (int t : kCheckpointsS) {
    if (std::find(checkpoints.begin(), checkpoints.end(), t) == checkpoints.end())
      missing.push_back(t);
  }
  if (!missing.empty()) {
    out << "> Checkpoints not reached by every run (the duration is " << fixed(s.duration_s, 0)
        << " s):";
    for (int t : missing) out << " " << checkpointLabel(t);
    out << ". Their columns are absent; the statistics use "
        << (checkpoints.empty() ? std::string("the final explored area")
                                : "the " + checkpointLabel(checkpoints.back()) + " checkpoint")
        << ".\n\n";
  }

  out << "## Explored area (m²) and victims photographed (Table 5 analog)\n\n";
  out << "\"(stalled)\": the run had ended in an unsolvable stall (fell into a hole, rolled over, "
         "or stalled for good) by that check. Average ± mean absolute deviation, as the paper "
         "prints them.\n\n";
  // A "final" column only when the mission went on past the last checkpoint.
  const bool final_column = checkpoints.empty() || checkpoints.back() < s.duration_s - 1e-6;
  table5(out, data.context, data.context_free, checkpoints, final_column, "C", "NC");
  out << "\n### Beside the paper\n\n";
  const PaperTables& p = paperTables();
  out << "| | paper C | ctxsar C | paper NC | ctxsar NC |\n|---|---:|---:|---:|---:|\n";
  for (int t : kCheckpointsS) {
    const bool here = std::find(checkpoints.begin(), checkpoints.end(), t) != checkpoints.end();
    auto area = [t](const RunRecord& r) { return r.explored_m2.at(t); };
    out << "| area at " << checkpointLabel(t) << " (m²) | " << meanMad(values(p.context, area), 2)
        << " | " << (here ? meanMad(values(data.context, area), 2) : "–") << " | "
        << meanMad(values(p.context_free, area), 2) << " | "
        << (here ? meanMad(values(data.context_free, area), 2) : "–") << " |\n";
  }
  auto victims = [](const RunRecord& r) { return double(r.victims_photographed); };
  out << "| victims | " << meanMad(values(p.context, victims), 2) << " | "
      << meanMad(values(data.context, victims), 2) << " | "
      << meanMad(values(p.context_free, victims), 2) << " | "
      << meanMad(values(data.context_free, victims), 2) << " |\n";
  auto stalled = [](const std::vector<RunRecord>& runs) {
    std::size_t k = 0;
    for (const RunRecord& r : runs) k += r.stalled ? 1 : 0;
    return std::to_string(k) + " of " + std::to_string(runs.size());
  };
  out << "| runs ending in an unsolvable stall | " << stalled(p.context) << " | "
      << stalled(data.context) << " | " << stalled(p.context_free) << " | "
      << stalled(data.context_free) << " |\n\n";
  out << "The paper's averages are recomputed here from its printed runs (mean ± mean absolute "
         "deviation); its printed C row swaps the 5-min and 15-min deviations "
         "(docs/statistics.md).\n\n";

  out << "## Mean time to live (Table 6 analog)\n\n";
  out << "Time until the unsolvable stall, or the mission's end for a run that survived (out of "
      << fixed(s.duration_s, 0) << " s here, 900 s in the paper).\n\n";
  auto ttl = [](const RunRecord& r) { return r.time_to_live_s; };
  out << "| | context-based | context-free |\n|---|---:|---:|\n";
  out << "| paper | " << minutesSeconds(p.mean_time_to_live_context_s) << " | "
      << minutesSeconds(p.mean_time_to_live_free_s) << " |\n";
  out << "| ctxsar | "
      << (data.context.empty() ? "–" : minutesSeconds(mean(values(data.context, ttl)))) << " (±"
      << fixed(meanAbsDev(values(data.context, ttl)), 1) << " s) | "
      << (data.context_free.empty() ? "–" : minutesSeconds(mean(values(data.context_free, ttl))))
      << " (±" << fixed(meanAbsDev(values(data.context_free, ttl)), 1) << " s) |\n\n";

  out << "## Statistics\n\n";
  const std::string sample_label = checkpoints.empty()
                                       ? "final explored area"
                                       : "explored area at " + checkpointLabel(checkpoints.back());
  out << "As the paper (§5.2): Lilliefors' normality test, Grubbs' test of each sample's most "
         "extreme value, Welch's t-test on the full samples and after removing each Grubbs "
         "candidate. Sample: **"
      << sample_label << "**. Run # is the position in the table above (seed order).\n\n";
  if (summary.contains("stats") && !summary["stats"].is_null()) {
    statsBlock(out, summary["stats"]);
  } else {
    out << "Not computed: " << summary.value("stats_note", std::string("no data")) << "\n\n";
  }
  if (summary.contains("stats_by_checkpoint")) {
    bool header = false;
    for (const auto& [k, v] : summary["stats_by_checkpoint"].items()) {
      if (v.is_null()) continue;
      if (!header) {
        out << "Welch's test at each checkpoint:\n\n| checkpoint | mean C | mean NC | p full | p "
               "trimmed |\n|---|---:|---:|---:|---:|\n";
        header = true;
      }
      out << "| " << checkpointLabel(std::stoi(k)) << " | "
          << fixed(v["a"]["mean"].get<double>(), 2) << " | "
          << fixed(v["b"]["mean"].get<double>(), 2) << " | "
          << fixed(v["welch"]["p"].get<double>(), 4) << " | "
          << fixed(v["welch_trimmed"]["p"].get<double>(), 4) << " |\n";
    }
    if (header) out << "\n";
  }
  for (const auto& [key, name] : {std::pair{"stats_victims", "victims photographed"},
                                  std::pair{"stats_time_to_live", "time to live"}}) {
    if (summary.contains(key) && !summary[key].is_null()) {
      const json& v = summary[key];
      out << "Welch's test on " << name << ": mean C " << fixed(v["a"]["mean"].get<double>(), 2)
          << ", mean NC " << fixed(v["b"]["mean"].get<double>(), 2)
          << ", p = " << fixed(v["welch"]["p"].get<double>(), 4) << ".\n\n";
    }
  }
  out << "The paper: Lilliefors p = 0.3692 (C) and 0.5 (NC); Grubbs C4 (p = 0.4192, G = 1.6288, "
         "U = 0.6725), NC1 (p = 0.2384, G = 1.8126, U = 0.5944); Welch after removing them "
         "P = 0.007.\n\n";

  const json paired = summary.contains("paired") ? summary["paired"] : pairedJson(data);
  out << "## Paired analysis (per seed)\n\n" << pairedMarkdown(paired);
  if (!s.rules_baseline.empty()) out << baselineMarkdown(data, paired);
  if (summary.contains("worlds")) out << worldsMarkdown(summary["worlds"], data.settings);

  out << "## Failed runs\n\n";
  if (data.failed.empty()) {
    out << "None.\n\n";
  } else {
    out << "| system | seed | exit | last lines of stderr |\n|---|---:|---|---|\n";
    for (const FailedRun& f : data.failed) {
      std::string tail = f.stderr_tail;
      std::replace(tail.begin(), tail.end(), '\n', ' ');
      std::string esc;
      for (char c : tail) esc += c == '|' ? std::string("\\|") : std::string(1, c);
      out << "| " << f.system << " | " << f.seed << " | "
          << (f.signal ? "signal " + std::to_string(f.signal)
                       : "status " + std::to_string(f.exit_code))
          << " | " << esc << " |\n";
    }
    out << "\n";
  }
  out << provenanceMarkdown(summary.contains("provenance") ? summary["provenance"]
                                                           : provenanceSummary(data));
  if (!figures.empty()) {
    out << "## Figures\n\n";
    for (const std::string& f : figures) out << "![" << f << "](" << f << ")\n\n";
  }
  return out.str();
}

std::vector<fs::path> writeOutputs(const ExperimentData& data, const fs::path& out_dir,
                                   const LillieforsOptions& options) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir.string(), 0, "cannot create the folder: " + ec.message());
  auto write = [](const fs::path& path, const std::string& text) {
    const fs::path tmp = path.string() + ".tmp";
    {
      std::ofstream o(tmp, std::ios::binary);
      o << text;
      if (!o) throw InputError(tmp.string(), 0, "cannot write");
    }
    fs::rename(tmp, path);
  };
  const json summary = summaryJson(data, options);
  write(out_dir / "runs.csv", runsCsv(data));
  write(out_dir / "summary.json", summary.dump(2) + "\n");

  std::vector<fs::path> figures;
  const std::vector<int> checkpoints = commonCheckpoints(data);
  const auto [label, a] = headlineSample(data.context, checkpoints);
  const auto b = headlineSample(data.context_free, checkpoints).second;
  const std::string sample_label =
      label == "final" ? "final explored area (m²)"
                       : "explored area at " + checkpointLabel(std::stoi(label)) + " (m²)";
  drawBoxPlots(a, b, sample_label, out_dir / "fig_boxplot.png");
  figures.push_back(out_dir / "fig_boxplot.png");
  drawNormalFits(a, b, sample_label, out_dir / "fig_normal_fits.png");
  figures.push_back(out_dir / "fig_normal_fits.png");
  drawTimelines(data, out_dir / "fig_explored_over_time.png");
  figures.push_back(out_dir / "fig_explored_over_time.png");
  if (summary.contains("worlds")) {
    drawWorldEffects(worldRows(data), sample_label, out_dir / "fig_worlds.png");
    figures.push_back(out_dir / "fig_worlds.png");
  }
  if (!data.context.empty() && !data.context_free.empty()) {
    // The first seed both systems finished.
    for (const RunRecord& c : data.context) {
      const RunRecord* f = bySeed(data.context_free, c.seed);
      if (!f || c.dir.empty() || f->dir.empty()) continue;
      if (fs::exists(c.dir / "map.png") && fs::exists(f->dir / "map.png")) {
        drawMapsSideBySide(c.dir / "map.png", "context-based, seed " + std::to_string(c.seed),
                           f->dir / "map.png", "context-free, seed " + std::to_string(f->seed),
                           out_dir / "fig_maps.png");
        figures.push_back(out_dir / "fig_maps.png");
      }
      break;
    }
  }
  std::vector<std::string> names;
  for (const fs::path& f : figures) names.push_back(f.filename().string());
  write(out_dir / "report.md", reportMarkdown(data, summary, names));
  return figures;
}

}  // namespace ctxsar::experiment
