// `ctxsar experiment`: the paper's experiment (Tables 5 and 6), every mission in its own
// `ctxsar run` process; `ctxsar experiment merge`: one report from several shards;
// `ctxsar experiment sweep`: the strongest fixed baseline; `ctxsar experiment table`: one table
// over several experiments (the sensitivity study). docs/experiments.md describes the outputs.

#include "build_info.hpp"
#include "commands.hpp"

#include <ctxsar/context/prolog_runtime.hpp>
#include <ctxsar/context/reasoner.hpp>
#include <ctxsar/core/error.hpp>
#include <ctxsar/core/number_text.hpp>
#include <ctxsar/experiment/campaign.hpp>
#include <ctxsar/experiment/condition_table.hpp>
#include <ctxsar/experiment/equivalence.hpp>
#include <ctxsar/experiment/report.hpp>
#include <ctxsar/experiment/robustness.hpp>
#include <ctxsar/experiment/sweep.hpp>
#include <ctxsar/robot/robot_options_text.hpp>
#include <ctxsar/sim/sim_options_text.hpp>

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace ctxsar::app {
namespace {

namespace fs = std::filesystem;

constexpr int kExitInterrupted = 130;

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void onStopSignal(int) { g_stop.store(true); }

struct ExperimentArgs {
  std::size_t runs = 10;
  std::size_t jobs = 0;  // 0: hardware concurrency
  std::string world, rules_context, rules_free;
  std::string baseline;             ///< --baseline FILE: a third system's rules
  std::string worlds = "default";   ///< --worlds default|generated
  std::size_t pairs_per_world = 1;  ///< --pairs-per-world K
  double duration_s = 900.0;
  double hazard_scale = 1.0;
  std::vector<std::string> sim;    ///< --sim KEY=VALUE
  std::vector<std::string> robot;  ///< --robot KEY=VALUE
  std::uint64_t seed = 1;
  std::string out = "out/experiment";
  std::string shard;
};

struct SweepArgs {
  std::vector<std::string> params;
  std::size_t runs = 4;
  std::size_t jobs = 0;  // 0: hardware concurrency
  std::string world;
  double duration_s = 900.0;
  double hazard_scale = 1.0;
  std::vector<std::string> sim;    ///< --sim KEY=VALUE
  std::vector<std::string> robot;  ///< --robot KEY=VALUE
  std::uint64_t seed = 1;
  std::string out = "out/sweep";
  bool dry_run = false;
};

struct TableArgs {
  std::vector<std::string> dirs;
  std::string out, csv;
};

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
};

std::string clock(double s) {
  if (s < 0) return "?";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  }
  return buf;
}

fs::path selfExecutable() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("/proc/self/exe", 0, "cannot find the ctxsar binary: " + ec.message());
  return exe;
}

void printProgress(bool tty, const experiment::Progress& p) {
  if (!tty) return;
  std::fprintf(stderr, "\r\033[Kruns %zu/%zu done, %zu running", p.done, p.total, p.running);
  if (p.failed > 0) std::fprintf(stderr, ", %zu failed", p.failed);
  std::fprintf(stderr, ", ETA %s", clock(p.eta_s).c_str());
  std::fflush(stderr);
}

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

/// The --sim KEY=VALUE arguments, checked here before any child runs (each child would refuse
/// them with exit 2). @throws ctxsar::InputError naming the bad one.
sim::SimOverrides checkedSimOverrides(const std::vector<std::string>& args) {
  sim::SimOverrides overrides;
  for (const std::string& kv : args) sim::parseSimOverride(kv, overrides);
  sim::SimOptions checked;
  sim::applySimOverrides(overrides, checked);
  return overrides;
}

/// The --robot KEY=VALUE arguments, checked likewise. @throws ctxsar::InputError.
robot::RobotOverrides checkedRobotOverrides(const std::vector<std::string>& args) {
  robot::RobotOverrides overrides;
  for (const std::string& kv : args) robot::parseRobotOverride(kv, overrides);
  robot::NavigatorOptions checked;
  robot::applyRobotOverrides(overrides, checked);
  return overrides;
}

int runExperiment(const ExperimentArgs& a) {
  experiment::CampaignOptions o;
  o.runs = a.runs;
  o.jobs = a.jobs > 0 ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
  o.generated_worlds = a.worlds == experiment::kGeneratedWorlds;
  if (o.generated_worlds && !a.world.empty())
    throw InputError("", 0, "--world and --worlds generated exclude each other");
  o.pairs_per_world = a.pairs_per_world;
  if (!o.generated_worlds)
    o.world = a.world.empty() ? shippedPath("maps/german_open_2008") : fs::path(a.world);
  o.rules_context =
      a.rules_context.empty() ? shippedPath("prolog/rules/context.pl") : fs::path(a.rules_context);
  o.rules_free =
      a.rules_free.empty() ? shippedPath("prolog/rules/context_free.pl") : fs::path(a.rules_free);
  o.rules_baseline = a.baseline;
  o.duration_s = a.duration_s;
  o.hazard_scale = a.hazard_scale;
  o.sim_overrides = checkedSimOverrides(a.sim);
  o.robot_overrides = checkedRobotOverrides(a.robot);
  o.first_seed = a.seed;
  o.out_dir = a.out;
  if (!a.shard.empty()) std::tie(o.shard_index, o.shard_count) = experiment::parseShard(a.shard);
  o.executable = selfExecutable();
  o.build = buildInfo();
  experiment::Campaign campaign(o);  // validates: bad input exits 2 before anything runs

  const bool tty = isatty(STDERR_FILENO) != 0;
  installStopHandlers();
  const experiment::CampaignResult r =
      campaign.run(g_stop, [tty](const experiment::Progress& p) { printProgress(tty, p); });
  if (tty) std::fprintf(stderr, "\r\033[K");
  experiment::writeOutputs(r.data, o.out_dir);

  const std::size_t total = experiment::planRuns(o).size();
  const std::size_t done =
      r.data.context.size() + r.data.context_free.size() + r.data.baseline.size();
  std::fprintf(stderr,
               "experiment: %zu/%zu runs done (%zu already done before), %zu failed, %s wall%s -> "
               "%s\n",
               done, total, r.skipped, r.data.failed.size(), clock(r.wall_s).c_str(),
               r.interrupted ? ", interrupted (run the same command to resume)" : "",
               (o.out_dir / "report.md").c_str());
  for (const experiment::FailedRun& f : r.data.failed) {
    std::fprintf(stderr, "  failed: %s seed %llu (%s %d): %s\n", f.system.c_str(),
                 static_cast<unsigned long long>(f.seed), f.signal ? "signal" : "exit",
                 f.signal ? f.signal : f.exit_code, f.stderr_tail.c_str());
  }
  if (r.interrupted) return kExitInterrupted;
  return r.data.failed.empty() ? kExitOk : kExitCheckFailed;
}

int runMerge(const MergeArgs& a) {
  std::vector<fs::path> dirs(a.dirs.begin(), a.dirs.end());
  const experiment::ExperimentData d = experiment::mergeExperiments(dirs);
  experiment::writeOutputs(d, a.out);
  std::fprintf(stderr, "experiment merge: %zu folders, %zu + %zu runs, %zu failed -> %s\n",
               dirs.size(), d.context.size(), d.context_free.size(), d.failed.size(),
               (fs::path(a.out) / "report.md").c_str());
  return d.failed.empty() ? kExitOk : kExitCheckFailed;
}

int runSweep(const SweepArgs& a) {
  experiment::SweepOptions o;
  for (const std::string& p : a.params) o.parameters.push_back(experiment::parseSweepParameter(p));
  o.runs = a.runs;
  o.jobs = a.jobs > 0 ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
  o.world = a.world.empty() ? shippedPath("maps/german_open_2008") : fs::path(a.world);
  o.duration_s = a.duration_s;
  o.hazard_scale = a.hazard_scale;
  o.sim_overrides = checkedSimOverrides(a.sim);
  o.robot_overrides = checkedRobotOverrides(a.robot);
  o.first_seed = a.seed;
  o.out_dir = a.out;
  o.executable = selfExecutable();
  const experiment::Sweep sweep(o);  // validates: bad input exits 2 before anything runs

  // The generated files pass the loader every rule file passes (the one `ctxsar run` uses),
  // before any mission starts.
  const std::vector<fs::path> files = sweep.writeRuleFiles();
  {
    context::PrologRuntime runtime;
    for (const fs::path& f : files) {
      context::Reasoner reasoner(runtime);
      const context::LoadResult loaded = reasoner.load(f);
      if (!loaded.ok) {
        std::string msg =
            "a generated sweep setting does not load (is every --param a Table 2 "
            "parameter with values of its domain? docs/rules.md §7):";
        for (const auto& d : loaded.diagnostics) msg += "\n  " + d.format();
        throw InputError(f.string(), 0, msg);
      }
    }
  }
  const std::size_t total = sweep.settings().size() * o.runs;
  if (a.dry_run) {
    std::printf(
        "sweep: %zu settings x %zu seeds = %zu missions (dry run: nothing ran); rule files "
        "in %s\n",
        sweep.settings().size(), o.runs, total, (o.out_dir / "rules").c_str());
    for (const fs::path& f : files) std::printf("  %s\n", f.c_str());
    return kExitOk;
  }
  const bool tty = isatty(STDERR_FILENO) != 0;
  installStopHandlers();
  const experiment::SweepResult r =
      sweep.run(g_stop, [tty](const experiment::Progress& p) { printProgress(tty, p); });
  if (tty) std::fprintf(stderr, "\r\033[K");
  std::size_t done = 0;
  for (const auto& row : r.rows) done += row.runs.size();
  std::fprintf(stderr,
               "sweep: %zu settings, %zu/%zu runs done (%zu already done before), %zu failed, %s "
               "wall%s -> %s\n",
               r.rows.size(), done, total, r.skipped, r.failed.size(), clock(r.wall_s).c_str(),
               r.interrupted ? ", interrupted (run the same command to resume)" : "",
               (o.out_dir / "sweep.md").c_str());
  if (!r.rows.empty() && done > 0) {
    const auto& best = r.rows.front();
    std::fprintf(stderr, "  best: %s, %.0f m2 mean at %s s over %zu runs, %zu stalled -> %s\n",
                 best.setting.id.c_str(), best.mean_m2, r.sample.c_str(), best.runs.size(),
                 best.stalled, (o.out_dir / "best.pl").c_str());
  }
  for (const experiment::FailedRun& f : r.failed) {
    std::fprintf(stderr, "  failed: %s seed %llu (%s %d): %s\n", f.system.c_str(),
                 static_cast<unsigned long long>(f.seed), f.signal ? "signal" : "exit",
                 f.signal ? f.signal : f.exit_code, f.stderr_tail.c_str());
  }
  if (r.interrupted) return kExitInterrupted;
  return r.failed.empty() ? kExitOk : kExitCheckFailed;
}

struct RobustnessArgs {
  std::size_t runs = 10, confirm_runs = 30, confirm = 5;
  std::size_t jobs = 0;  // 0: hardware concurrency
  double duration_s = 900.0;
  double factor = 2.0;
  std::string only;  ///< KEY,KEY,...
  std::string world, rules_context, rules_free;
  std::uint64_t seed = 1;
  std::string out = "out/robustness";
  bool dry_run = false;
};

int runRobustnessStudy(const RobustnessArgs& a) {
  experiment::RobustnessOptions o;
  o.runs = a.runs;
  o.confirm_runs = a.confirm_runs;
  o.confirm = a.confirm;
  o.factor = a.factor;
  for (std::size_t start = 0; start < a.only.size();) {
    const std::size_t comma = std::min(a.only.find(',', start), a.only.size());
    if (comma > start) o.only.push_back(a.only.substr(start, comma - start));
    start = comma + 1;
  }
  experiment::CampaignOptions& c = o.campaign;
  c.jobs = a.jobs > 0 ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
  c.world = a.world.empty() ? shippedPath("maps/german_open_2008") : fs::path(a.world);
  c.rules_context =
      a.rules_context.empty() ? shippedPath("prolog/rules/context.pl") : fs::path(a.rules_context);
  c.rules_free =
      a.rules_free.empty() ? shippedPath("prolog/rules/context_free.pl") : fs::path(a.rules_free);
  c.duration_s = a.duration_s;
  c.first_seed = a.seed;
  c.out_dir = a.out;
  c.executable = selfExecutable();
  c.build = buildInfo();
  c.runs = o.runs;
  c.validate();
  const std::vector<experiment::RobustnessSetting> settings = experiment::robustnessSettings(o);
  std::fprintf(stderr, "robustness: %zu settings x %zu pairs = %zu screen missions",
               settings.size(), o.runs, settings.size() * o.runs * 2);
  std::fprintf(stderr,
               ", then up to %zu confirmations x %zu pairs (with the documented constants)\n",
               o.confirm, o.confirm_runs);
  std::fprintf(stderr, "left out (not physical constants):\n");
  for (const auto& [key, why] : experiment::robustnessLeftOut())
    std::fprintf(stderr, "  %s: %s\n", key.c_str(), why.c_str());
  if (a.dry_run) {
    for (const auto& s : settings)
      std::printf("%s\t%s\n", s.id.c_str(), s.key.empty() ? "" : shortestNumber(s.value).c_str());
    return kExitOk;
  }
  installStopHandlers();
  const experiment::RobustnessReport r = experiment::runRobustness(
      o, g_stop,
      [](const std::string& line) { std::fprintf(stderr, "robustness: %s\n", line.c_str()); });
  std::fprintf(
      stderr,
      "robustness: %zu screen settings and %zu confirmations done, %zu failed runs%s -> %s\n",
      r.screen.size(), r.confirmations.size(), r.failed_runs,
      r.interrupted ? ", interrupted (run the same command to resume)" : "",
      (fs::path(a.out) / "robustness.md").c_str());
  if (r.interrupted) return kExitInterrupted;
  return r.failed_runs == 0 ? kExitOk : kExitCheckFailed;
}

struct EquivalenceArgs {
  std::string base, candidate;
  double margin = 0.10;
  double system_margin = 0.15;
  std::string out;
};

int runEquivalence(const EquivalenceArgs& a) {
  experiment::EquivalenceOptions o;
  o.margin = a.margin;
  o.system_margin = a.system_margin;
  const experiment::EquivalenceVerdict v =
      experiment::compareRevisions(experiment::mergeExperiments({fs::path(a.base)}),
                                   experiment::mergeExperiments({fs::path(a.candidate)}), o);
  std::cout << v.markdown;
  if (!a.out.empty()) {
    std::ofstream md(a.out);
    md << v.markdown;
    // FILE.md and FILE.json (FILE.md.json for an --out without the .md extension).
    fs::path json_file = a.out;
    if (json_file.extension() == ".md")
      json_file.replace_extension(".json");
    else
      json_file += ".json";
    std::ofstream js(json_file);
    js << v.json.dump(2) << "\n";
    if (!md || !js) throw InputError(a.out, 0, "cannot write");
  }
  return v.equivalent ? kExitOk : kExitCheckFailed;
}

int runTable(const TableArgs& a) {
  std::vector<experiment::ConditionRow> rows;
  std::size_t failed = 0;
  for (const std::string& dir : a.dirs) {
    const experiment::ExperimentData d = experiment::mergeExperiments({fs::path(dir)});
    fs::path p = fs::path(dir).lexically_normal();
    if (p.filename().empty()) p = p.parent_path();
    rows.push_back(experiment::conditionRow(p.filename().string(), d));
    failed += d.failed.size();
  }
  const std::string md = experiment::conditionTableMarkdown(rows);
  std::cout << md;
  const auto write = [](const std::string& file, const std::string& text) {
    std::ofstream out(file);
    out << text;
    if (!out) throw InputError(file, 0, "cannot write");
  };
  if (!a.out.empty()) write(a.out, md);
  if (!a.csv.empty()) write(a.csv, experiment::conditionTableCsv(rows));
  return failed == 0 ? kExitOk : kExitCheckFailed;
}

/// CLI11's PositiveNumber prints the whole double range on failure; say plainly what is expected.
CLI::Validator positive(bool integer) {
  return CLI::Validator(
      [integer](const std::string& v) -> std::string {
        const char* what = integer ? "a positive integer" : "a positive number";
        std::size_t used = 0;
        try {
          const double x = std::stod(v, &used);
          const bool whole = v.find_first_not_of("0123456789") == std::string::npos;
          if (used == v.size() && x > 0 && (!integer || whole)) return "";
        } catch (const std::exception&) {
        }
        return std::string("expected ") + what + ", got '" + v + "'";
      },
      integer ? "POSITIVE INTEGER" : "POSITIVE");
}

const CLI::Validator kNonNegativeInteger(
    [](const std::string& v) -> std::string {
      return !v.empty() && v.find_first_not_of("0123456789") == std::string::npos
                 ? ""
                 : "expected a non-negative integer, got '" + v + "'";
    },
    "NONNEGATIVE INTEGER");

}  // namespace

void registerExperimentCommand(CLI::App& app, Runner& run) {
  auto args = std::make_shared<ExperimentArgs>();
  auto* e = app.add_subcommand(
      "experiment",
      "The paper's experiment: N missions per system (context.pl vs context_free.pl) on the same "
      "seeds, each in its own process; report.md, summary.json, runs.csv and figures in --out");
  e->footer(
      "Resume: run the same command again; finished runs (summary.json present) are skipped.\n"
      "Exit codes: 0 every run finished, 1 a run failed (listed in report.md), 2 bad input or\n"
      "usage, 130 interrupted (SIGINT/SIGTERM; partial report written). docs/experiments.md.");
  e->add_option("--runs", args->runs, "missions per system (seed pairs)")
      ->check(positive(true))
      ->capture_default_str();
  e->add_option("--jobs", args->jobs, "missions at once (default: the number of cores)")
      ->check(positive(true));
  e->add_option("--world", args->world, "world folder (default maps/german_open_2008)");
  e->add_option("--rules-context", args->rules_context,
                "rules of the context-based system (default prolog/rules/context.pl)");
  e->add_option("--rules-free", args->rules_free,
                "rules of the context-free system (default prolog/rules/context_free.pl)");
  e->add_option("--worlds", args->worlds,
                "default: every pair on --world; generated: pair i on a world generated from seed "
                "S0 + (i - 1) / K with the default world's generator settings (OUT/worlds/)")
      ->check(CLI::IsMember({"default", "generated"}))
      ->capture_default_str();
  e->add_option("--pairs-per-world", args->pairs_per_world,
                "K: seed pairs on each generated world (with --worlds generated)")
      ->check(positive(true))
      ->capture_default_str();
  e->add_option("--baseline", args->baseline,
                "FILE: a third system's rules (typically the winner of experiment sweep) on the "
                "same seeds; the report and summary.json's paired compare context with it too");
  e->add_option("--duration", args->duration_s, "simulated seconds per mission")
      ->check(positive(false))
      ->capture_default_str();
  e->add_option("--hazard-scale", args->hazard_scale,
                "every mission's ctxsar run --hazard-scale: stalls X times as likely and as slow "
                "to escape (docs/simulation.md)")
      ->check(positive(false))
      ->capture_default_str();
  e->add_option("--sim", args->sim,
                "KEY=VALUE: every mission's ctxsar run --sim (a simulator constant, "
                "docs/simulation.md; repeatable; recorded in campaign.json and the report)")
      ->allow_extra_args(false);
  e->add_option("--robot", args->robot,
                "KEY=VALUE: every mission's ctxsar run --robot (an S module option, the same for "
                "both systems, docs/navigation.md; repeatable; recorded in campaign.json and the "
                "report)")
      ->allow_extra_args(false);
  e->add_option("--seed", args->seed, "seed of run 1; run i uses seed S0 + i - 1")
      ->check(kNonNegativeInteger)
      ->capture_default_str();
  e->add_option("--out", args->out, "output folder")->capture_default_str();
  e->add_option("--shard", args->shard,
                "run only shard I of N (1-based): seed pairs i with (i - 1) mod N = I - 1");

  auto margs = std::make_shared<MergeArgs>();
  auto* m = e->add_subcommand(
      "merge", "Combine the outputs of several experiments (shards) into one report");
  m->add_option("DIR", margs->dirs, "experiment output folders (each with summary.json and runs/)")
      ->required()
      ->check(CLI::ExistingDirectory);
  m->add_option("--out", margs->out, "output folder of the merged report")->required();
  m->footer(
      "Exit codes: 0 success, 1 a merged run had failed, 2 bad input (e.g. shards with\n"
      "different world, rules or duration).");
  m->callback([&run, margs] { run = [margs] { return runMerge(*margs); }; });

  auto sargs = std::make_shared<SweepArgs>();
  auto* sw = e->add_subcommand(
      "sweep",
      "The strongest fixed baseline: every combination of --param values as a context-free rule "
      "file, each run on the same seeds, ranked by the mean explored area at the last checkpoint");
  sw->add_option("--param", sargs->params,
                 "NAME=V1,V2,... a Table 2 parameter and the values to try (repeat for each "
                 "parameter), e.g. --param max_speed=lowSpeed,mediumSpeed,highSpeed")
      ->required();
  sw->add_option("--runs", sargs->runs, "seeds per setting")
      ->check(positive(true))
      ->capture_default_str();
  sw->add_option("--jobs", sargs->jobs, "missions at once (default: the number of cores)")
      ->check(positive(true));
  sw->add_option("--world", sargs->world, "world folder (default maps/german_open_2008)");
  sw->add_option("--duration", sargs->duration_s, "simulated seconds per mission")
      ->check(positive(false))
      ->capture_default_str();
  sw->add_option("--hazard-scale", sargs->hazard_scale, "as ctxsar experiment --hazard-scale")
      ->check(positive(false))
      ->capture_default_str();
  sw->add_option("--sim", sargs->sim, "as ctxsar experiment --sim")->allow_extra_args(false);
  sw->add_option("--robot", sargs->robot, "as ctxsar experiment --robot")->allow_extra_args(false);
  sw->add_option("--seed", sargs->seed, "first seed; the settings all run seeds S0 ... S0 + N - 1")
      ->check(kNonNegativeInteger)
      ->capture_default_str();
  sw->add_option("--out", sargs->out, "output folder")->capture_default_str();
  sw->add_flag("--dry-run", sargs->dry_run,
               "write and load the rule files, print the plan, run nothing");
  sw->footer(
      "Writes OUT/rules/<setting>.pl, OUT/runs/<setting>/seed-<n>/, sweep.csv, sweep_runs.csv,\n"
      "sweep.md and best.pl. Resume: the same command again. Exit codes: 0 every run finished,\n"
      "1 a run failed, 2 bad input (a generated file that does not load), 130 interrupted.");
  sw->callback([&run, sargs] { run = [sargs] { return runSweep(*sargs); }; });

  auto targs = std::make_shared<TableArgs>();
  auto* tb = e->add_subcommand(
      "table",
      "One Markdown table over several experiment folders (one row each, labelled by the "
      "folder's name): areas C and NC, difference, Welch p, stalls, victims, time to live");
  tb->add_option("DIR", targs->dirs, "experiment output folders (each with summary.json and runs/)")
      ->required()
      ->check(CLI::ExistingDirectory);
  tb->add_option("--out", targs->out, "also write the Markdown table to this file");
  tb->add_option("--csv", targs->csv, "also write the table as CSV to this file");
  tb->footer("Exit codes: 0 success, 1 an experiment had failed runs, 2 bad input.");
  tb->callback([&run, targs] { run = [targs] { return runTable(*targs); }; });

  auto eargs = std::make_shared<EquivalenceArgs>();
  auto* eq = e->add_subcommand(
      "equivalence",
      "Are two revisions' experiments (same settings and seeds) equivalent? Two one-sided tests "
      "on the mean area of every mission, and each system's 90 % interval (scripts/equivalence)");
  eq->add_option("BASE", eargs->base, "the base revision's experiment folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  eq->add_option("NEW", eargs->candidate, "the new revision's experiment folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  eq->add_option("--margin", eargs->margin,
                 "M: equivalent within +-M of the base mean area (a share: 0.10 is 10 %)")
      ->check(positive(false))
      ->capture_default_str();
  eq->add_option("--system-margin", eargs->system_margin,
                 "each system's 90 % interval of the area difference within +- this share")
      ->check(positive(false))
      ->capture_default_str();
  eq->add_option("--out", eargs->out, "also write the verdict to FILE (.md) and FILE's .json");
  eq->footer(
      "Exit codes: 0 equivalent, 1 not shown equivalent, 2 bad input (settings or seeds\n"
      "that differ, unfinished runs). docs/statistics.md.");
  eq->callback([&run, eargs] { run = [eargs] { return runEquivalence(*eargs); }; });

  auto rargs = std::make_shared<RobustnessArgs>();
  auto* rb = e->add_subcommand(
      "robustness",
      "Robustness to every constant: the experiment at the documented constants, then each "
      "hazard, photo, victim-sensor and battery constant x F and / F; flagged ones confirmed");
  rb->add_option("--runs", rargs->runs, "seed pairs per screen setting")
      ->check(positive(true))
      ->capture_default_str();
  rb->add_option("--confirm-runs", rargs->confirm_runs, "seed pairs per confirmation")
      ->check(positive(true))
      ->capture_default_str();
  rb->add_option("--confirm", rargs->confirm, "flagged settings confirmed, most influential first")
      ->capture_default_str();
  rb->add_option("--duration", rargs->duration_s, "simulated seconds per mission")
      ->check(positive(false))
      ->capture_default_str();
  rb->add_option("--factor", rargs->factor,
                 "F: each constant x F and / F (a probability on its odds)")
      ->capture_default_str();
  rb->add_option("--only", rargs->only, "KEY,KEY,...: only these constants (--sim keys)");
  rb->add_option("--jobs", rargs->jobs, "missions at once (default: the number of cores)")
      ->check(positive(true));
  rb->add_option("--world", rargs->world, "world folder (default maps/german_open_2008)");
  rb->add_option("--rules-context", rargs->rules_context, "as ctxsar experiment --rules-context");
  rb->add_option("--rules-free", rargs->rules_free, "as ctxsar experiment --rules-free");
  rb->add_option("--seed", rargs->seed, "first seed of the screen (confirmations: S0 + 1000 ...)")
      ->check(kNonNegativeInteger)
      ->capture_default_str();
  rb->add_option("--out", rargs->out, "output folder")->capture_default_str();
  rb->add_flag("--dry-run", rargs->dry_run,
               "print the settings and the left-out keys, run nothing");
  rb->footer(
      "Writes OUT/screen/<setting>/ and OUT/confirm/<setting>/ (experiment folders), "
      "robustness.md,\n"
      "robustness.csv and fig_tornado.png. Resume: the same command again. Exit codes: 0 done,\n"
      "1 a run failed, 2 bad input, 130 interrupted. docs/experiments.md.");
  rb->callback([&run, rargs] { run = [rargs] { return runRobustnessStudy(*rargs); }; });

  e->callback([&run, args, m, sw, tb, eq, rb] {
    if (m->parsed() || sw->parsed() || tb->parsed() || eq->parsed() || rb->parsed()) return;
    run = [args] { return runExperiment(*args); };
  });
}

}  // namespace ctxsar::app
