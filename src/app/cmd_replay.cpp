// ctxsar replay LOG --rules F: other rules on a recorded mission's snapshots, compared with the
// decisions it recorded.

#include "commands.hpp"

#include <ctxsar/context/replay.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace ctxsar::app {
namespace {

struct ReplayArgs {
  std::string log, rules;
  bool json = false, trusted = false;
};

constexpr const char* kReplayHelp =
    "Evaluate a rule file on every snapshot a mission recorded (snapshots.jsonl) and print where "
    "and when its decisions differ from the recorded ones.\n"
    "Exit codes (as diff's): 0 no difference, 1 differences found, 2 bad input (a LOG or rule file "
    "that cannot be read, a malformed LOG line; the lines replayed before it are still reported).";

// "12.0", "29.95": mission times are whole seconds but for the last cycle.
std::string timeText(double t) {
  char buf[32];
  if (std::abs(t * 10.0 - std::round(t * 10.0)) < 1e-6)
    std::snprintf(buf, sizeof buf, "%.1f", t);
  else
    std::snprintf(buf, sizeof buf, "%g", t);
  return buf;
}

// The rule as the text output shows it: the file's name and line ("context.pl:108").
std::string shortRule(const std::string& rule) {
  if (rule.empty()) return "not decided for this frontier";
  if (rule == "default") return rule;
  return std::filesystem::path(rule).filename().string();
}

std::string paramText(const context::ReplayDifference& d) {
  return d.frontier_id ? d.param + "[" + std::to_string(*d.frontier_id) + "]" : d.param;
}

nlohmann::ordered_json toJson(const context::ReplayReport& report,
                              const std::optional<std::string>& error) {
  using J = nlohmann::ordered_json;
  J out;
  out["differences"] = J::array();
  for (const auto& d : report.differences) {
    J j;
    j["time"] = d.time_s;
    j["param"] = d.param;
    j["frontier"] = d.frontier_id ? J(*d.frontier_id) : J(nullptr);
    j["recorded"] = d.recorded;
    j["replayed"] = d.replayed;
    j["recorded_rule"] = d.recorded_rule.empty() ? J(nullptr) : J(d.recorded_rule);
    j["replayed_rule"] = d.replayed_rule.empty() ? J(nullptr) : J(d.replayed_rule);
    j["line"] = d.line;
    out["differences"].push_back(j);
  }
  out["cycles"] = report.cycles;
  out["compared"] = report.compared;
  out["failed_cycles"] = report.failed_cycles;
  if (error) out["error"] = *error;
  return out;
}

int runReplay(const ReplayArgs& args) {
  const std::filesystem::path log = context::resolveReplayLog(args.log);  // InputError: exit 2
  context::PrologRuntime runtime;
  context::ReasonerOptions options;
  options.trusted_rules = args.trusted;
  context::Reasoner reasoner(runtime, options);
  if (!std::filesystem::exists(args.rules)) {
    std::cerr << "ctxsar: " << args.rules << ": no such rule file\n";
    return kExitBadInput;
  }
  const context::LoadResult loaded = reasoner.load(args.rules);
  for (const auto& d : loaded.diagnostics) std::cerr << d.format() << "\n";
  if (!loaded.ok) {
    std::cerr << "ctxsar: " << args.rules
              << ": the rule file does not validate; nothing replayed\n";
    return kExitBadInput;
  }

  context::Replayer replayer(reasoner, context::cachingMapLoader());
  replayer.onCycleError([](double t, const std::string& message) {
    std::cerr << "ctxsar: t=" << timeText(t)
              << ": the replayed cycle failed, the previous decisions stay in force: " << message
              << "\n";
  });
  std::optional<std::string> error;
  int error_line = 0;
  try {
    replayer.replayFile(log);
  } catch (const InputError& e) {
    error = e.what();
    error_line = e.line();
  }
  const context::ReplayReport& report = replayer.report();

  if (args.json) {
    std::cout << toJson(report, error).dump(2) << "\n";
  } else {
    for (const auto& d : report.differences)
      std::cout << "t=" << timeText(d.time_s) << " " << paramText(d) << ": recorded " << d.recorded
                << " (" << shortRule(d.recorded_rule) << "), replayed " << d.replayed << " ("
                << shortRule(d.replayed_rule) << ")\n";
    std::cout << (error_line > 0 ? "incomplete: " : "") << "replayed " << report.cycles << " cycle"
              << (report.cycles == 1 ? "" : "s") << " of " << log.string() << " with " << args.rules
              << ": " << report.compared << " decisions compared, " << report.differences.size()
              << " differ";
    if (report.failed_cycles > 0)
      std::cout << ", " << report.failed_cycles << " replayed cycles failed";
    std::cout << "\n";
  }
  if (error) {
    std::cerr << "ctxsar: " << *error << "\n";
    if (error_line > 0)
      std::cerr << "ctxsar: replay stopped at line " << error_line << "; the " << report.cycles
                << " good line" << (report.cycles == 1 ? "" : "s")
                << " before it were replayed and are reported\n";
    return kExitBadInput;
  }
  return report.differences.empty() ? kExitOk : kExitCheckFailed;
}

}  // namespace

void registerReplayCommand(CLI::App& app, Runner& run) {
  auto args = std::make_shared<ReplayArgs>();
  auto* r = app.add_subcommand("replay",
                               "Decisions of other rules on a recorded mission (snapshots.jsonl)");
  r->footer(kReplayHelp);
  r->add_option("LOG", args->log, "a mission's snapshots.jsonl, or its output folder")->required();
  r->add_option("--rules", args->rules, "the rule file to replay")->required();
  r->add_flag(
      "--json", args->json,
      "print one JSON document {\"differences\": [{time, param, frontier, recorded, replayed, "
      "recorded_rule, replayed_rule, line}], \"cycles\": N, \"compared\": M, \"failed_cycles\": "
      "K}");
  r->add_flag(
      "--trusted", args->trusted,
      "lift the restrictions on what rules may call (halt, shell, files, sockets, blocking or "
      "state-changing calls): only for rule files trusted like the robot's own code");
  r->callback([&run, args] { run = [args] { return runReplay(*args); }; });
}

}  // namespace ctxsar::app
