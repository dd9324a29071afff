// Running an experiment: one `ctxsar run` child process per mission (docs/experiments.md).

#include <ctxsar/experiment/campaign.hpp>
#include <ctxsar/experiment/provenance.hpp>

#include "settings_file.hpp"

#include <ctxsar/core/error.hpp>
#include <ctxsar/core/number_text.hpp>
#include <ctxsar/sim/world_generator.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace ctxsar::experiment {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string normal(const fs::path& p) { return p.lexically_normal().string(); }

/// The runs of `system` in d.
std::vector<RunRecord>& systemRuns(ExperimentData& d, const std::string& system) {
  if (system == kContext) return d.context;
  if (system == kContextFree) return d.context_free;
  return d.baseline;
}

/// What settings call the world: its folder, or "generated" (`--worlds generated`).
std::string worldName(const CampaignOptions& o) {
  return o.generated_worlds ? std::string(kGeneratedWorlds) : normal(o.world);
}

json settingsJson(const CampaignOptions& o) {
  return {{"model_version", kModelVersion},
          {"world", worldName(o)},
          {"pairs_per_world", o.pairs_per_world},
          {"rules_context", normal(o.rules_context)},
          {"rules_free", normal(o.rules_free)},
          {"rules_baseline", o.rules_baseline.empty() ? std::string() : normal(o.rules_baseline)},
          {"duration_s", o.duration_s},
          {"hazard_scale", o.hazard_scale},
          {"sim_options", o.sim_overrides},
          {"robot_options", o.robot_overrides}};
}

/// OUT/campaign.json holds the settings that make run folders comparable; a resume with other
/// settings would mix missions of different experiments.
void checkOrWriteCampaignFile(const CampaignOptions& o) {
  // A folder of an older ctxsar has no hazard scale, simulator constants or robot options: its
  // missions ran at 1 and with the documented ones.
  // The provenance of the experiment's first start: the build and the SHA-256 of its inputs (each
  // mission records its own in its summary.json; the report sums them up). Only a first start
  // writes it, so a resume hashes nothing.
  const fs::path file = o.out_dir / "campaign.json";
  json provenance = json::object();
  if (!fs::exists(file)) {
    std::vector<fs::path> inputs = {o.rules_context, o.rules_free};
    if (!o.rules_baseline.empty()) inputs.push_back(o.rules_baseline);
    if (!o.generated_worlds)  // (each mission hashes its own generated world's files)
      for (const fs::path& f : worldFiles(o.world)) inputs.push_back(f);
    provenance = {{"provenance", provenanceJson(o.build, inputs)}};
  }
  checkOrWriteSettingsFile(file, settingsJson(o), "an experiment",
                           {{"model_version", 1},
                            {"pairs_per_world", 1},
                            {"rules_baseline", ""},
                            {"hazard_scale", 1.0},
                            {"sim_options", json::object()},
                            {"robot_options", json::object()}},
                           provenance);
}

}  // namespace

void CampaignOptions::validate() const {
  if (runs < 1) throw InputError("", 0, "--runs must be at least 1");
  if (jobs < 1) throw InputError("", 0, "--jobs must be at least 1");
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count) {
    throw InputError("", 0, "--shard must be I/N with 1 <= I <= N");
  }
  if (!(duration_s > 0.0)) throw InputError("", 0, "--duration must be positive (seconds)");
  if (!(hazard_scale > 0.0) || !std::isfinite(hazard_scale)) {
    throw InputError("", 0,
                     "--hazard-scale must be a positive number (1: the simulator as documented)");
  }
  if (pairs_per_world < 1) throw InputError("", 0, "--pairs-per-world must be at least 1");
  if (!generated_worlds && pairs_per_world != 1)
    throw InputError("", 0, "--pairs-per-world needs --worlds generated");
  if (!generated_worlds && !fs::is_directory(world)) {
    throw InputError(world.string(), 0, "no such world folder (expected a folder with world.yaml)");
  }
  for (const fs::path& r : {rules_context, rules_free}) {
    if (!fs::is_regular_file(r)) throw InputError(r.string(), 0, "no such rule file");
  }
  if (!rules_baseline.empty() && !fs::is_regular_file(rules_baseline))
    throw InputError(rules_baseline.string(), 0, "no such rule file (--baseline)");
  if (out_dir.empty()) throw InputError("", 0, "--out must not be empty");
  if (executable.empty()) throw InputError("", 0, "no ctxsar executable to run the missions");
}

bool inShard(std::size_t i, std::size_t shard_index, std::size_t shard_count) {
  return shard_count > 0 && i >= 1 && (i - 1) % shard_count == shard_index - 1;
}

std::pair<std::size_t, std::size_t> parseShard(const std::string& text) {
  unsigned long i = 0, n = 0;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> i >> slash >> n) || slash != '/' || !in.eof() ||
      text.find('-') != std::string::npos || i < 1 || n < 1 || i > n) {
    throw InputError("", 0, "--shard expects I/N with 1 <= I <= N (e.g. 2/8), got '" + text + "'");
  }
  return {i, n};
}

std::uint64_t worldSeed(const CampaignOptions& o, std::size_t i) {
  return o.first_seed + (i - 1) / std::max<std::size_t>(1, o.pairs_per_world);
}

fs::path generatedWorldDir(const fs::path& out_dir, std::uint64_t world_seed) {
  return out_dir / "worlds" / ("world-" + std::to_string(world_seed));
}

void ensureGeneratedWorld(const fs::path& dir, std::uint64_t world_seed) {
  if (fs::exists(dir / "world.yaml")) return;
  sim::WorldGeneratorOptions g;  // the default world's settings (maps/german_open_2008: seed 2008)
  g.seed = world_seed;
  fs::path tmp = dir;
  tmp += ".tmp-" + std::to_string(getpid());
  std::error_code ec;
  fs::remove_all(tmp, ec);
  try {
    sim::WorldGenerator::write(sim::WorldGenerator(g).generate(), tmp);
  } catch (const std::exception& e) {
    throw InputError(dir.string(), 0, std::string("cannot generate the world: ") + e.what());
  }
  fs::remove_all(dir, ec);  // a folder without world.yaml: an earlier attempt's remains
  fs::rename(tmp, dir, ec);
  if (ec) throw InputError(dir.string(), 0, "cannot write the generated world: " + ec.message());
}

std::vector<PlannedRun> planRuns(const CampaignOptions& o) {
  std::vector<PlannedRun> plan;
  for (std::size_t i = 1; i <= o.runs; ++i) {
    if (!inShard(i, o.shard_index, o.shard_count)) continue;
    const std::uint64_t seed = o.first_seed + i - 1;
    std::optional<std::uint64_t> world_seed;
    fs::path world = o.world;
    if (o.generated_worlds) {
      world_seed = worldSeed(o, i);
      world = generatedWorldDir(o.out_dir, *world_seed);
    }
    for (const auto& [system, rules] :
         {std::pair{kContext, &o.rules_context}, std::pair{kContextFree, &o.rules_free},
          std::pair{kBaseline, &o.rules_baseline}}) {
      if (rules->empty()) continue;  // no baseline
      plan.push_back({system, seed, world, world_seed, *rules,
                      o.out_dir / "runs" / system / ("seed-" + std::to_string(seed))});
    }
  }
  return plan;
}

Campaign::Campaign(CampaignOptions options) : options_(std::move(options)) { options_.validate(); }

CampaignResult Campaign::run(const std::atomic<bool>& stop,
                             const std::function<void(const Progress&)>& on_progress) {
  const CampaignOptions& o = options_;
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw InputError(o.out_dir.string(), 0, "cannot create the folder: " + ec.message());
  checkOrWriteCampaignFile(o);

  const std::vector<PlannedRun> plan = planRuns(o);
  std::set<std::uint64_t> generated;
  for (const PlannedRun& r : plan) {
    if (r.world_seed && generated.insert(*r.world_seed).second) {
      if (stop.load()) break;
      ensureGeneratedWorld(r.world, *r.world_seed);
    }
  }
  std::vector<MissionJob> jobs;
  for (const PlannedRun& r : plan) {
    std::vector<std::string> args{"run",
                                  "--world",
                                  r.world.string(),
                                  "--rules",
                                  r.rules.string(),
                                  "--duration",
                                  exactNumber(o.duration_s),
                                  "--hazard-scale",
                                  exactNumber(o.hazard_scale),
                                  "--seed",
                                  std::to_string(r.seed)};
    for (const auto& extra : {simArgs(o.sim_overrides), keyValueArgs("--robot", o.robot_overrides)})
      args.insert(args.end(), extra.begin(), extra.end());
    jobs.push_back({r.system, r.seed, r.dir, std::move(args)});
  }
  const MissionBatch batch =
      runMissions(jobs, {o.jobs, o.executable, o.executable_prefix_args}, stop, on_progress);

  CampaignResult result;
  result.spawned = batch.spawned;
  result.skipped = batch.skipped;
  result.interrupted = batch.interrupted;
  result.wall_s = batch.wall_s;
  ExperimentData& d = result.data;
  d.settings.world = worldName(o);
  d.settings.pairs_per_world = o.pairs_per_world;
  d.settings.rules_context = normal(o.rules_context);
  d.settings.rules_free = normal(o.rules_free);
  if (!o.rules_baseline.empty()) d.settings.rules_baseline = normal(o.rules_baseline);
  d.settings.duration_s = o.duration_s;
  d.settings.hazard_scale = o.hazard_scale;
  d.settings.sim_overrides = o.sim_overrides;
  d.settings.robot_overrides = o.robot_overrides;
  if (o.shard_count > 1) {
    d.settings.shard = std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count);
  }
  std::set<std::uint64_t> seeds;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    seeds.insert(plan[k].seed);
    if (!batch.finished[k]) continue;
    systemRuns(d, plan[k].system).push_back(readRunSummary(plan[k].dir / "summary.json"));
  }
  d.settings.seeds.assign(seeds.begin(), seeds.end());
  for (const auto& [k, f] : batch.failures) d.failed.push_back(f);
  d.interrupted = result.interrupted;
  return result;
}

ExperimentData mergeExperiments(const std::vector<fs::path>& dirs) {
  if (dirs.empty()) throw InputError("", 0, "merge needs at least one experiment folder");
  ExperimentData d;
  std::string first_dir;
  std::set<std::uint64_t> seeds;
  std::map<std::pair<std::string, std::uint64_t>, RunRecord> runs;
  std::vector<FailedRun> failed;
  for (const fs::path& dir : dirs) {
    const fs::path file = dir / "summary.json";
    std::ifstream in(file);
    if (!in)
      throw InputError(file.string(), 0,
                       "no experiment summary (is this an experiment's --out folder?)");
    json j;
    try {
      j = json::parse(in);
    } catch (const json::parse_error& e) {
      throw InputError(file.string(), 0, std::string("not JSON: ") + e.what());
    }
    auto [s, f] = settingsFromSummary(j, file.string());
    if (first_dir.empty()) {
      d.settings = s;
      d.settings.shard.clear();
      d.settings.seeds.clear();
      first_dir = dir.string();
    } else {
      const ExperimentSettings& a = d.settings;
      auto mismatch = [&](const char* what, const std::string& x, const std::string& y) {
        throw InputError("", 0,
                         std::string("cannot merge: ") + what + " differs: " + first_dir + " has " +
                             x + ", " + dir.string() + " has " + y);
      };
      if (a.world != s.world) mismatch("world", a.world, s.world);
      if (a.pairs_per_world != s.pairs_per_world) {
        mismatch("pairs per world", std::to_string(a.pairs_per_world),
                 std::to_string(s.pairs_per_world));
      }
      if (a.rules_context != s.rules_context)
        mismatch("context rules", a.rules_context, s.rules_context);
      if (a.rules_free != s.rules_free) mismatch("context-free rules", a.rules_free, s.rules_free);
      if (a.rules_baseline != s.rules_baseline) {
        mismatch("baseline rules", a.rules_baseline.empty() ? "none" : a.rules_baseline,
                 s.rules_baseline.empty() ? "none" : s.rules_baseline);
      }
      if (a.duration_s != s.duration_s) {
        mismatch("duration", std::to_string(a.duration_s) + " s",
                 std::to_string(s.duration_s) + " s");
      }
      if (a.hazard_scale != s.hazard_scale) {
        mismatch("hazard scale", exactNumber(a.hazard_scale), exactNumber(s.hazard_scale));
      }
      if (a.sim_overrides != s.sim_overrides) {
        mismatch("simulator constants (--sim)", keyValuesText(a.sim_overrides),
                 keyValuesText(s.sim_overrides));
      }
      if (a.robot_overrides != s.robot_overrides) {
        mismatch("robot options (--robot)", keyValuesText(a.robot_overrides),
                 keyValuesText(s.robot_overrides));
      }
    }
    seeds.insert(s.seeds.begin(), s.seeds.end());
    d.interrupted = d.interrupted || (j.contains("interrupted") && j["interrupted"] == true);
    failed.insert(failed.end(), f.begin(), f.end());
    for (const std::uint64_t seed : s.seeds) {
      for (const char* system : {kContext, kContextFree, kBaseline}) {
        const fs::path run = dir / "runs" / system / ("seed-" + std::to_string(seed));
        if (runFinished(run) && !runs.contains({system, seed})) {
          runs.emplace(std::pair{std::string(system), seed}, readRunSummary(run / "summary.json"));
        }
      }
    }
  }
  d.settings.seeds.assign(seeds.begin(), seeds.end());
  for (auto& [key, rec] : runs) systemRuns(d, key.first).push_back(std::move(rec));
  for (const FailedRun& f : failed) {
    if (!runs.contains({f.system, f.seed})) d.failed.push_back(f);
  }
  return d;
}

}  // namespace ctxsar::experiment
