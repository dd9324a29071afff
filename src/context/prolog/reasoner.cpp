// R: loading rule files into fresh modules and evaluating them, bounded, on snapshots.

#include "bridge.hpp"

#include <ctxsar/context/reasoner.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <algorithm>
#include <mutex>
#include <thread>

namespace ctxsar::context {

std::string Diagnostic::format() const {
  std::string out = file;
  if (line > 0) {  // piece by piece, as InputError's (GCC 12 -O3's false -Wrestrict)
    out += ':';
    out += std::to_string(line);
  }
  out += ": ";
  if (severity == Severity::Warning) out += "warning: ";
  return out + message;
}

int LoadResult::errors() const {
  int n = 0;
  for (const auto& d : diagnostics) n += d.severity == Diagnostic::Severity::Error;
  return n;
}

namespace {

using Clock = std::chrono::steady_clock;

// A compiled rule file: the Prolog module it lives in.
struct RuleModule {
  atom_t module = 0;
  std::string file;
  std::uint64_t generation = 0;
};

// The wall-clock backstop. A cycle registers (its Prolog thread, a token, a deadline); the
// watchdog polls a few times per limit (never woken by a cycle, so a cycle costs two short
// lock-protected vector operations) and a cycle still running at its deadline gets
// thread_signal(Thread, abort_cycle(Token, Limit)), which throws only if that same cycle is
// still running (the token), so a late signal is harmless.
class Watchdog {
 public:
  Watchdog(const PrologRuntime& runtime, double limit_s)
      : runtime_(runtime),
        limit_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit_s))),
        poll_(std::min<Clock::duration>(limit_ / 4, std::chrono::milliseconds(50))),
        limit_s_(limit_s) {
    running_.reserve(16);
    thread_ = std::thread([this] { run(); });
  }
  ~Watchdog() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

  std::int64_t start(int prolog_thread) {
    std::int64_t token = next_token_.fetch_add(1, std::memory_order_relaxed) + 1;
    std::lock_guard lock(mutex_);
    running_.push_back({token, prolog_thread, Clock::now() + limit_});
    return token;
  }
  void finish(std::int64_t token) {
    std::lock_guard lock(mutex_);
    for (auto& e : running_)
      if (e.token == token) {
        e = running_.back();
        running_.pop_back();
        return;
      }
  }

 private:
  struct Entry {
    std::int64_t token;
    int prolog_thread;
    Clock::time_point deadline;
  };

  void run() {
    runtime_.ensureEngine();
    std::vector<Entry> overdue;
    std::unique_lock lock(mutex_);
    while (!stop_) {
      cv_.wait_for(lock, poll_);
      auto now = Clock::now();
      overdue.clear();
      for (std::size_t i = 0; i < running_.size();) {
        if (running_[i].deadline <= now) {
          overdue.push_back(running_[i]);
          running_[i] = running_.back();
          running_.pop_back();
        } else {
          ++i;
        }
      }
      if (overdue.empty()) continue;
      lock.unlock();
      for (const auto& e : overdue) signal(e.prolog_thread, e.token);
      lock.lock();
    }
  }

  void signal(int prolog_thread, std::int64_t token) {
    fid_t fid = PL_open_foreign_frame();
    term_t goal = PL_new_term_ref();
    std::string text = "thread_signal(" + std::to_string(prolog_thread) + ", ctxsar_rules:abort_cycle(" +
                       std::to_string(token) + ", " + std::to_string(limit_s_) + "))";
    if (PL_chars_to_term(text.c_str(), goal)) prolog::callOnce(goal, nullptr);
    PL_discard_foreign_frame(fid);
  }

  const PrologRuntime& runtime_;
  Clock::duration limit_, poll_;
  double limit_s_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Entry> running_;
  std::atomic<std::int64_t> next_token_{0};
  bool stop_ = false;
};

}  // namespace

struct Reasoner::Impl {
  const PrologRuntime& runtime;
  ReasonerOptions options;
  std::shared_ptr<const Schema> schema;

  // Atoms of the schema, for reading decisions back without string compares.
  std::vector<std::vector<atom_t>> value_atoms;  // per parameter, its domain's atoms in order
  atom_t atom_warning = 0;
  atom_t atom_inferences = 0, atom_time = 0;
  functor_t f_fast_cycle = 0, f_fast_frontier_cycle = 0, f_code_cycle = 0, f_code_frontier_cycle = 0, f_colon = 0;
  atom_t atom_ctxsar_rules = 0;
  predicate_t p_bounded = nullptr, p_load = nullptr, p_drop = nullptr, p_explain = nullptr;

  mutable std::mutex rules_mutex;  // guards current, retired
  std::shared_ptr<const RuleModule> current;
  std::vector<std::shared_ptr<const RuleModule>> retired;
  std::mutex load_mutex;  // one load at a time
  std::atomic<std::uint64_t> generation{0};

  mutable std::mutex decisions_mutex;  // guards last_good
  Decisions last_good;
  std::mutex cycle_mutex;
  std::function<void(const std::string&)> on_error;

  std::unique_ptr<Watchdog> watchdog;

  Impl(const PrologRuntime& rt, ReasonerOptions opts) : runtime(rt), options(opts), schema(rt.schema()) {
    runtime.ensureEngine();
    value_atoms.resize(schema->params().size());
    for (std::size_t i = 0; i < schema->params().size(); ++i)
      for (const auto& v : schema->params()[i].domain) value_atoms[i].push_back(PL_new_atom(v.symbol.c_str()));
    atom_warning = PL_new_atom("warning");
    atom_inferences = PL_new_atom("inferences");
    atom_time = PL_new_atom("time");
    atom_ctxsar_rules = PL_new_atom("ctxsar_rules");
    f_fast_cycle = PL_new_functor(PL_new_atom("fast_cycle"), 4);
    f_fast_frontier_cycle = PL_new_functor(PL_new_atom("fast_frontier_cycle"), 3);
    f_code_cycle = PL_new_functor(PL_new_atom("code_cycle"), 4);
    f_code_frontier_cycle = PL_new_functor(PL_new_atom("code_frontier_cycle"), 3);
    for (const auto& p : schema->params())
      if (p.domain.size() > 16) throw LogicError("schema: parameter " + p.name + " has more than 16 values");
    f_colon = PL_new_functor(PL_new_atom(":"), 2);
    p_bounded = PL_predicate("bounded_call", 3, "ctxsar_rules");
    p_load = PL_predicate("load_rule_file", 4, "ctxsar_rules");
    p_drop = PL_predicate("drop_rule_module", 1, "ctxsar_rules");
    p_explain = PL_predicate("explain_cycle_error", 7, "ctxsar_rules");
    last_good = defaultDecisions(schema);
    if (options.inference_limit == 0) throw LogicError("ReasonerOptions::inference_limit must be positive");
    if (!(options.time_limit_s > 0.0)) throw LogicError("ReasonerOptions::time_limit_s must be positive");
    watchdog = std::make_unique<Watchdog>(runtime, options.time_limit_s);
  }

  std::shared_ptr<const RuleModule> rules() const {
    std::lock_guard lock(rules_mutex);
    return current;
  }

  // Loads File into a fresh module; returns the module (0 when reading raised) and diagnostics.
  atom_t compile(const std::filesystem::path& file, std::vector<Diagnostic>& diags) const {
    runtime.ensureEngine();
    fid_t fid = PL_open_foreign_frame();
    term_t a = PL_new_term_refs(4);  // load_rule_file(File, Options, Module, Diagnostics)
    std::string name = file.string();
    bool built = PL_put_nil(a + 1) != 0;
    if (options.trusted_rules) {
      term_t opt = PL_new_term_ref();
      built = built && PL_chars_to_term("trusted(true)", opt) && PL_cons_list(a + 1, opt, a + 1);
    }
    PL_put_variable(a + 2);
    PL_put_variable(a + 3);
    term_t out_module = a + 2, out_diags = a + 3;
    atom_t module = 0;
    built = built && PL_unify_chars(a, PL_ATOM | REP_UTF8, name.size(), name.c_str());
    if (!built) diags.push_back({Diagnostic::Severity::Error, name, 0, "out of Prolog stack while starting to load"});
    if (built) {
      qid_t q = PL_open_query(nullptr, PL_Q_NODEBUG | PL_Q_CATCH_EXCEPTION, p_load, a);
      if (PL_next_solution(q)) {
        if (PL_get_atom(out_module, &module)) PL_register_atom(module);
        term_t list = PL_copy_term_ref(out_diags), head = PL_new_term_ref(), arg = PL_new_term_ref();
        while (PL_get_list(list, head, list)) {
          Diagnostic d;
          d.file = name;
          atom_t sev = 0;
          // diag(Severity, Line, Message); a malformed one stays an error without a line.
          if (PL_get_arg(1, head, arg) && PL_get_atom(arg, &sev) && sev == atom_warning)
            d.severity = Diagnostic::Severity::Warning;
          if (!PL_get_arg(2, head, arg) || !PL_get_integer(arg, &d.line)) d.line = 0;
          if (PL_get_arg(3, head, arg)) d.message = prolog::textOf(arg);
          diags.push_back(std::move(d));
        }
      } else {
        term_t ex = PL_exception(q);
        diags.push_back({Diagnostic::Severity::Error, name, 0,
                         ex ? prolog::exceptionMessage(ex) : std::string("the rule loader failed")});
      }
      PL_cut_query(q);
    }
    PL_discard_foreign_frame(fid);
    return module;
  }

  void drop(atom_t module) const {
    if (!module) return;
    runtime.ensureEngine();
    fid_t fid = PL_open_foreign_frame();
    term_t a = PL_new_term_ref();
    PL_put_atom(a, module);
    qid_t q = PL_open_query(nullptr, PL_Q_NODEBUG | PL_Q_CATCH_EXCEPTION, p_drop, a);
    // drop_rule_module/1 is det; if it raised, the module's clauses are left for the process exit.
    if (!PL_next_solution(q)) (void)PL_exception(q);
    PL_cut_query(q);
    PL_discard_foreign_frame(fid);
    PL_unregister_atom(module);
  }

  // Reads r(C1, ..., Cn), one decision code (line * 16 + value index) per parameter of `params`.
  // With `bare`, r is the single parameter's code itself.
  bool readCodes(term_t r, const std::vector<int>& params, std::vector<Decision>& out, bool bare = false) const {
    term_t arg = bare ? r : PL_new_term_ref();
    out.reserve(params.size());
    for (std::size_t i = 0; i < params.size(); ++i) {
      std::int64_t code = 0;
      if ((!bare && !PL_get_arg(i + 1, r, arg)) || !PL_get_int64(arg, &code) || code < 0) return false;
      Decision d;
      d.param = params[i];
      d.value = static_cast<int>(code & 15);
      d.line = static_cast<int>(code >> 4);
      if (d.value >= static_cast<int>(value_atoms[static_cast<std::size_t>(d.param)].size())) return false;
      out.push_back(std::move(d));
    }
    return true;
  }

  // Reads a list of d(Param, Value, Line, Bindings), in the order of `params` (schema order,
  // as the generated cycle builds it), into decisions; false on a malformed term. Bindings
  // (a list of Name=Value) are printed only when asked for.
  bool readDecisions(term_t list_in, const std::vector<int>& params, bool why, std::vector<Decision>& out) const {
    term_t list = PL_copy_term_ref(list_in), head = PL_new_term_ref(), arg = PL_new_term_ref();
    out.reserve(params.size());
    for (int param : params) {
      if (!PL_get_list(list, head, list)) return false;
      atom_t v = 0;
      Decision d;
      d.param = param;
      if (!PL_get_arg(2, head, arg) || !PL_get_atom(arg, &v)) return false;
      const auto& atoms = value_atoms[static_cast<std::size_t>(param)];
      for (std::size_t i = 0; i < atoms.size(); ++i)
        if (atoms[i] == v) d.value = static_cast<int>(i);
      if (d.value < 0) return false;
      if (!PL_get_arg(3, head, arg) || !PL_get_integer(arg, &d.line)) return false;
      if (why && d.line > 0 && PL_get_arg(4, head, arg)) d.bindings = prolog::textOf(arg, CVT_WRITEQ);
      out.push_back(std::move(d));
    }
    return PL_get_nil(list);
  }

  Decisions evaluate(const ContextSnapshot& snapshot, const EvalOptions& opts) const {
    auto rules_in_force = rules();
    if (!rules_in_force) throw CycleError(CycleError::Kind::NoRules, "", "no rule file is loaded");
    runtime.ensureEngine();
    prolog::SnapshotScope scope(&snapshot);

    Decisions out;
    out.schema = schema;
    out.rules_file = rules_in_force->file;
    out.time_s = snapshot.time_s;

    fid_t fid = PL_open_foreign_frame();
    term_t c = PL_new_term_refs(4);  // fast_cycle(M, Ids, Ds, Fs)
    PL_put_atom(c, rules_in_force->module);
    // Building the goal fails only when Prolog's stacks are exhausted: then nothing runs.
    bool built = PL_put_nil(c + 1) != 0;
    if (opts.frontiers) {
      term_t id = PL_new_term_ref();
      for (auto it = snapshot.frontiers.rbegin(); built && it != snapshot.frontiers.rend(); ++it)
        built = PL_put_integer(id, it->id) && PL_cons_list(c + 1, id, c + 1);
    }
    term_t a = PL_new_term_refs(3);  // bounded_call(ctxsar_rules:Goal, Limit, Token)
    term_t inner = PL_new_term_ref(), mod = PL_new_term_ref();
    // Without --why the cycle answers one integer per decision (line * 16 + value index): a
    // handful of C-API calls to read it back. With --why, terms with the bindings.
    if (opts.params) built = built && PL_cons_functor_v(inner, opts.why ? f_fast_cycle : f_code_cycle, c);
    else
      built = built && PL_cons_functor(inner, opts.why ? f_fast_frontier_cycle : f_code_frontier_cycle, c, c + 1, c + 3);
    PL_put_atom(mod, atom_ctxsar_rules);
    built = built && PL_cons_functor(a, f_colon, mod, inner) && PL_put_uint64(a + 1, options.inference_limit);
    std::int64_t token = watchdog->start(PL_thread_self());
    built = built && PL_put_int64(a + 2, token);
    if (!built) {
      watchdog->finish(token);
      PL_discard_foreign_frame(fid);
      throw CycleError(CycleError::Kind::RuleException, "", "out of Prolog stack while building the cycle's goal");
    }

    qid_t q = PL_open_query(nullptr, PL_Q_NODEBUG | PL_Q_CATCH_EXCEPTION, p_bounded, a);
    int rc = PL_next_solution(q);
    watchdog->finish(token);
    std::string error;
    CycleError::Kind kind = CycleError::Kind::RuleException;
    int line = 0;
    if (rc && !opts.why) {
      if (opts.params && !readCodes(c + 2, schema->cycleParams(), out.params))
        error = "the rule library returned malformed decisions";
      term_t list = PL_copy_term_ref(c + 3), head = PL_new_term_ref();
      out.frontiers.reserve(snapshot.frontiers.size());
      auto id = snapshot.frontiers.begin();
      while (error.empty() && id != snapshot.frontiers.end() && PL_get_list(list, head, list)) {
        FrontierDecisions f;
        f.frontier_id = (id++)->id;
        if (!readCodes(head, schema->frontierParams(), f.decisions, schema->frontierParams().size() == 1))
          error = "the rule library returned malformed frontier decisions";
        out.frontiers.push_back(std::move(f));
      }
    } else if (rc) {
      if (opts.params && !readDecisions(c + 2, schema->cycleParams(), opts.why, out.params))
        error = "the rule library returned malformed decisions";
      term_t list = PL_copy_term_ref(c + 3), head = PL_new_term_ref(), arg = PL_new_term_ref();
      while (error.empty() && PL_get_list(list, head, list)) {
        FrontierDecisions f;
        if (!PL_get_arg(1, head, arg) || !PL_get_integer(arg, &f.frontier_id) || !PL_get_arg(2, head, arg) ||
            !readDecisions(arg, schema->frontierParams(), opts.why, f.decisions))
          error = "the rule library returned malformed frontier decisions";
        out.frontiers.push_back(std::move(f));
      }
    } else if (term_t ex = PL_exception(q)) {
      error = prolog::exceptionMessage(ex);
      explain(rules_in_force->module, ex, c + 1, kind, line);
    } else {
      error = "the cycle failed";  // cannot happen: every parameter has a default
    }
    PL_cut_query(q);
    PL_discard_foreign_frame(fid);
    if (!error.empty()) {
      std::string where = line > 0 ? rules_in_force->file + ":" + std::to_string(line) : std::string();
      throw CycleError(kind, where, error);
    }
    return out;
  }

  // On the error path: which kind, and which rule (re-run alone, bounded).
  void explain(atom_t module, term_t ex, term_t ids, CycleError::Kind& kind, int& line) const {
    term_t a = PL_new_term_refs(7);
    PL_put_atom(a, module);
    std::int64_t token = watchdog->start(PL_thread_self());
    bool built = PL_put_term(a + 1, ex) && PL_put_uint64(a + 2, options.inference_limit) && PL_put_term(a + 3, ids) &&
                 PL_put_int64(a + 4, token);
    if (!built) {  // out of stack: the kind and the rule stay unknown
      watchdog->finish(token);
      return;
    }
    qid_t q = PL_open_query(nullptr, PL_Q_NODEBUG | PL_Q_CATCH_EXCEPTION, p_explain, a);
    if (PL_next_solution(q)) {
      atom_t k = 0;
      if (PL_get_atom(a + 5, &k) && k == atom_inferences) kind = CycleError::Kind::InferenceLimit;
      else if (k == atom_time) kind = CycleError::Kind::TimeLimit;
      if (!PL_get_integer(a + 6, &line)) line = 0;
    }
    PL_cut_query(q);
    watchdog->finish(token);
  }
};

Reasoner::Reasoner(const PrologRuntime& runtime, ReasonerOptions options)
    : impl_(std::make_unique<Impl>(runtime, options)) {}

Reasoner::~Reasoner() {
  impl_->watchdog.reset();
  if (impl_->current) impl_->drop(impl_->current->module);
  for (auto& r : impl_->retired) impl_->drop(r->module);
}

LoadResult Reasoner::load(const std::filesystem::path& rules_file) {
  std::lock_guard load_lock(impl_->load_mutex);
  LoadResult result;
  atom_t module = impl_->compile(rules_file, result.diagnostics);
  result.ok = module && result.errors() == 0;
  if (!result.ok) {
    impl_->drop(module);
    return result;
  }
  auto next = std::make_shared<RuleModule>();
  next->module = module;
  next->file = rules_file.string();
  next->generation = impl_->generation.load() + 1;
  std::vector<std::shared_ptr<const RuleModule>> unused;
  {
    std::lock_guard lock(impl_->rules_mutex);
    if (impl_->current) impl_->retired.push_back(impl_->current);
    impl_->current = std::move(next);
    // A retired module still held by a running query stays until the query is done.
    auto& r = impl_->retired;
    for (auto it = r.begin(); it != r.end();) {
      if (it->use_count() == 1) {
        unused.push_back(*it);
        it = r.erase(it);
      } else {
        ++it;
      }
    }
  }
  impl_->generation.fetch_add(1);
  for (auto& m : unused) impl_->drop(m->module);
  return result;
}

LoadResult Reasoner::lint(const std::filesystem::path& rules_file) const {
  LoadResult result;
  atom_t module = impl_->compile(rules_file, result.diagnostics);
  result.ok = module && result.errors() == 0;
  impl_->drop(module);
  return result;
}

Decisions Reasoner::evaluate(const ContextSnapshot& snapshot, const EvalOptions& options) const {
  return impl_->evaluate(snapshot, options);
}

CycleResult Reasoner::cycle(const ContextSnapshot& snapshot, const EvalOptions& options) {
  std::lock_guard cycle_lock(impl_->cycle_mutex);
  CycleResult result;
  try {
    result.decisions = impl_->evaluate(snapshot, options);
    result.ok = true;
    std::lock_guard lock(impl_->decisions_mutex);
    impl_->last_good = result.decisions;
  } catch (const CycleError& e) {
    result.ok = false;
    result.error = e.what();
    {
      std::lock_guard lock(impl_->decisions_mutex);
      result.decisions = impl_->last_good;
    }
    if (impl_->on_error) impl_->on_error(result.error);
  }
  return result;
}

Decisions Reasoner::current() const {
  std::lock_guard lock(impl_->decisions_mutex);
  return impl_->last_good;
}

void Reasoner::onCycleError(std::function<void(const std::string&)> handler) {
  std::lock_guard lock(impl_->cycle_mutex);
  impl_->on_error = std::move(handler);
}

std::shared_ptr<const Schema> Reasoner::schema() const { return impl_->schema; }

std::filesystem::path Reasoner::rulesFile() const {
  auto r = impl_->rules();
  return r ? std::filesystem::path(r->file) : std::filesystem::path();
}

std::uint64_t Reasoner::generation() const { return impl_->generation.load(); }

}  // namespace ctxsar::context
