#pragma once
/// @file
/// The embedded SWI-Prolog system: one per process, created in main or a test fixture.

#include <ctxsar/context/schema.hpp>

#include <filesystem>
#include <memory>
#include <cstdint>
#include <string>
#include <vector>

namespace ctxsar::context {

struct ContextSnapshot;

struct PrologRuntimeOptions {
  /// The folder holding lib/ (the rule language, schema.pl, tcd.pl). Empty: $CTXSAR_PROLOG_DIR,
  /// else the source tree's prolog/ when it exists, else the installed share/ctxsar/prolog.
  std::filesystem::path prolog_dir;
  /// Prolog's stack limit: runaway recursion in a rule becomes a catchable resource error.
  std::string stack_limit = "256m";
  /// argv[0] of the host program (SWI-Prolog uses it to find its home).
  std::string argv0 = "ctxsar";
};

/// Starts libswipl with the precautions of NOTES-deps.md (-q --no-signals --no-packs, the
/// GC thread re-enabled, LC_NUMERIC reset to "C", SIGPIPE ignored, debug_on_error off) and
/// loads the rule language. Every thread that queries Prolog gets one engine, attached on its
/// first query and kept until the thread ends (never one per query).
///
/// Only one PrologRuntime may exist per process (libswipl cannot be initialised twice):
/// constructing a second throws ctxsar::LogicError. Thread-safe after construction.
class PrologRuntime {
 public:
  explicit PrologRuntime(const PrologRuntimeOptions& options = {});
  ~PrologRuntime();
  PrologRuntime(const PrologRuntime&) = delete;
  PrologRuntime& operator=(const PrologRuntime&) = delete;

  /// The parameter schema and Tc/d table, read from prolog/lib once at start.
  std::shared_ptr<const Schema> schema() const;
  const std::filesystem::path& prologDir() const;

  /// Makes sure the calling thread has a Prolog engine (attaches one on first use).
  void ensureEngine() const;

  /// Loads a trusted Prolog file (a library, a plunit test file) into module user. Throws
  /// ctxsar::RuntimeError with Prolog's message when loading raises.
  void consultTrusted(const std::filesystem::path& file) const;

  /// Calls a goal written as text in module user, once; returns whether it succeeded.
  /// Throws ctxsar::RuntimeError with Prolog's message when it raises. For tools and tests.
  bool callText(const std::string& goal) const;

  /// Runs a goal written in the rule language (function notation included, e.g.
  /// "mobility(robotPos) == hardMobility" or "detectedVictim(V)") on a snapshot, bounded by
  /// inference_limit inferences. Returns up to max_solutions strings "X = value, ..." ("true"
  /// for a solution without variables); empty when the goal fails. Throws ctxsar::RuntimeError
  /// with Prolog's message when the goal raises (a type_error, an unknown predicate, the limit).
  std::vector<std::string> query(const ContextSnapshot* snapshot, const std::string& goal,
                                 std::size_t max_solutions = 100, std::uint64_t inference_limit = 1000000) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace ctxsar::context
