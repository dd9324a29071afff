// ctxsar run: one mission on the simulator (docs/mission.md).

#include "commands.hpp"

#include <ctxsar/context/prolog_runtime.hpp>
#include <ctxsar/core/error.hpp>
#include <ctxsar/mission/mission.hpp>
#include <ctxsar/robot/ompl_planner.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

namespace ctxsar::app {
namespace {

namespace fs = std::filesystem;

struct RunArgs {
  std::string world, rules;
  double duration_s = 900.0;
  std::uint64_t seed = 1;
  double realtime = 0.0;
  double hazard_scale = 1.0;
  std::string out;
};

int runMission(const RunArgs& a) {
  robot::seedOmplProcessOnce(static_cast<std::uint32_t>(a.seed));  // first OMPL use in the process
  mission::MissionOptions o;
  o.world_dir = a.world.empty() ? shippedPath("maps/german_open_2008") : fs::path(a.world);
  o.rules_file = a.rules.empty() ? shippedPath("prolog/rules/context.pl") : fs::path(a.rules);
  o.duration_s = a.duration_s;
  o.seed = a.seed;
  o.realtime = a.realtime;
  o.hazard_scale = a.hazard_scale;
  o.out_dir = a.out.empty() ? fs::path("out") / ("run-" + std::to_string(a.seed)) : fs::path(a.out);
  o.validate();  // bad options are bad input before Prolog starts
  context::PrologRuntime runtime;
  mission::Mission m(runtime, o);
  const auto wall0 = std::chrono::steady_clock::now();
  const mission::MissionSummary s = m.run();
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
                "0: as fast as possible (default); X: paced at X simulated seconds per wall "
                "second. The mission is the same either way (deterministic)");
  r->add_option("--hazard-scale", args->hazard_scale,
                "X > 0: stalls X times as likely and X times as slow to escape (docs/simulation.md; "
                "default 1)");
  r->add_option("--out", args->out, "output folder (default out/run-<seed>)");
  r->callback([&run, args] { run = [args] { return runMission(*args); }; });
}

}  // namespace ctxsar::app
