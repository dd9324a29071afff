#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/scenario/grid_world.hpp>
#include <ctxsar/scenario/scenario_runner.hpp>
#include <map>
#include <set>
#include <sstream>

namespace ctxsar::scenario {

namespace fs = std::filesystem;

namespace {

/// One context cycle as the expectations see it.
struct Cycle {
  double t_s = 0.0;
  context::Decisions decisions;
  mission::CycleMetrics metrics;
};

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

double metricOf(const mission::CycleMetrics& m, const std::string& name) {
  if (name == "explored_m2") return m.explored_m2;
  if (name == "victims_photographed") return static_cast<double>(m.victims_photographed);
  if (name == "victims_detected") return static_cast<double>(m.victims_detected);
  if (name == "battery") return m.battery;
  if (name == "stalled") return m.stalled ? 1.0 : 0.0;
  if (name == "stalls") return static_cast<double>(m.stalls);
  if (name == "distance_m") return m.distance_m;
  if (name == "alive") return m.alive ? 1.0 : 0.0;
  if (name == "in_comm") return m.in_comm ? 1.0 : 0.0;
  throw LogicError("metricOf: unknown metric " + name);
}

bool compare(double a, const std::string& op, double b) {
  if (op == "==") return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(b));
  if (op == "!=") return !compare(a, "==", b);
  if (op == "<") return a < b;
  if (op == "<=") return a <= b;
  if (op == ">") return a > b;
  if (op == ">=") return a >= b;
  throw LogicError("compare: unknown operator " + op);
}

/// "default" matches "default"; "context.pl:31" matches ".../context.pl:31"; "31" matches any
/// rule file's line 31.
bool ruleMatches(const std::string& actual, const std::string& expected) {
  if (actual == expected) return true;
  if (!expected.empty() && std::all_of(expected.begin(), expected.end(), ::isdigit))
    return actual.size() > expected.size() &&
           actual.compare(actual.size() - expected.size() - 1, std::string::npos, ":" + expected) ==
               0;
  const std::string tail = "/" + expected;
  return actual.size() > tail.size() &&
         actual.compare(actual.size() - tail.size(), std::string::npos, tail) == 0;
}

/// Whether the cycle satisfies the expectation; `got` says what the cycle had.
bool holds(const Cycle& c, const Expectation& x, std::string& got) {
  if (x.kind == Expectation::Kind::kMetric) {
    const double v = metricOf(c.metrics, x.metric);
    got = x.metric + " = " + num(v);
    return compare(v, x.op, x.value);
  }
  const context::Decision* d = c.decisions.find(x.param);
  if (!d) {
    got = x.param + " undecided";
    return false;
  }
  const std::string& symbol = c.decisions.value(*d).symbol;
  const std::string rule = c.decisions.ruleOf(*d);
  got = x.param + " = " + symbol + " (rule " + rule + ")";
  return symbol == x.equals && (!x.rule || ruleMatches(rule, *x.rule));
}

ExpectationResult check(const Scenario& s, const Expectation& x, const std::vector<Cycle>& cycles,
                        const mission::MissionSummary& sum) {
  ExpectationResult r{x, false, {}};
  const std::string where = s.file.string() + ":" + std::to_string(x.line) + ": ";
  const std::string expected = "expected " + x.describe();
  const auto first = std::find_if(cycles.begin(), cycles.end(),
                                  [&](const Cycle& c) { return c.t_s + 1e-9 >= x.at_s; });
  if (first == cycles.end()) {
    r.message = where + expected + ", got no context cycle at or after " + num(x.at_s) +
                " s (the mission ended at " + num(sum.end_time_s) + " s: " + sum.fate + ")";
    return r;
  }
  const double end = x.at_s + x.within_s + x.for_s;
  std::vector<const Cycle*> window;
  for (auto it = first; it != cycles.end() && (it == first || it->t_s <= end + 1e-9); ++it)
    window.push_back(&*it);
  std::string got;
  if (x.within_s > 0.0) {
    std::vector<std::string> seen;
    for (const Cycle* c : window) {
      if (holds(*c, x, got)) {
        r.passed = true;
        r.message = where + x.describe() + ": held at " + num(c->t_s) + " s";
        return r;
      }
      if (std::find(seen.begin(), seen.end(), got) == seen.end()) seen.push_back(got);
    }
    std::string all;
    for (const auto& g : seen) all += (all.empty() ? "" : "; ") + g;
    r.message = where + expected + ", got at no cycle from " + num(window.front()->t_s) + " to " +
                num(window.back()->t_s) + " s; seen: " + all;
    return r;
  }
  if (x.for_s > 0.0) {
    for (const Cycle* c : window)
      if (!holds(*c, x, got)) {
        r.message = where + expected + ", got " + got + " at " + num(c->t_s) + " s";
        return r;
      }
    if (window.back()->t_s + 1e-9 < end && sum.end_time_s + 1e-9 < end) {
      r.message = where + expected + ", got the mission's end at " + num(sum.end_time_s) + " s (" +
                  sum.fate + ") before the window closed";
      return r;
    }
    r.passed = true;
    r.message = where + x.describe() + ": held at " + std::to_string(window.size()) + " cycles";
    return r;
  }
  r.passed = holds(*first, x, got);
  r.message =
      where + (r.passed ? x.describe() + ": " + got
                        : expected + ", got " + got + " (cycle at " + num(first->t_s) + " s)");
  return r;
}

std::string xmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&apos;";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t')
          o += ' ';
        else
          o += c;
    }
  }
  return o;
}

/// A folder removed when it goes out of scope (the grid world of a run without --out).
struct TempDir {
  fs::path path;
  ~TempDir() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

}  // namespace

bool ScenarioResult::passed() const { return failures() == 0; }

std::size_t ScenarioResult::failures() const {
  return static_cast<std::size_t>(
      std::count_if(results.begin(), results.end(), [](const auto& r) { return !r.passed; }));
}

ScenarioResult runScenario(const context::PrologRuntime& runtime, const Scenario& s,
                           const RunnerOptions& options) {
  s.checkParams(*runtime.schema());
  mission::MissionOptions mo;
  mo.rules_file = s.rules.empty() ? options.default_rules : s.rules;
  mo.duration_s = s.duration_s;
  mo.seed = s.seed;
  mo.out_dir = options.out_dir;
  mo.events = s.events;
  TempDir temp;
  if (s.grid) {
    static std::atomic<int> counter{0};
    fs::path dir;
    if (options.out_dir.empty()) {
      temp.path = fs::temp_directory_path() / ("ctxsar-scenario-" + std::to_string(::getpid()) +
                                               "-" + std::to_string(counter++));
      dir = temp.path;
    } else {
      dir = options.out_dir / "world";
    }
    writeGridWorld(*s.grid, *s.start, dir);
    mo.world_dir = dir;
  } else {
    mo.world_dir = *s.world_dir;
    mo.start = s.start;
  }
  std::vector<Cycle> cycles;
  std::unique_ptr<mission::Mission> m;
  try {
    m = std::make_unique<mission::Mission>(runtime, mo);
  } catch (const InputError& e) {
    throw InputError(s.file.string(), 0,
                     std::string("the scenario's mission does not start: ") + e.what());
  }
  m->onCycle([&cycles](const mission::CycleRecord& rec) {
    cycles.push_back({rec.snapshot->time_s, rec.decisions, rec.metrics});
  });
  ScenarioResult out;
  out.file = s.file;
  out.name = s.name;
  out.summary = m->run();
  for (const auto& x : s.expectations) out.results.push_back(check(s, x, cycles, out.summary));
  return out;
}

std::string junitXml(const std::vector<ScenarioResult>& results,
                     const std::vector<std::pair<std::string, std::string>>& errors) {
  std::size_t tests = 0, failures = 0;
  for (const auto& r : results) {
    tests += r.results.size();
    failures += r.failures();
  }
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"ctxsar scenario\" tests=\"" << tests + errors.size() << "\" failures=\""
    << failures << "\" errors=\"" << errors.size() << "\">\n";
  for (const auto& r : results) {
    x << "  <testsuite name=\"" << xmlEscape(r.file.string()) << "\" tests=\"" << r.results.size()
      << "\" failures=\"" << r.failures() << "\" errors=\"0\" time=\"" << r.summary.wall_s
      << "\">\n";
    for (const auto& e : r.results) {
      x << "    <testcase classname=\"" << xmlEscape(r.name) << "\" name=\""
        << xmlEscape("line " + std::to_string(e.expectation.line) + ": " + e.expectation.describe())
        << "\" file=\"" << xmlEscape(r.file.string()) << "\" line=\"" << e.expectation.line << "\"";
      if (e.passed) {
        x << "/>\n";
      } else {
        x << ">\n      <failure message=\"" << xmlEscape(e.message) << "\">" << xmlEscape(e.message)
          << "</failure>\n    </testcase>\n";
      }
    }
    x << "  </testsuite>\n";
  }
  for (const auto& [file, message] : errors) {
    x << "  <testsuite name=\"" << xmlEscape(file)
      << "\" tests=\"1\" failures=\"0\" errors=\"1\">\n    <testcase classname=\"scenario\" "
         "name=\"load\" file=\""
      << xmlEscape(file) << "\">\n      <error message=\"" << xmlEscape(message) << "\">"
      << xmlEscape(message) << "</error>\n    </testcase>\n  </testsuite>\n";
  }
  x << "</testsuites>\n";
  return x.str();
}

}  // namespace ctxsar::scenario
