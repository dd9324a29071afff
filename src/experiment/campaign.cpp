// Running an experiment: one `ctxsar run` child process per mission (docs/experiments.md).

#include <ctxsar/experiment/campaign.hpp>

#include <ctxsar/core/error.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

extern char** environ;

namespace ctxsar::experiment {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string normal(const fs::path& p) { return p.lexically_normal().string(); }

std::string readTail(const fs::path& file, std::size_t max_lines = 15,
                     std::size_t max_chars = 2000) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "";
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  std::size_t pos = s.size();
  for (std::size_t k = 0; k < max_lines && pos > 0; ++k) {
    const std::size_t nl = s.rfind('\n', pos - 1);
    if (nl == std::string::npos) {
      pos = 0;
      break;
    }
    pos = nl;
  }
  std::string tail = s.substr(pos == 0 ? 0 : pos + 1);
  if (tail.size() > max_chars) tail = "…" + tail.substr(tail.size() - max_chars);
  return tail;
}

json settingsJson(const CampaignOptions& o) {
  return {{"world", normal(o.world)},
          {"rules_context", normal(o.rules_context)},
          {"rules_free", normal(o.rules_free)},
          {"duration_s", o.duration_s}};
}

/// OUT/campaign.json holds the settings that make run folders comparable; a resume with other
/// settings would mix missions of different experiments.
void checkOrWriteCampaignFile(const CampaignOptions& o) {
  const fs::path file = o.out_dir / "campaign.json";
  const json want = settingsJson(o);
  if (fs::exists(file)) {
    std::ifstream in(file);
    json have;
    try {
      have = json::parse(in);
    } catch (const json::parse_error& e) {
      throw InputError(file.string(), 0, std::string("not JSON: ") + e.what());
    }
    for (const auto& [key, value] : want.items()) {
      if (!have.contains(key) || have[key] != value) {
        throw InputError(file.string(), 0,
                         "this folder holds an experiment with " + key + " = " +
                             (have.contains(key) ? have[key].dump() : std::string("(none)")) +
                             ", not " + value.dump() +
                             ": use another --out, or the same settings to resume");
      }
    }
    return;
  }
  std::ofstream out(file);
  out << want.dump(2) << "\n";
  if (!out) throw InputError(file.string(), 0, "cannot write");
}

struct Child {
  pid_t pid = -1;
  std::size_t run = 0;  // index into the plan
};

/// Starts `argv` with stdout and stderr into files of `dir`. Returns the pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& dir) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string out = (dir / "stdout.log").string();
  const std::string err = (dir / "stderr.log").string();
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  // Each child leads its own process group, so that a stop reaches whatever it started too
  // (kill(-pid)), and a terminal's Ctrl-C reaches only the experiment, which then stops them.
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw InputError(args[0], 0, std::string("cannot start: ") + std::strerror(rc));
  return pid;
}

}  // namespace

void CampaignOptions::validate() const {
  if (runs < 1) throw InputError("", 0, "--runs must be at least 1");
  if (jobs < 1) throw InputError("", 0, "--jobs must be at least 1");
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count) {
    throw InputError("", 0, "--shard must be I/N with 1 <= I <= N");
  }
  if (!(duration_s > 0.0)) throw InputError("", 0, "--duration must be positive (seconds)");
  if (!fs::is_directory(world)) {
    throw InputError(world.string(), 0, "no such world folder (expected a folder with world.yaml)");
  }
  for (const fs::path& r : {rules_context, rules_free}) {
    if (!fs::is_regular_file(r)) throw InputError(r.string(), 0, "no such rule file");
  }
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

std::vector<PlannedRun> planRuns(const CampaignOptions& o) {
  std::vector<PlannedRun> plan;
  for (std::size_t i = 1; i <= o.runs; ++i) {
    if (!inShard(i, o.shard_index, o.shard_count)) continue;
    const std::uint64_t seed = o.first_seed + i - 1;
    for (const auto& [system, rules] :
         {std::pair{kContext, &o.rules_context}, std::pair{kContextFree, &o.rules_free}}) {
      plan.push_back(
          {system, seed, *rules, o.out_dir / "runs" / system / ("seed-" + std::to_string(seed))});
    }
  }
  return plan;
}

bool runFinished(const fs::path& dir) {
  if (!fs::exists(dir / "summary.json")) return false;
  try {
    readRunSummary(dir / "summary.json");
    return true;
  } catch (const InputError&) {
    return false;
  }
}

Campaign::Campaign(CampaignOptions options) : options_(std::move(options)) { options_.validate(); }

CampaignResult Campaign::run(const std::atomic<bool>& stop,
                             const std::function<void(const Progress&)>& on_progress) {
  const CampaignOptions& o = options_;
  const auto t0 = Clock::now();
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw InputError(o.out_dir.string(), 0, "cannot create the folder: " + ec.message());
  checkOrWriteCampaignFile(o);

  const std::vector<PlannedRun> plan = planRuns(o);
  CampaignResult result;
  std::vector<bool> finished(plan.size(), false);
  std::vector<std::size_t> to_launch;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    if (runFinished(plan[k].dir)) {
      finished[k] = true;
      ++result.skipped;
    } else {
      to_launch.push_back(k);
    }
  }
  std::map<std::size_t, FailedRun> failures;
  std::vector<Child> running;
  std::size_t next = 0, done_now = 0;
  auto last_report = Clock::now();
  const auto report = [&] {
    last_report = Clock::now();
    if (!on_progress) return;
    Progress p;
    p.done = result.skipped + done_now;
    p.failed = failures.size();
    p.running = running.size();
    p.total = plan.size();
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const std::size_t ended = done_now + failures.size();
    if (ended > 0) {
      p.eta_s =
          elapsed / static_cast<double>(ended) * static_cast<double>(p.total - p.done - p.failed);
    }
    on_progress(p);
  };
  report();

  while (true) {
    while (!stop && running.size() < o.jobs && next < to_launch.size()) {
      const std::size_t k = to_launch[next++];
      const PlannedRun& r = plan[k];
      fs::remove_all(r.dir, ec);  // an unfinished folder of an earlier attempt
      fs::create_directories(r.dir, ec);
      if (ec) throw InputError(r.dir.string(), 0, "cannot create the run folder: " + ec.message());
      std::vector<std::string> args{o.executable.string()};
      args.insert(args.end(), o.executable_prefix_args.begin(), o.executable_prefix_args.end());
      char duration[64];
      std::snprintf(duration, sizeof duration, "%.17g", o.duration_s);
      for (const std::string& a :
           {std::string("run"), std::string("--world"), o.world.string(), std::string("--rules"),
            r.rules.string(), std::string("--duration"), std::string(duration),
            std::string("--seed"), std::to_string(r.seed), std::string("--out"), r.dir.string()}) {
        args.push_back(a);
      }
      running.push_back({spawn(args, r.dir), k});
      ++result.spawned;
      report();
    }
    if (running.empty()) break;
    if (stop) {
      for (const Child& c : running) kill(-c.pid, SIGTERM);
      for (const Child& c : running) {
        int status = 0;
        while (waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
        }
        // A child that finished its summary before the signal still counts.
        if (runFinished(plan[c.run].dir)) {
          finished[c.run] = true;
          ++done_now;
        }
      }
      running.clear();
      break;
    }
    bool changed = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t w = waitpid(it->pid, &status, WNOHANG);
      if (w == 0 || (w < 0 && errno == EINTR)) {
        ++it;
        continue;
      }
      const PlannedRun& r = plan[it->run];
      const bool ok = w > 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
      if (ok && runFinished(r.dir)) {
        finished[it->run] = true;
        ++done_now;
      } else if (stop && !(w > 0 && WIFEXITED(status))) {
        // Killed by the same Ctrl-C: unfinished, not failed.
      } else {
        FailedRun f{r.system, r.seed, -1, 0, readTail(r.dir / "stderr.log")};
        if (w > 0 && WIFEXITED(status)) f.exit_code = WEXITSTATUS(status);
        if (w > 0 && WIFSIGNALED(status)) f.signal = WTERMSIG(status);
        if (ok) f.stderr_tail += "\n(exit 0 but no readable summary.json)";
        failures[it->run] = f;
      }
      it = running.erase(it);
      changed = true;
    }
    if (changed || Clock::now() - last_report > std::chrono::seconds(1)) {
      report();  // at least once a second, so that the ETA moves
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  result.interrupted = stop && std::count(finished.begin(), finished.end(), true) +
                                       static_cast<long>(failures.size()) <
                                   static_cast<long>(plan.size());
  ExperimentData& d = result.data;
  d.settings.world = normal(o.world);
  d.settings.rules_context = normal(o.rules_context);
  d.settings.rules_free = normal(o.rules_free);
  d.settings.duration_s = o.duration_s;
  if (o.shard_count > 1) {
    d.settings.shard = std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count);
  }
  std::set<std::uint64_t> seeds;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    seeds.insert(plan[k].seed);
    if (!finished[k]) continue;
    RunRecord rec = readRunSummary(plan[k].dir / "summary.json");
    (plan[k].system == std::string(kContext) ? d.context : d.context_free)
        .push_back(std::move(rec));
  }
  d.settings.seeds.assign(seeds.begin(), seeds.end());
  for (auto& [k, f] : failures) d.failed.push_back(f);
  d.interrupted = result.interrupted;
  result.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  report();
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
      if (a.rules_context != s.rules_context)
        mismatch("context rules", a.rules_context, s.rules_context);
      if (a.rules_free != s.rules_free) mismatch("context-free rules", a.rules_free, s.rules_free);
      if (a.duration_s != s.duration_s) {
        mismatch("duration", std::to_string(a.duration_s) + " s",
                 std::to_string(s.duration_s) + " s");
      }
    }
    seeds.insert(s.seeds.begin(), s.seeds.end());
    d.interrupted = d.interrupted || (j.contains("interrupted") && j["interrupted"] == true);
    failed.insert(failed.end(), f.begin(), f.end());
    for (const std::uint64_t seed : s.seeds) {
      for (const char* system : {kContext, kContextFree}) {
        const fs::path run = dir / "runs" / system / ("seed-" + std::to_string(seed));
        if (runFinished(run) && !runs.contains({system, seed})) {
          runs.emplace(std::pair{std::string(system), seed}, readRunSummary(run / "summary.json"));
        }
      }
    }
  }
  d.settings.seeds.assign(seeds.begin(), seeds.end());
  for (auto& [key, rec] : runs) {
    (key.first == kContext ? d.context : d.context_free).push_back(std::move(rec));
  }
  for (const FailedRun& f : failed) {
    if (!runs.contains({f.system, f.seed})) d.failed.push_back(f);
  }
  return d;
}

}  // namespace ctxsar::experiment
