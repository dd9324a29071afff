// ctxsar scenario: scripted simulation tests (docs/scenarios.md).

#include <ctxsar/context/prolog_runtime.hpp>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/ompl_planner.hpp>
#include <ctxsar/scenario/scenario.hpp>
#include <ctxsar/scenario/scenario_runner.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"

namespace ctxsar::app {
namespace {

namespace fs = std::filesystem;

struct ScenarioArgs {
  std::vector<std::string> files;
  std::string junit;
  std::string out;
};

int runScenarios(const ScenarioArgs& a) {
  // Parse every file first: a bad scenario is reported before any mission runs.
  std::vector<std::optional<scenario::Scenario>> parsed;
  std::vector<std::pair<std::string, std::string>> errors;
  for (const auto& f : a.files) {
    try {
      parsed.push_back(scenario::Scenario::load(f));
    } catch (const InputError& e) {
      std::cerr << "ctxsar: " << e.what() << "\n";
      errors.emplace_back(f, e.what());
      parsed.emplace_back();
    }
  }
  std::vector<scenario::ScenarioResult> results;
  std::unique_ptr<context::PrologRuntime> runtime;
  for (std::size_t i = 0; i < parsed.size(); ++i) {
    if (!parsed[i]) continue;
    const scenario::Scenario& s = *parsed[i];
    if (!runtime) {
      robot::seedOmplProcessOnce(static_cast<std::uint32_t>(s.seed));
      runtime = std::make_unique<context::PrologRuntime>();
    }
    scenario::RunnerOptions ro;
    ro.default_rules = shippedPath("prolog/rules/context.pl");
    if (!a.out.empty()) ro.out_dir = fs::path(a.out) / s.file.stem();
    try {
      results.push_back(scenario::runScenario(*runtime, s, ro));
    } catch (const InputError& e) {
      std::cerr << "ctxsar: " << e.what() << "\n";
      errors.emplace_back(a.files[i], e.what());
      continue;
    }
    const auto& r = results.back();
    for (const auto& e : r.results)
      if (!e.passed) std::cout << "FAIL " << e.message << "\n";
    char line[512];
    std::snprintf(line, sizeof line,
                  "%s %s: %zu/%zu expectations hold (%.0f s simulated, %s, %.1f s wall)\n",
                  r.passed() ? "PASS" : "FAIL", a.files[i].c_str(), r.results.size() - r.failures(),
                  r.results.size(), r.summary.end_time_s, r.summary.fate.c_str(), r.summary.wall_s);
    std::cout << line << std::flush;
  }
  if (!a.junit.empty()) {
    std::ofstream j(a.junit, std::ios::trunc);
    j << scenario::junitXml(results, errors);
    if (!j) throw InputError(a.junit, 0, "cannot write the JUnit file");
  }
  if (!errors.empty()) return kExitBadInput;
  for (const auto& r : results)
    if (!r.passed()) return kExitCheckFailed;
  return kExitOk;
}

}  // namespace

void registerScenarioCommand(CLI::App& app, Runner& run) {
  auto args = std::make_shared<ScenarioArgs>();
  auto* c = app.add_subcommand(
      "scenario",
      "Run scripted simulation scenarios (YAML, docs/scenarios.md). Exit 0 when every "
      "expectation holds, 1 when one fails, 2 on a bad scenario");
  c->add_option("files", args->files, "scenario files")->required();
  c->add_option("--junit", args->junit, "write JUnit XML here (one testsuite per file)");
  c->add_option("--out", args->out,
                "keep each mission's outputs (and a grid's world) in DIR/<scenario name>");
  c->callback([&run, args] { run = [args] { return runScenarios(*args); }; });
}

}  // namespace ctxsar::app
