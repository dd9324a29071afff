#pragma once
/// @file
/// R, the contextual reasoner: compiles rule files and evaluates them on context snapshots.

#include <ctxsar/context/decisions.hpp>
#include <ctxsar/context/prolog_runtime.hpp>
#include <ctxsar/context/snapshot.hpp>
#include <ctxsar/core/error.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ctxsar::context {

/// A message about a rule file, "file:line: message" (warnings say "warning:").
struct Diagnostic {
  enum class Severity { Error, Warning };
  Severity severity = Severity::Error;
  std::string file;
  int line = 0;
  std::string message;
  std::string format() const;
};

struct LoadResult {
  bool ok = false;  ///< no errors: the rules are (or could be) in force
  std::vector<Diagnostic> diagnostics;
  int errors() const;
};

/// Why a cycle produced no decisions.
class CycleError : public RuntimeError {
 public:
  enum class Kind { RuleException, InferenceLimit, TimeLimit, NoRules };
  CycleError(Kind kind, std::string where, const std::string& message)
      : RuntimeError(where.empty() ? message : where + ": " + message), kind_(kind), where_(std::move(where)) {}
  Kind kind() const { return kind_; }
  /// "file:line" of the rule that raised or ran away, when it could be located.
  const std::string& where() const { return where_; }

 private:
  Kind kind_;
  std::string where_;
};

struct ReasonerOptions {
  /// Deterministic bound of one cycle (all parameters and frontiers), in Prolog inferences.
  /// The shipped context.pl needs a few hundred per cycle; 200000 leaves three orders of
  /// magnitude for user rules while a runaway rule is stopped within milliseconds.
  std::uint64_t inference_limit = 200000;
  /// Wall-clock backstop of one cycle, seconds (a watchdog thread interrupts the query).
  double time_limit_s = 1.0;
  /// Rules run restricted by default: a rule that could halt the process, run commands, write
  /// files, open sockets, block or keep state between cycles is refused at load. true lifts
  /// that for rule files trusted like the robot's own code (`--trusted` on the command line).
  /// Loading still never executes a file, and directives stay limited to the allow-list.
  bool trusted_rules = false;
};

struct EvalOptions {
  bool why = false;        ///< record each condition's bindings
  bool frontiers = true;   ///< ask the per-frontier parameters for each frontier of the snapshot
  bool params = true;      ///< decide the per-cycle parameters (false: only the frontiers, as the
                           ///< explorer asks them)
};

/// The outcome of one context cycle run with cycle().
struct CycleResult {
  bool ok = false;
  Decisions decisions;  ///< this cycle's decisions, or (when !ok) the previous cycle's, in force
  std::string error;    ///< when !ok: what went wrong, with the rule's file:line when known
};

/// Holds the rules in force and evaluates them. Thread-safe: evaluate() may run on several
/// threads at once while another thread calls load(); each query sees one complete rule set.
class Reasoner {
 public:
  /// The runtime must outlive the reasoner.
  Reasoner(const PrologRuntime& runtime, ReasonerOptions options = {});
  ~Reasoner();
  Reasoner(const Reasoner&) = delete;
  Reasoner& operator=(const Reasoner&) = delete;

  /// Reads, compiles and validates a rule file into a fresh module. When it is clean the new
  /// rules replace those in force; otherwise nothing changes and the diagnostics say why.
  LoadResult load(const std::filesystem::path& rules_file);

  /// Validates a rule file without changing the rules in force.
  LoadResult lint(const std::filesystem::path& rules_file) const;

  /// Evaluates every parameter on a snapshot. Throws CycleError when a rule raises, the cycle
  /// exceeds its inference limit or its time limit, or no rules were loaded.
  Decisions evaluate(const ContextSnapshot& snapshot, const EvalOptions& options = {}) const;

  /// One context cycle: evaluate(); on failure the previous cycle's decisions stay in force,
  /// the error is returned and passed to the error handler. Serialised: call from one loop.
  CycleResult cycle(const ContextSnapshot& snapshot, const EvalOptions& options = {});

  /// The decisions in force (the last good cycle's, or the defaults before the first).
  Decisions current() const;

  /// Called with each failed cycle's message (e.g. to log it). Set before cycling.
  void onCycleError(std::function<void(const std::string&)> handler);

  std::shared_ptr<const Schema> schema() const;
  /// The rule file in force, or empty before the first successful load.
  std::filesystem::path rulesFile() const;
  /// Increments on every successful load.
  std::uint64_t generation() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace ctxsar::context
