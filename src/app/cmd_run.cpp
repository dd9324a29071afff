// ctxsar run: one mission on the simulator (docs/mission.md).

#include "build_info.hpp"
#include "commands.hpp"

#include <ctxsar/context/prolog_runtime.hpp>
#include <ctxsar/context/prolog_shell.hpp>
#include <ctxsar/core/error.hpp>
#include <ctxsar/mission/mission.hpp>
#include <ctxsar/mission/mission_control.hpp>
#include <ctxsar/robot/ompl_planner.hpp>

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace ctxsar::app {
namespace {

namespace fs = std::filesystem;

struct RunArgs {
  std::string world, rules;
  double duration_s = 900.0;
  std::uint64_t seed = 1;
  std::optional<double> realtime;  ///< default 0, or 1 with --repl / --listen
  double hazard_scale = 1.0;
  std::vector<std::string> sim;  ///< --sim KEY=VALUE, in the order given
  std::vector<std::string> robot;  ///< --robot KEY=VALUE, in the order given
  std::string out;
  bool repl = false;
  std::string listen;
};

void reportReload(const mission::ReloadRecord& r) {
  if (r.ok) {
    std::fprintf(stderr, "ctxsar: t = %.1f s: reloaded %s\n", r.t_s, r.file.c_str());
    return;
  }
  std::string msg = "ctxsar: t = " + std::to_string(r.t_s) + " s: the edit of " + r.file +
                    " does not load; the last good rules stay in force:";
  for (const auto& e : r.errors) msg += "\n  " + e;
  std::fprintf(stderr, "%s\n", msg.c_str());
}

/// --repl and --listen: the mission runs on its own thread while the prompt (this thread, the
/// one that started Prolog) and the server's clients query it (docs/live.md).
mission::MissionSummary runLive(const RunArgs& a, const context::PrologRuntime& runtime,
                                mission::Mission& m,
                                const std::optional<context::ListenAddress>& address,
                                const fs::path& out_dir) {
  mission::MissionControl control;
  m.attach(control);
  context::PrologShell shell(runtime, control);
  if (address) {
    const std::uint16_t port = shell.listen(*address);
    std::fprintf(stderr, "listening on 127.0.0.1:%u\n", static_cast<unsigned>(port));
  }
  mission::MissionSummary summary;
  std::exception_ptr failure;
  std::thread mission_thread([&] {
    try {
      summary = m.run();
      if (a.repl && !control.stopRequested())  // ended by itself: the prompt stays
        std::fprintf(stderr,
                     "\n%% the mission ended at t = %.1f s, outputs in %s; the prompt stays until "
                     "Ctrl-D or halt.\n",
                     summary.end_time_s, out_dir.c_str());
    } catch (...) {
      failure = std::current_exception();
      control.ended();
    }
  });
  if (a.repl) {
    shell.runToplevel();
    control.requestStop();  // ending the prompt ends the mission, its outputs written
  }
  mission_thread.join();
  if (failure) std::rethrow_exception(failure);
  return summary;
}

int runMission(const RunArgs& a) {
  robot::seedOmplProcessOnce(static_cast<std::uint32_t>(a.seed));  // first OMPL use in the process
  mission::MissionOptions o;
  o.world_dir = a.world.empty() ? shippedPath("maps/german_open_2008") : fs::path(a.world);
  o.rules_file = a.rules.empty() ? shippedPath("prolog/rules/context.pl") : fs::path(a.rules);
  o.duration_s = a.duration_s;
  o.seed = a.seed;
  const bool live = a.repl || !a.listen.empty();
  o.realtime = a.realtime.value_or(live ? 1.0 : 0.0);
  o.threaded_context = o.realtime > 0.0;  // DESIGN §1: paced runs never block S on R
  o.hazard_scale = a.hazard_scale;
  for (const std::string& kv : a.sim) sim::parseSimOverride(kv, o.sim_overrides);
  for (const std::string& kv : a.robot) robot::parseRobotOverride(kv, o.robot_overrides);
  o.out_dir = a.out.empty() ? fs::path("out") / ("run-" + std::to_string(a.seed)) : fs::path(a.out);
  o.validate();  // bad options are bad input before Prolog starts
  // The files the mission reads, hashed before it starts (a missing one is the mission's error).
  std::vector<fs::path> read = experiment::worldFiles(o.world_dir);
  if (fs::is_regular_file(o.rules_file)) read.insert(read.begin(), o.rules_file);
  o.provenance_json = experiment::provenanceJson(buildInfo(), read).dump();
  std::optional<context::ListenAddress> address;
  if (!a.listen.empty()) address = context::ListenAddress::parse(a.listen);
  context::PrologRuntime runtime;
  mission::Mission m(runtime, o);
  m.onReload(reportReload);
  const auto wall0 = std::chrono::steady_clock::now();
  const mission::MissionSummary s = live ? runLive(a, runtime, m, address, o.out_dir) : m.run();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  char line[512];
  std::snprintf(
      line, sizeof line,
      "run seed %llu %s: %.0f s simulated (%.0f sim-s/wall-s), explored %.0f m2, %zu victims "
      "photographed, time to live %.1f s, %s, %zu stalls -> %s\n",
      static_cast<unsigned long long>(s.seed), o.rules_file.filename().c_str(), s.end_time_s,
      wall_s > 0 ? s.end_time_s / wall_s : 0.0, s.explored_final_m2, s.victims_photographed,
      s.time_to_live_s, s.fate.c_str(), s.stalls, o.out_dir.c_str());
  std::cout << line;
  return kExitOk;
}

}  // namespace

void registerRunCommand(CLI::App& app, Runner& run) {
  auto args = std::make_shared<RunArgs>();
  auto* r = app.add_subcommand(
      "run", "Run one mission on the simulator (the S loop and the context loop)");
  r->add_option("--world", args->world,
                "world folder holding world.yaml (default maps/german_open_2008)");
  r->add_option("--rules", args->rules, "rule file (default prolog/rules/context.pl)");
  r->add_option("--duration", args->duration_s, "simulated seconds (default 900)");
  r->add_option("--seed", args->seed, "mission seed (default 1)");
  r->add_option("--realtime", args->realtime,
                "0: as fast as possible, stepped and reproducible (default); X > 0: live mode, "
                "paced at X simulated seconds per wall second, the context loop on its own "
                "thread (default 1 with --repl or --listen)");
  r->add_option(
      "--hazard-scale", args->hazard_scale,
      "X > 0: stalls X times as likely and X times as slow to escape (docs/simulation.md; "
      "default 1)");
  r->add_option("--sim", args->sim,
                "KEY=VALUE: a simulator constant other than its documented value, e.g. "
                "laser_beams=181 or laser_range_m=10 (the keys of docs/simulation.md; repeatable; "
                "recorded in summary.json's sim_options)")
      ->allow_extra_args(false);
  r->add_option("--robot", args->robot,
                "KEY=VALUE: an S module option, the same for every rule set, e.g. "
                "navigator.stall_recovery=0 for the paper's robot that does not react to a stall "
                "(the keys of docs/navigation.md; repeatable; recorded in summary.json's "
                "robot_options)")
      ->allow_extra_args(false);
  r->add_option("--out", args->out, "output folder (default out/run-<seed>)");
  r->add_flag("--repl", args->repl,
              "an interactive SWI-Prolog prompt on the running mission (docs/live.md); ending "
              "the prompt ends the mission");
  r->add_option("--listen", args->listen,
                "localhost:PORT: a Prolog server on the loopback interface for other terminals "
                "(nc, telnet); localhost:0 picks a free port, printed on stderr");
  r->callback([&run, args] { run = [args] { return runMission(*args); }; });
}

}  // namespace ctxsar::app
