// The sweep of fixed, context-free parameter settings (docs/experiments.md, "The strongest fixed
// baseline").

#include <ctxsar/experiment/sweep.hpp>

#include "settings_file.hpp"

#include <ctxsar/core/error.hpp>
#include <ctxsar/core/number_text.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace ctxsar::experiment {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

bool isAtom(const std::string& s) {
  if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

double meanOf(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

/// The checkpoints every run of every row reached.
std::vector<int> commonCheckpoints(const std::vector<SweepRow>& rows) {
  std::vector<int> out;
  bool any = false;
  for (const SweepRow& r : rows) any = any || !r.runs.empty();
  if (!any) return out;
  for (int t : kCheckpointsS) {
    bool all = true;
    for (const SweepRow& r : rows)
      for (const RunRecord& run : r.runs) all = all && run.explored_m2.contains(t);
    if (all) out.push_back(t);
  }
  return out;
}

json settingsJson(const SweepOptions& o) {
  json params = json::array();
  for (const SweepParameter& p : o.parameters)
    params.push_back({{"name", p.name}, {"values", p.values}});
  return {{"model_version", kModelVersion},
          {"world", o.world.lexically_normal().string()},
          {"duration_s", o.duration_s},
          {"hazard_scale", o.hazard_scale},
          {"sim_options", o.sim_overrides},
          {"robot_options", o.robot_overrides},
          {"parameters", params}};
}

std::string clockText(double s) {
  const long t = std::lround(s);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

}  // namespace

SweepParameter parseSweepParameter(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    throw InputError("", 0,
                     "--param expects NAME=V1,V2,... (e.g. max_speed=lowSpeed,highSpeed), got '" +
                         text + "': " + why);
  };
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) bad("no '='");
  SweepParameter p;
  p.name = text.substr(0, eq);
  if (!isAtom(p.name)) bad("the name is not a parameter name (a lower-case atom)");
  std::string rest = text.substr(eq + 1);
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = rest.find(',', start);
    const std::string v = rest.substr(start, comma == std::string::npos ? comma : comma - start);
    if (!isAtom(v)) bad("'" + v + "' is not a value (a lower-case atom, e.g. lowSpeed)");
    if (std::find(p.values.begin(), p.values.end(), v) != p.values.end()) {
      bad("'" + v + "' is given twice");
    }
    p.values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return p;
}

std::vector<SweepSetting> sweepSettings(const std::vector<SweepParameter>& parameters) {
  if (parameters.empty()) {
    throw InputError("", 0, "a sweep needs at least one --param NAME=V1,V2,...");
  }
  std::set<std::string> names;
  for (const SweepParameter& p : parameters) {
    if (!names.insert(p.name).second) {
      throw InputError("", 0,
                       "--param " + p.name + " is given twice: list its values in one --param");
    }
    if (p.values.empty()) throw InputError("", 0, "--param " + p.name + " has no value");
  }
  std::vector<SweepSetting> out{SweepSetting{}};
  for (const SweepParameter& p : parameters) {
    std::vector<SweepSetting> next;
    for (const SweepSetting& s : out) {
      for (const std::string& v : p.values) {
        SweepSetting t = s;
        t.id += (t.id.empty() ? "" : "_") + v;
        t.assignments.emplace_back(p.name, v);
        next.push_back(std::move(t));
      }
    }
    out = std::move(next);
  }
  std::set<std::string> ids;
  for (const SweepSetting& s : out) {
    if (!ids.insert(s.id).second) {
      throw InputError("", 0,
                       "two sweep settings would both be named '" + s.id +
                           "': values with '_' make the names ambiguous");
    }
  }
  return out;
}

std::string sweepRuleFile(const SweepSetting& s) {
  std::ostringstream out;
  out << "/*  " << s.id << ".pl — a fixed setting of `ctxsar experiment sweep` (generated).\n\n"
      << "    Context-free, as prolog/rules/context_free.pl: no contextual rule. One "
         "unconditional\n"
      << "    rule fixes the swept parameters; every other parameter keeps its default of\n"
      << "    prolog/lib/schema.pl. docs/experiments.md, \"The strongest fixed baseline\".\n*/\n"
      << "if true then [";
  for (std::size_t k = 0; k < s.assignments.size(); ++k) {
    out << (k ? ", " : "") << s.assignments[k].first << " = " << s.assignments[k].second;
  }
  out << "].\n";
  return out.str();
}

void SweepOptions::validate() const {
  sweepSettings(parameters);
  if (runs < 1) throw InputError("", 0, "--runs must be at least 1");
  if (jobs < 1) throw InputError("", 0, "--jobs must be at least 1");
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    throw InputError("", 0, "--duration must be positive (seconds)");
  }
  if (!(hazard_scale > 0.0) || !std::isfinite(hazard_scale)) {
    throw InputError("", 0,
                     "--hazard-scale must be a positive number (1: the simulator as documented)");
  }
  if (!fs::is_directory(world)) {
    throw InputError(world.string(), 0, "no such world folder (expected a folder with world.yaml)");
  }
  if (out_dir.empty()) throw InputError("", 0, "--out must not be empty");
  if (executable.empty()) throw InputError("", 0, "no ctxsar executable to run the missions");
}

SweepResult rankSweep(std::vector<SweepRow> rows) {
  SweepResult result;
  const std::vector<int> checkpoints = commonCheckpoints(rows);
  result.sample = checkpoints.empty() ? "final" : std::to_string(checkpoints.back());
  std::set<std::uint64_t> seeds;
  for (SweepRow& row : rows) {
    std::sort(row.runs.begin(), row.runs.end(),
              [](const RunRecord& a, const RunRecord& b) { return a.seed < b.seed; });
    std::vector<double> area, victims, ttl;
    row.stalled = row.fatal = 0;
    for (const RunRecord& r : row.runs) {
      seeds.insert(r.seed);
      area.push_back(checkpoints.empty() ? r.explored_final_m2
                                         : r.explored_m2.at(checkpoints.back()));
      victims.push_back(r.victims_photographed);
      ttl.push_back(r.time_to_live_s);
      row.stalled += r.stalled ? 1 : 0;
      row.fatal += r.fate != "alive" ? 1 : 0;
    }
    row.mean_m2 = meanOf(area);
    row.mad_m2 = std::nan("");
    row.sd_m2 = std::nan("");
    if (!area.empty()) {
      double s = 0, q = 0;
      for (double x : area) {
        s += std::abs(x - row.mean_m2);
        q += (x - row.mean_m2) * (x - row.mean_m2);
      }
      row.mad_m2 = s / static_cast<double>(area.size());
      if (area.size() > 1) row.sd_m2 = std::sqrt(q / static_cast<double>(area.size() - 1));
    }
    row.victims_mean = meanOf(victims);
    row.time_to_live_mean_s = meanOf(ttl);
  }
  std::stable_sort(rows.begin(), rows.end(), [](const SweepRow& a, const SweepRow& b) {
    const bool ka = std::isfinite(a.mean_m2), kb = std::isfinite(b.mean_m2);
    if (ka != kb) return ka;
    if (ka && a.mean_m2 != b.mean_m2) return a.mean_m2 > b.mean_m2;
    if (a.stalled != b.stalled) return a.stalled < b.stalled;
    return a.setting.id < b.setting.id;
  });
  result.rows = std::move(rows);
  result.seeds.assign(seeds.begin(), seeds.end());
  return result;
}

std::string sweepCsv(const SweepResult& r, const SweepOptions& o) {
  std::ostringstream out;
  out << "rank,setting";
  for (const SweepParameter& p : o.parameters) out << "," << p.name;
  out << ",runs,mean_m2,mad_m2,sd_m2,stalled,fatal,victims_mean,time_to_live_mean_s,failed\n";
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    const SweepRow& row = r.rows[k];
    out << k + 1 << "," << row.setting.id;
    for (const auto& [name, value] : row.setting.assignments) out << "," << value;
    out << "," << row.runs.size() << "," << fixed(row.mean_m2, 2) << "," << fixed(row.mad_m2, 2)
        << "," << fixed(row.sd_m2, 2) << "," << row.stalled << "," << row.fatal << ","
        << fixed(row.victims_mean, 2) << "," << fixed(row.time_to_live_mean_s, 1) << ","
        << row.failed << "\n";
  }
  return out.str();
}

std::string sweepRunsCsv(const SweepResult& r) {
  std::ostringstream out;
  out << "setting,seed,explored_300,explored_600,explored_900,explored_final,"
         "victims_photographed,time_to_live_s,stalled,fate,distance_m\n";
  for (const SweepRow& row : r.rows) {
    for (const RunRecord& run : row.runs) {
      out << row.setting.id << "," << run.seed;
      for (int t : kCheckpointsS) {
        out << ",";
        if (const auto it = run.explored_m2.find(t); it != run.explored_m2.end()) {
          out << fixed(it->second, 2);
        }
      }
      out << "," << fixed(run.explored_final_m2, 2) << "," << run.victims_photographed << ","
          << fixed(run.time_to_live_s, 1) << "," << (run.stalled ? "true" : "false") << ","
          << run.fate << "," << fixed(run.distance_m, 2) << "\n";
    }
  }
  return out.str();
}

std::string sweepMarkdown(const SweepResult& r, const SweepOptions& o) {
  std::ostringstream out;
  const std::string sample = r.sample == "final" ? "the explored area at the end of each mission"
                                                 : "the explored area at " + r.sample + " s";
  out << "# ctxsar experiment sweep: the strongest fixed (context-free) setting\n\n"
      << "Every setting is a generated rule file without contextual rules (`rules/<setting>.pl`: "
         "one `if true then [...]` fixing the swept parameters, the others at their defaults, "
         "as `context_free.pl`), run on the same seeds. Ranked by the **mean of "
      << sample << "** (ties: fewer unsolvable stalls). docs/experiments.md explains it.\n\n";
  out << "| setting | value |\n|---|---|\n";
  out << "| world | `" << o.world.lexically_normal().string() << "` |\n";
  out << "| mission duration | " << fixed(o.duration_s, 0) << " s |\n";
  if (o.hazard_scale != 1.0) out << "| hazard scale | " << o.hazard_scale << " |\n";
  if (!o.sim_overrides.empty())
    out << "| simulator constants (`--sim`) | `" << keyValuesText(o.sim_overrides) << "` |\n";
  if (!o.robot_overrides.empty())
    out << "| robot options (`--robot`) | `" << keyValuesText(o.robot_overrides) << "` |\n";
  for (const SweepParameter& p : o.parameters) {
    out << "| `" << p.name << "` | ";
    for (std::size_t k = 0; k < p.values.size(); ++k) out << (k ? ", " : "") << p.values[k];
    out << " |\n";
  }
  out << "| settings | " << r.rows.size() << " |\n";
  out << "| seeds | " << r.seeds.size();
  if (!r.seeds.empty()) out << " (" << r.seeds.front() << " … " << r.seeds.back() << ")";
  out << " per setting |\n";
  out << "| failed runs | " << r.failed.size() << " |\n\n";
  if (r.interrupted) {
    out << "> **Interrupted**: this covers the finished runs only; run the same command again "
           "to resume.\n\n";
  }
  out << "| rank | setting | runs | area (m²) mean ± MAD | sd | unsolvable stalls | ended early | "
         "victims | time to live |\n|---:|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    const SweepRow& row = r.rows[k];
    out << "| " << k + 1 << " | `" << row.setting.id << "` | " << row.runs.size() << " | "
        << fixed(row.mean_m2, 0) << " ± " << fixed(row.mad_m2, 0) << " | " << fixed(row.sd_m2, 0)
        << " | " << row.stalled << " | " << row.fatal << " | " << fixed(row.victims_mean, 2)
        << " | "
        << (std::isfinite(row.time_to_live_mean_s) ? clockText(row.time_to_live_mean_s)
                                                   : std::string("n/a"))
        << " |\n";
  }
  out << "\n";
  if (!r.rows.empty() && std::isfinite(r.rows.front().mean_m2)) {
    const SweepRow& best = r.rows.front();
    const std::uint64_t final_seed = o.first_seed + 1000;
    out << "**Best setting: `" << best.setting.id << "`** (`best.pl`, a copy of `rules/"
        << best.setting.id << ".pl`). With " << r.seeds.size()
        << " seeds per setting the ranking is noisy: the best of " << r.rows.size()
        << " means is biased upwards (selection). Compare it with the context rules on **other "
           "seeds** than the sweep's, so that the comparison does not reuse the luck that "
           "selected it, and beside the paper's context-free system (all three on the same "
           "seeds):\n\n```\nctxsar experiment --baseline "
        << (o.out_dir / "best.pl").string() << " --world " << o.world.string() << " --duration "
        << exactNumber(o.duration_s);
    if (o.hazard_scale != 1.0) out << " --hazard-scale " << exactNumber(o.hazard_scale);
    for (const auto& [key, v] : o.sim_overrides)
      out << " --sim " << key << "=" << shortestNumber(v);
    for (const auto& [key, v] : o.robot_overrides)
      out << " --robot " << key << "=" << shortestNumber(v);
    out << " --seed " << final_seed << " --runs 30 --out " << (o.out_dir / "final").string()
        << "\n```\n\n";
  }
  if (!r.failed.empty()) {
    out << "## Failed runs\n\n";
    for (const FailedRun& f : r.failed) {
      out << "- `" << f.system << "` seed " << f.seed << ": "
          << (f.signal ? "signal " + std::to_string(f.signal)
                       : "exit " + std::to_string(f.exit_code))
          << "\n";
    }
    out << "\n";
  }
  out << "Files: `sweep.csv` (this table), `sweep_runs.csv` (every run), "
         "`runs/<setting>/seed-<n>/` "
         "(each mission's outputs).\n";
  return out.str();
}

Sweep::Sweep(SweepOptions options) : options_(std::move(options)) {
  options_.validate();
  settings_ = sweepSettings(options_.parameters);
}

std::vector<fs::path> Sweep::writeRuleFiles() const {
  const SweepOptions& o = options_;
  std::error_code ec;
  fs::create_directories(o.out_dir / "rules", ec);
  if (ec) throw InputError(o.out_dir.string(), 0, "cannot create the folder: " + ec.message());
  // A sweep folder of an older ctxsar has no simulator constants: its missions had none.
  checkOrWriteSettingsFile(
      o.out_dir / "sweep.json", settingsJson(o), "a sweep",
      {{"model_version", 1}, {"sim_options", json::object()}, {"robot_options", json::object()}});
  std::vector<fs::path> files;
  for (const SweepSetting& s : settings_) {
    const fs::path f = o.out_dir / "rules" / (s.id + ".pl");
    std::ofstream out(f);
    out << sweepRuleFile(s);
    if (!out) throw InputError(f.string(), 0, "cannot write");
    files.push_back(f);
  }
  return files;
}

SweepResult Sweep::run(const std::atomic<bool>& stop,
                       const std::function<void(const Progress&)>& on_progress) const {
  const SweepOptions& o = options_;
  const std::vector<fs::path> rules = writeRuleFiles();
  // Seed by seed, every setting: a stopped sweep compares its settings on the same seeds.
  std::vector<MissionJob> jobs;
  std::vector<std::size_t> setting_of;
  for (std::size_t i = 0; i < o.runs; ++i) {
    const std::uint64_t seed = o.first_seed + i;
    for (std::size_t k = 0; k < settings_.size(); ++k) {
      std::vector<std::string> args{"run",
                                    "--world",
                                    o.world.string(),
                                    "--rules",
                                    rules[k].string(),
                                    "--duration",
                                    exactNumber(o.duration_s),
                                    "--hazard-scale",
                                    exactNumber(o.hazard_scale),
                                    "--seed",
                                    std::to_string(seed)};
      for (const auto& extra :
           {simArgs(o.sim_overrides), keyValueArgs("--robot", o.robot_overrides)})
        args.insert(args.end(), extra.begin(), extra.end());
      jobs.push_back({settings_[k].id, seed,
                      o.out_dir / "runs" / settings_[k].id / ("seed-" + std::to_string(seed)),
                      std::move(args)});
      setting_of.push_back(k);
    }
  }
  const MissionBatch batch =
      runMissions(jobs, {o.jobs, o.executable, o.executable_prefix_args}, stop, on_progress);
  std::vector<SweepRow> rows(settings_.size());
  for (std::size_t k = 0; k < settings_.size(); ++k) {
    rows[k].setting = settings_[k];
    rows[k].rules = rules[k];
  }
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (batch.finished[j]) {
      rows[setting_of[j]].runs.push_back(readRunSummary(jobs[j].dir / "summary.json"));
    }
  }
  std::vector<FailedRun> failed;
  for (const auto& [j, f] : batch.failures) {
    ++rows[setting_of[j]].failed;
    failed.push_back(f);
  }
  SweepResult result = rankSweep(std::move(rows));
  result.failed = std::move(failed);
  result.interrupted = batch.interrupted;
  result.spawned = batch.spawned;
  result.skipped = batch.skipped;
  result.wall_s = batch.wall_s;

  const auto write = [&](const char* name, const std::string& text) {
    const fs::path f = o.out_dir / name;
    std::ofstream out(f);
    out << text;
    if (!out) throw InputError(f.string(), 0, "cannot write");
  };
  write("sweep.csv", sweepCsv(result, o));
  write("sweep_runs.csv", sweepRunsCsv(result));
  write("sweep.md", sweepMarkdown(result, o));
  if (!result.rows.empty() && std::isfinite(result.rows.front().mean_m2)) {
    std::error_code ec;
    fs::copy_file(result.rows.front().rules, o.out_dir / "best.pl",
                  fs::copy_options::overwrite_existing, ec);
    if (ec) throw InputError((o.out_dir / "best.pl").string(), 0, "cannot write: " + ec.message());
  }
  return result;
}

}  // namespace ctxsar::experiment
