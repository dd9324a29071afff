// ctxsar rules lint | eval | test

#include "commands.hpp"

#include <ctxsar/context/context_source.hpp>
#include <ctxsar/context/reasoner.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

namespace ctxsar::app {
namespace {

using context::Decision;
using context::Decisions;

struct LintArgs {
  std::vector<std::string> files;
  bool trusted = false;
};
struct EvalArgs {
  std::string rules, snapshot;
  bool json = false, why = false, trusted = false;
};

context::ReasonerOptions reasonerOptions(bool trusted) {
  context::ReasonerOptions o;
  o.trusted_rules = trusted;
  return o;
}

constexpr const char* kTrustedHelp =
    "lift the restrictions on what rules may call (halt, shell, files, sockets, blocking or "
    "state-changing calls): only for rule files trusted like the robot's own code";
struct TestArgs {
  std::vector<std::string> files;
};

void printDiagnostics(const context::LoadResult& r) {
  for (const auto& d : r.diagnostics) std::cerr << d.format() << "\n";
}

int runLint(const LintArgs& args) {
  context::PrologRuntime runtime;
  context::Reasoner reasoner(runtime, reasonerOptions(args.trusted));
  int failed = 0;
  for (const auto& f : args.files) {
    if (!std::filesystem::exists(f)) {
      std::cerr << f << ": no such file\n";
      return kExitBadInput;
    }
    auto r = reasoner.lint(f);
    printDiagnostics(r);
    if (!r.ok) ++failed;
  }
  if (failed > 0) {
    std::cerr << failed << " of " << args.files.size() << " rule file(s) failed validation\n";
    return kExitCheckFailed;
  }
  return kExitOk;
}

nlohmann::ordered_json decisionJson(const Decisions& ds, const Decision& d, bool why) {
  const auto& v = ds.value(d);
  nlohmann::ordered_json j;
  j["value"] = v.symbol;
  j["numeric"] = v.numeric ? nlohmann::ordered_json(*v.numeric) : nlohmann::ordered_json(nullptr);
  if (!v.unit.empty()) j["unit"] = v.unit;
  j["rule"] = ds.ruleOf(d);
  j["module"] = ds.spec(d).module;
  if (why) j["bindings"] = d.line > 0 ? d.bindings : "";
  return j;
}

std::string numericText(const context::ParamValue& v) {
  if (!v.numeric) return "-";
  std::ostringstream s;
  s << *v.numeric;
  if (!v.unit.empty() && v.unit != "1") s << " " << v.unit;
  return s.str();
}

int runEval(const EvalArgs& args) {
  auto snapshot = context::loadSnapshotFile(args.snapshot, context::cachingMapLoader());
  context::PrologRuntime runtime;
  context::Reasoner reasoner(runtime, reasonerOptions(args.trusted));
  auto loaded = reasoner.load(args.rules);
  printDiagnostics(loaded);
  if (!loaded.ok) {
    std::cerr << args.rules << ": the rule file does not validate; nothing evaluated\n";
    return kExitBadInput;
  }
  Decisions ds;
  try {
    ds = reasoner.evaluate(snapshot, {args.why, true});
  } catch (const context::CycleError& e) {
    std::cerr << "ctxsar: the cycle failed: " << e.what() << "\n";
    return kExitBadInput;
  }
  const auto& schema = *ds.schema;
  if (args.json) {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();  // schema order
    for (const auto& d : ds.params) out[ds.spec(d).name] = decisionJson(ds, d, args.why);
    for (int p : schema.frontierParams()) {
      const auto& spec = schema.at(p);
      Decision dflt{p, spec.default_index, 0, {}};
      auto j = decisionJson(ds, dflt, args.why);
      j["frontiers"] = nlohmann::ordered_json::array();
      for (const auto& f : ds.frontiers)
        for (const auto& d : f.decisions)
          if (d.param == p) {
            auto fj = decisionJson(ds, d, args.why);
            fj["id"] = f.frontier_id;
            j["frontiers"].push_back(fj);
          }
      out[spec.name] = j;
    }
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << "rules " << args.rules << " on snapshot " << args.snapshot << " (t = " << ds.time_s << " s)\n\n";
  std::cout << std::left << std::setw(24) << "parameter" << std::setw(16) << "value" << std::setw(12) << "numeric"
            << "rule\n";
  auto row = [&](const std::string& name, const Decision& d) {
    std::cout << std::left << std::setw(24) << name << std::setw(16) << ds.value(d).symbol << std::setw(12)
              << numericText(ds.value(d)) << ds.ruleOf(d);
    if (args.why && d.line > 0 && !d.bindings.empty() && d.bindings != "[]") std::cout << "  " << d.bindings;
    std::cout << "\n";
  };
  for (const auto& d : ds.params) row(ds.spec(d).name, d);
  for (const auto& f : ds.frontiers)
    for (const auto& d : f.decisions) row(ds.spec(d).name + "[" + std::to_string(f.frontier_id) + "]", d);
  return kExitOk;
}

int runTest(const TestArgs& args) {
  context::PrologRuntime runtime;
  runtime.consultTrusted(runtime.prologDir() / "lib" / "ctxsar_test.pl");
  int failed = 0;
  for (const auto& f : args.files) {
    if (!std::filesystem::exists(f)) {
      std::cerr << f << ": no such file\n";
      return kExitBadInput;
    }
    std::string path = std::filesystem::absolute(f).string();
    std::string quoted;
    for (char c : path) {
      if (c == '\'' || c == '\\') quoted += '\\';
      quoted += c;
    }
    bool passed = runtime.callText("ctxsar_test:run_test_file('" + quoted + "', true)");
    std::cout << (passed ? "PASS " : "FAIL ") << f << std::endl;
    if (!passed) ++failed;
  }
  std::cout << (args.files.size() - failed) << " passed, " << failed << " failed" << std::endl;
  return failed ? kExitCheckFailed : kExitOk;
}

}  // namespace

void registerRulesCommands(CLI::App& app, Runner& run) {
  auto* rules = app.add_subcommand("rules", "Lint, evaluate and test rule files");
  rules->require_subcommand(1);

  auto lint = std::make_shared<LintArgs>();
  auto* l = rules->add_subcommand("lint", "Validate rule files: exit 1 with file:line messages on any error");
  l->add_option("FILE", lint->files, "rule files (.pl)")->required();
  l->add_flag("--trusted", lint->trusted, kTrustedHelp);
  l->callback([&run, lint] { run = [lint] { return runLint(*lint); }; });

  auto eval = std::make_shared<EvalArgs>();
  auto* e = rules->add_subcommand("eval", "Evaluate a rule file on a context snapshot");
  e->add_option("--rules", eval->rules, "the rule file")->required();
  e->add_option("--snapshot", eval->snapshot, "a snapshot JSON file (DESIGN §3.3)")->required();
  e->add_flag("--json", eval->json, "print one JSON object keyed by parameter name");
  e->add_flag("--why", eval->why, "show the bindings of each deciding rule's condition");
  e->add_flag("--trusted", eval->trusted, kTrustedHelp);
  e->callback([&run, eval] { run = [eval] { return runEval(*eval); }; });

  auto test = std::make_shared<TestArgs>();
  auto* t = rules->add_subcommand("test", "Run plunit tests of rules (.plt) with the project's functions available");
  t->add_option("FILE", test->files, "plunit test files (.plt)")->required();
  t->callback([&run, test] { run = [test] { return runTest(*test); }; });
}

}  // namespace ctxsar::app
