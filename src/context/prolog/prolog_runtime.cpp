// The embedded SWI-Prolog system: start-up with the precautions of NOTES-deps.md, one engine
// per querying thread, and reading the schema and Tc/d table.

#include "bridge.hpp"

#include <ctxsar/context/prolog_runtime.hpp>
#include <ctxsar/context/snapshot.hpp>
#include <ctxsar/core/error.hpp>

#include <algorithm>
#include <atomic>
#include <clocale>
#include <csignal>
#include <cstdlib>
#include <vector>

#ifndef CTXSAR_SOURCE_PROLOG_DIR
#define CTXSAR_SOURCE_PROLOG_DIR ""
#endif
#ifndef CTXSAR_INSTALL_PROLOG_DIR
#define CTXSAR_INSTALL_PROLOG_DIR ""
#endif

namespace ctxsar::context {
namespace {

std::atomic<bool> g_runtime_exists{false};
std::atomic<bool> g_runtime_alive{false};

// Destroys the engine a thread attached, when the thread ends (never on the initial thread:
// attach + destroy there segfaults in 9.0.4).
struct EngineGuard {
  bool attached = false;
  ~EngineGuard() {
    if (attached && g_runtime_alive.load()) PL_thread_destroy_engine();
  }
};
thread_local EngineGuard tl_engine;

std::filesystem::path findPrologDir(const std::filesystem::path& given) {
  auto usable = [](const std::filesystem::path& p) {
    return !p.empty() && std::filesystem::exists(p / "lib" / "ctxsar_rules.pl");
  };
  if (!given.empty()) {
    if (!usable(given)) throw InputError(given.string(), 0, "not a ctxsar prolog folder (no lib/ctxsar_rules.pl)");
    return given;
  }
  if (const char* env = std::getenv("CTXSAR_PROLOG_DIR"); env && *env) {
    if (!usable(env)) throw InputError(env, 0, "CTXSAR_PROLOG_DIR: not a ctxsar prolog folder (no lib/ctxsar_rules.pl)");
    return env;
  }
  for (const char* dir : {CTXSAR_SOURCE_PROLOG_DIR, CTXSAR_INSTALL_PROLOG_DIR})
    if (usable(dir)) return dir;
  throw RuntimeError("cannot find ctxsar's prolog folder: set CTXSAR_PROLOG_DIR to the folder holding lib/ctxsar_rules.pl");
}

}  // namespace

namespace prolog {

std::string exceptionMessage(term_t exception) {
  static predicate_t pred = PL_predicate("exception_message", 2, "ctxsar_rules");
  fid_t fid = PL_open_foreign_frame();
  term_t args = PL_new_term_refs(2);
  std::string out;
  if (PL_put_term(args, exception)) {
    qid_t q = PL_open_query(nullptr, PL_Q_NODEBUG | PL_Q_CATCH_EXCEPTION, pred, args);
    if (PL_next_solution(q)) out = textOf(args + 1);
    PL_cut_query(q);
  }
  PL_discard_foreign_frame(fid);
  if (out.empty()) out = textOf(exception, CVT_WRITEQ);
  return out;
}

bool callOnce(term_t goal, std::string* error) {
  static predicate_t call1 = PL_predicate("call", 1, "user");
  qid_t q = PL_open_query(nullptr, PL_Q_NODEBUG | PL_Q_CATCH_EXCEPTION, call1, goal);
  int rc = PL_next_solution(q);
  if (!rc) {
    if (term_t ex = PL_exception(q); ex && error) *error = exceptionMessage(ex);
  }
  PL_cut_query(q);
  return rc;
}

}  // namespace prolog

struct PrologRuntime::Impl {
  std::filesystem::path prolog_dir;
  std::shared_ptr<const Schema> schema;

  bool callText(const std::string& text, std::string* error) const {
    fid_t fid = PL_open_foreign_frame();
    term_t goal = PL_new_term_ref();
    bool ok = false;
    if (!PL_chars_to_term(text.c_str(), goal)) {
      if (error) *error = "cannot parse goal: " + text;
    } else {
      ok = prolog::callOnce(goal, error);
    }
    PL_discard_foreign_frame(fid);
    return ok;
  }

  void mustCall(const std::string& text) const {
    std::string error;
    if (!callText(text, &error))
      throw RuntimeError("prolog start-up: " + text + (error.empty() ? " failed" : ": " + error));
  }

  static std::string quoted(const std::filesystem::path& p) {
    std::string out = "'";
    for (char c : p.string()) {
      if (c == '\'' || c == '\\') out += '\\';
      out += c;
    }
    return out + "'";
  }

  std::shared_ptr<const Schema> readSchema() const {
    fid_t fid = PL_open_foreign_frame();
    std::vector<ParamSpec> params;
    // parameter(Name, Module, Domain, Default, Scope)
    predicate_t pred = PL_predicate("parameter", 5, "ctxsar_schema");
    predicate_t tcd = PL_predicate("tcd", 3, "ctxsar_tcd");
    term_t a = PL_new_term_refs(5);
    qid_t q = PL_open_query(nullptr, PL_Q_NODEBUG | PL_Q_CATCH_EXCEPTION, pred, a);
    while (PL_next_solution(q)) {
      ParamSpec p;
      p.name = prolog::textOf(a);
      p.module = prolog::textOf(a + 1);
      term_t list = PL_copy_term_ref(a + 2), head = PL_new_term_ref();
      while (PL_get_list(list, head, list)) p.domain.push_back({prolog::textOf(head), std::nullopt, {}});
      p.default_index = p.indexOf(prolog::textOf(a + 3));
      p.scope = prolog::textOf(a + 4) == "frontier" ? ParamScope::Frontier : ParamScope::Cycle;
      params.push_back(std::move(p));
    }
    PL_cut_query(q);
    for (auto& p : params) {
      for (auto& v : p.domain) {
        term_t t = PL_new_term_refs(3);
        PL_put_atom_chars(t, v.symbol.c_str());
        qid_t q2 = PL_open_query(nullptr, PL_Q_NODEBUG | PL_Q_CATCH_EXCEPTION, tcd, t);
        if (PL_next_solution(q2)) {
          double d;
          if (PL_get_float(t + 1, &d)) v.numeric = d;
          v.unit = prolog::textOf(t + 2);
        }
        PL_cut_query(q2);
      }
    }
    PL_discard_foreign_frame(fid);
    if (params.empty()) throw RuntimeError("prolog start-up: the schema (lib/schema.pl) declares no parameter");
    return std::make_shared<const Schema>(std::move(params));
  }
};

PrologRuntime::PrologRuntime(const PrologRuntimeOptions& options) : impl_(std::make_unique<Impl>()) {
  if (g_runtime_exists.exchange(true)) throw LogicError("only one PrologRuntime may exist per process");
  try {
    impl_->prolog_dir = std::filesystem::absolute(findPrologDir(options.prolog_dir));
  } catch (...) {
    g_runtime_exists = false;
    throw;
  }
  // A vanished TCP client must not kill the process (NOTES-deps).
  std::signal(SIGPIPE, SIG_IGN);
  std::string stack = "--stack-limit=" + options.stack_limit;
  std::vector<std::string> args = {options.argv0, "-q", "--no-signals", "--no-packs", stack};
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  prolog::registerForeignPredicates();
  if (!PL_initialise(static_cast<int>(args.size()), argv.data())) {
    g_runtime_exists = false;
    throw RuntimeError("cannot initialise SWI-Prolog");
  }
  // PL_initialise calls setlocale(LC_NUMERIC, ""): number parsing elsewhere needs "C".
  std::setlocale(LC_NUMERIC, "C");
  g_runtime_alive = true;
  impl_->mustCall("set_prolog_flag(debug_on_error, false)");
  impl_->mustCall("set_prolog_flag(report_error, false)");
  // --no-signals also disables the GC thread in 9.0.x.
  impl_->mustCall("set_prolog_gc_thread(true)");
  impl_->mustCall("use_module(" + Impl::quoted(impl_->prolog_dir / "lib" / "ctxsar_rules") + ")");
  impl_->schema = impl_->readSchema();
}

PrologRuntime::~PrologRuntime() {
  // libswipl cannot be re-initialised; engines of threads still alive are left to the process
  // exit. The flag makes EngineGuards of threads ending later skip the destroy.
  g_runtime_alive = false;
}

std::shared_ptr<const Schema> PrologRuntime::schema() const { return impl_->schema; }
const std::filesystem::path& PrologRuntime::prologDir() const { return impl_->prolog_dir; }

void PrologRuntime::ensureEngine() const {
  if (PL_thread_self() != -1) return;
  if (PL_thread_attach_engine(nullptr) < 0) throw RuntimeError("cannot attach a Prolog engine to this thread");
  tl_engine.attached = true;
}

void PrologRuntime::consultTrusted(const std::filesystem::path& file) const {
  ensureEngine();
  std::string error;
  if (!impl_->callText("load_files(" + Impl::quoted(file) + ", [])", &error))
    throw RuntimeError(file.string() + ": " + (error.empty() ? "loading failed" : error));
}

bool PrologRuntime::callText(const std::string& goal) const {
  ensureEngine();
  std::string error;
  bool ok = impl_->callText(goal, &error);
  if (!ok && !error.empty()) throw RuntimeError(error);
  return ok;
}

}  // namespace ctxsar::context

namespace ctxsar::context {

std::vector<std::string> PrologRuntime::query(const ContextSnapshot* snapshot, const std::string& goal,
                                              std::size_t max_solutions, std::uint64_t inference_limit) const {
  ensureEngine();
  static predicate_t ask = PL_predicate("ask", 4, "ctxsar_rules");
  prolog::SnapshotScope scope(snapshot);
  std::vector<std::string> out;
  std::string error;
  fid_t fid = PL_open_foreign_frame();
  term_t a = PL_new_term_refs(4);
  if (!PL_unify_chars(a, PL_STRING | REP_UTF8, goal.size(), goal.c_str()) ||
      !PL_put_int64(a + 1, static_cast<std::int64_t>(std::max<std::size_t>(1, max_solutions))) ||
      !PL_put_uint64(a + 2, inference_limit)) {
    PL_discard_foreign_frame(fid);
    throw RuntimeError("out of Prolog stack while building the query");
  }
  qid_t q = PL_open_query(nullptr, PL_Q_NODEBUG | PL_Q_CATCH_EXCEPTION, ask, a);
  if (PL_next_solution(q)) {
    term_t list = PL_copy_term_ref(a + 3), head = PL_new_term_ref();
    while (PL_get_list(list, head, list)) out.push_back(prolog::textOf(head));
  } else if (term_t ex = PL_exception(q)) {
    error = prolog::exceptionMessage(ex);
    if (error.empty()) error = "the query raised an exception";
  }
  PL_cut_query(q);
  PL_discard_foreign_frame(fid);
  if (!error.empty()) throw RuntimeError(error);
  return out;
}

}  // namespace ctxsar::context
