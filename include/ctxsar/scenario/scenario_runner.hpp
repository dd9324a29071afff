#pragma once
/// @file
/// Runs a Scenario as one mission (ctxsar::mission::Mission) and checks its expectations on the
/// recorded context cycles (docs/scenarios.md).

#include <ctxsar/context/prolog_runtime.hpp>
#include <ctxsar/mission/mission.hpp>
#include <ctxsar/scenario/scenario.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace ctxsar::scenario {

/// The outcome of one expectation.
struct ExpectationResult {
  Expectation expectation;
  bool passed = false;
  /// "file:line: <expectation>: expected ..., got ..." on failure; what was seen on success.
  std::string message;
};

/// The outcome of one scenario.
struct ScenarioResult {
  std::filesystem::path file;
  std::string name;
  std::vector<ExpectationResult> results;
  mission::MissionSummary summary;
  bool passed() const;
  std::size_t failures() const;
};

struct RunnerOptions {
  std::filesystem::path default_rules;  ///< used when the scenario names no rules
  /// Empty: nothing is kept (a grid world goes to a temporary folder, removed after). Else the
  /// mission's outputs go to out_dir (and a grid world to out_dir/world).
  std::filesystem::path out_dir;
};

/// Runs the scenario's mission and checks every expectation. Throws ctxsar::InputError for a
/// bad scenario found only now (an unknown parameter or value, a rule file that does not load,
/// a start off a world's floor), naming the scenario's file and line where known.
ScenarioResult runScenario(const context::PrologRuntime& runtime, const Scenario& scenario,
                           const RunnerOptions& options);

/// JUnit XML for CI: one <testsuite> per scenario file, one <testcase> per expectation (a
/// failure's message says expected vs got); a scenario that could not run is a testsuite with
/// one <testcase> holding an <error>. `errors` pairs a file with its message.
std::string junitXml(const std::vector<ScenarioResult>& results,
                     const std::vector<std::pair<std::string, std::string>>& errors);

}  // namespace ctxsar::scenario
