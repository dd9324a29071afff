// The live layer of the Prolog runtime (docs/live.md): SWI-Prolog's toplevel and a loopback
// server querying a LiveRobot, through the foreign predicates of module ctxsar_live.

#include "bridge.hpp"

#include <ctxsar/context/prolog_shell.hpp>
#include <ctxsar/context/reasoner.hpp>
#include <ctxsar/core/error.hpp>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <thread>

#include <poll.h>
#include <unistd.h>

namespace ctxsar::context {
namespace {

std::atomic<LiveRobot*> g_robot{nullptr};
std::atomic<bool> g_shell_exists{false};
std::atomic<bool> g_query_running{false};  // a query of the terminal's toplevel is running
int g_sigint_pipe[2] = {-1, -1};           // SIGINT handler -> interrupt thread

void onSigint(int) {
  const char byte = 1;
  const int saved = errno;
  if (g_sigint_pipe[1] >= 0) (void)!::write(g_sigint_pipe[1], &byte, 1);
  errno = saved;
}

LiveRobot* robotOrRaise() {
  if (LiveRobot* r = g_robot.load()) return r;
  term_t t = PL_new_term_ref();
  PL_put_atom_chars(t, "robot");
  PL_existence_error("live_robot", t);
  return nullptr;
}

#define ROBOT_OR_RAISE               \
  LiveRobot* robot = robotOrRaise(); \
  if (!robot) return FALSE

bool unifyString(term_t t, const std::string& s) {
  return PL_unify_chars(t, PL_STRING | REP_UTF8, s.size(), s.c_str());
}

// Runs `body`, turning a C++ exception into a Prolog ctxsar_error(Message).
template <typename F>
foreign_t guarded(F&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    term_t ex = PL_new_term_ref();
    return PL_unify_term(ex, PL_FUNCTOR_CHARS, "ctxsar_error", 1, PL_UTF8_CHARS, e.what()) &&
           PL_raise_exception(ex);
  }
}

// '$refresh': the calling thread's functions read the robot's latest snapshot from now on.
foreign_t pl_refresh(term_t, int, control_t) {
  ROBOT_OR_RAISE;
  prolog::setThreadSnapshot(robot->snapshot());
  return TRUE;
}

// '$decisions'(-Time, -List): List of p(Name, Value, Numeric|none, Unit, Rule) in force.
foreign_t pl_decisions(term_t a0, int, control_t) {
  ROBOT_OR_RAISE;
  return guarded([&]() -> foreign_t {
    const InForce f = robot->inForce();
    const Decisions& ds = f.decisions;
    if (!PL_unify_float(a0, ds.time_s)) return FALSE;
    term_t list = PL_copy_term_ref(a0 + 1), head = PL_new_term_ref();
    term_t num = PL_new_term_ref();
    for (const auto& d : ds.params) {
      const auto& v = ds.value(d);
      if (v.numeric) {
        if (!PL_put_float(num, *v.numeric)) return FALSE;
      } else {
        PL_put_atom_chars(num, "none");
      }
      if (!PL_unify_list(list, head, list) ||
          !PL_unify_term(head, PL_FUNCTOR_CHARS, "p", 5, PL_UTF8_CHARS, ds.spec(d).name.c_str(),
                         PL_UTF8_CHARS, v.symbol.c_str(), PL_TERM, num, PL_UTF8_STRING,
                         v.unit.c_str(), PL_UTF8_STRING, ds.ruleOf(d).c_str()))
        return FALSE;
    }
    return PL_unify_nil(list);
  });
}

// The decisions in force re-evaluated with their bindings, on the snapshot that decided them.
Decisions explained(LiveRobot& robot, double& time_s) {
  InForce f = robot.inForce();
  SnapshotPtr snap = f.snapshot ? f.snapshot : robot.snapshot();
  time_s = snap->time_s;
  EvalOptions o;
  o.why = true;
  return robot.reasoner().evaluate(*snap, o);
}

// '$why'(+Name, -Value, -Rule, -Bindings, -Time): fails for a name that is not a per-cycle
// parameter.
foreign_t pl_why(term_t a0, int, control_t) {
  ROBOT_OR_RAISE;
  const std::string name = prolog::textOf(a0);
  return guarded([&]() -> foreign_t {
    const auto schema = robot->reasoner().schema();
    bool per_cycle = false;
    for (int p : schema->cycleParams()) per_cycle = per_cycle || schema->at(p).name == name;
    if (!per_cycle) return FALSE;
    double t = 0.0;
    const Decisions ds = explained(*robot, t);
    const Decision* d = ds.find(name);
    if (!d) return FALSE;
    return PL_unify_atom_chars(a0 + 1, ds.value(*d).symbol.c_str()) &&
           unifyString(a0 + 2, ds.ruleOf(*d)) && unifyString(a0 + 3, d->bindings) &&
           PL_unify_float(a0 + 4, t);
  });
}

// '$why_frontiers'(+Name, -List, -Time): List of f(Id, Value, Rule, Bindings) of a per-frontier
// parameter; fails for another name.
foreign_t pl_why_frontiers(term_t a0, int, control_t) {
  ROBOT_OR_RAISE;
  const std::string name = prolog::textOf(a0);
  return guarded([&]() -> foreign_t {
    const auto schema = robot->reasoner().schema();
    bool per_frontier = false;
    for (int p : schema->frontierParams())
      per_frontier = per_frontier || schema->at(p).name == name;
    if (!per_frontier) return FALSE;
    double t = 0.0;
    const Decisions ds = explained(*robot, t);
    term_t list = PL_copy_term_ref(a0 + 1), head = PL_new_term_ref();
    for (const auto& f : ds.frontiers) {
      const Decision* d = ds.frontierDecision(f.frontier_id, name);
      if (!d) continue;
      if (!PL_unify_list(list, head, list) ||
          !PL_unify_term(head, PL_FUNCTOR_CHARS, "f", 4, PL_INT, f.frontier_id, PL_UTF8_CHARS,
                         ds.value(*d).symbol.c_str(), PL_UTF8_STRING, ds.ruleOf(*d).c_str(),
                         PL_UTF8_STRING, d->bindings.c_str()))
        return FALSE;
    }
    return PL_unify_nil(list) && PL_unify_float(a0 + 2, t);
  });
}

// '$control'(+Action): pause, step(N), resume. pause and step wait for the robot to park; a
// signal (Ctrl-C at the prompt) interrupts the wait.
foreign_t pl_control(term_t a0, int, control_t) {
  ROBOT_OR_RAISE;
  auto cancelled = [] { return PL_handle_signals() < 0; };
  atom_t name = 0;
  size_t arity = 0;
  if (!PL_get_name_arity(a0, &name, &arity)) return PL_type_error("live_action", a0);
  const std::string action = PL_atom_chars(name);
  const bool ok = guarded([&]() -> foreign_t {
    if (action == "pause" && arity == 0) {
      robot->pause(cancelled);
    } else if (action == "resume" && arity == 0) {
      robot->resume();
    } else if (action == "step" && arity == 1) {
      term_t n = PL_new_term_ref();
      int cycles = 0;
      if (!PL_get_arg(1, a0, n) || !PL_get_integer(n, &cycles) || cycles < 1)
        return PL_type_error("positive_integer", n);
      robot->step(cycles, cancelled);
    } else {
      return PL_domain_error("live_action", a0);
    }
    return TRUE;
  });
  if (PL_exception(0)) return FALSE;  // interrupted: the signal's exception propagates
  // The rest of the query reads the robot as the control left it (a step's new snapshot).
  if (ok) prolog::setThreadSnapshot(robot->snapshot());
  return ok;
}

// '$status'(-Pairs): [time-T, state-S, cycles-C, rules-R, generation-G, mode-M].
foreign_t pl_status(term_t a0, int, control_t) {
  ROBOT_OR_RAISE;
  return guarded([&]() -> foreign_t {
    const LiveStatus s = robot->status();
    const char* state = s.ended ? "ended" : s.paused ? "paused" : "running";
    term_t list = PL_copy_term_ref(a0), head = PL_new_term_ref();
    auto pair = [&](const char* key, int type, auto value) {
      return PL_unify_list(list, head, list) &&
             PL_unify_term(head, PL_FUNCTOR_CHARS, "-", 2, PL_CHARS, key, type, value);
    };
    return pair("time", PL_FLOAT, s.time_s) && pair("state", PL_CHARS, state) &&
           pair("cycles", PL_INT64, static_cast<std::int64_t>(s.cycles)) &&
           pair("rules", PL_UTF8_CHARS, s.rules_file.c_str()) &&
           pair("generation", PL_INT64, static_cast<std::int64_t>(s.rules_generation)) &&
           pair("mode", PL_CHARS, s.mode.c_str()) && PL_unify_nil(list);
  });
}

// '$events'(+N, -Lines): the last N lines of decisions.jsonl, as strings.
foreign_t pl_events(term_t a0, int, control_t) {
  ROBOT_OR_RAISE;
  int n = 0;
  if (!PL_get_integer(a0, &n) || n < 1) return PL_type_error("positive_integer", a0);
  return guarded([&]() -> foreign_t {
    term_t list = PL_copy_term_ref(a0 + 1), head = PL_new_term_ref();
    for (const auto& line : robot->recentEvents(static_cast<std::size_t>(n)))
      if (!PL_unify_list(list, head, list) || !unifyString(head, line)) return FALSE;
    return PL_unify_nil(list);
  });
}

// '$query'(+Running): the terminal's toplevel starts or ends a query (for Ctrl-C).
foreign_t pl_query(term_t a0, int, control_t) {
  int running = 0;
  if (!PL_get_bool(a0, &running)) return PL_type_error("bool", a0);
  g_query_running = running != 0;
  return TRUE;
}

// '$query_running': a query of the terminal's toplevel is running now.
foreign_t pl_query_running(term_t, int, control_t) { return g_query_running.load(); }

void registerLivePredicates() {
  struct Entry {
    const char* name;
    int arity;
    foreign_t (*fn)(term_t, int, control_t);
  };
  const Entry entries[] = {
      {"$refresh", 0, pl_refresh},
      {"$decisions", 2, pl_decisions},
      {"$why", 5, pl_why},
      {"$why_frontiers", 3, pl_why_frontiers},
      {"$control", 1, pl_control},
      {"$status", 1, pl_status},
      {"$events", 2, pl_events},
      {"$query", 1, pl_query},
      {"$query_running", 0, pl_query_running},
  };
  for (const auto& e : entries)
    PL_register_foreign_in_module("ctxsar_live", e.name, e.arity,
                                  reinterpret_cast<pl_function_t>(e.fn), PL_FA_VARARGS);
}

std::string quoted(const std::filesystem::path& p) {
  std::string out = "'";
  for (char c : p.string()) {
    if (c == '\'' || c == '\\') out += '\\';
    out += c;
  }
  return out + "'";
}

}  // namespace

ListenAddress ListenAddress::parse(const std::string& text) {
  auto bad = [&](const std::string& why) {
    throw InputError("--listen", 0, "'" + text + "': " + why);
  };
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) bad("expected localhost:PORT (e.g. localhost:0 for a free port)");
  const std::string host = text.substr(0, colon), port = text.substr(colon + 1);
  if (host != "localhost" && host != "127.0.0.1")
    bad("refused: the Prolog server has no authentication and binds the loopback interface "
        "only; use localhost:PORT or 127.0.0.1:PORT");
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || ec != std::errc() || end != port.data() + port.size() || value > 65535)
    bad("expected a port number in [0, 65535] after the colon");
  ListenAddress a;
  a.port = static_cast<std::uint16_t>(value);
  return a;
}

struct PrologShell::Impl {
  const PrologRuntime& runtime;
  std::thread interrupter;
  int stop_pipe[2] = {-1, -1};
  struct sigaction previous_sigint {};
  bool listening = false;

  explicit Impl(const PrologRuntime& rt) : runtime(rt) {}

  // Reads the SIGINT pipe: a query running at the terminal is interrupted (an exception
  // signalled into the main Prolog thread); at an idle prompt, a hint.
  void interrupts() {
    pollfd fds[2] = {{g_sigint_pipe[0], POLLIN, 0}, {stop_pipe[0], POLLIN, 0}};
    for (;;) {
      if (::poll(fds, 2, -1) < 0) {
        if (errno == EINTR) continue;
        return;
      }
      if (fds[1].revents) return;
      if (!(fds[0].revents & POLLIN)) continue;
      char buf[64];
      if (::read(g_sigint_pipe[0], buf, sizeof buf) <= 0) continue;
      if (g_query_running.load()) {
        try {
          runtime.callText("catch(thread_signal(main, ctxsar_repl:interrupt_query), _, true)");
        } catch (const std::exception&) {
        }
      } else {
        static const char hint[] =
            "\n% Ctrl-C interrupts a running query; end the session with Ctrl-D or halt.\n";
        (void)!::write(STDERR_FILENO, hint, sizeof hint - 1);
      }
    }
  }
};

PrologShell::PrologShell(const PrologRuntime& runtime, LiveRobot& robot)
    : impl_(std::make_unique<Impl>(runtime)) {
  if (g_shell_exists.exchange(true)) throw LogicError("only one PrologShell may exist per process");
  runtime.ensureEngine();
  registerLivePredicates();
  g_robot = &robot;
  try {
    runtime.consultTrusted(runtime.prologDir() / "lib" / "ctxsar_repl.pl");
    // The helpers and the rule functions (imported by activate) are visible in module user.
    runtime.callText("use_module(" + quoted(runtime.prologDir() / "lib" / "ctxsar_repl") + ")");
    runtime.callText("ctxsar_repl:activate");
  } catch (...) {
    g_robot = nullptr;
    g_shell_exists = false;
    throw;
  }
}

PrologShell::~PrologShell() {
  try {
    impl_->runtime.callText("ctxsar_repl:deactivate");
  } catch (const std::exception&) {
  }
  g_robot = nullptr;
  g_shell_exists = false;
}

void PrologShell::runToplevel() {
  impl_->runtime.ensureEngine();
  if (::pipe(g_sigint_pipe) != 0 || ::pipe(impl_->stop_pipe) != 0)
    throw RuntimeError("cannot create the interrupt pipe");
  struct sigaction sa {};
  sa.sa_handler = onSigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, &impl_->previous_sigint);
  impl_->interrupter = std::thread([this] { impl_->interrupts(); });
  try {
    impl_->runtime.callText("ctxsar_repl:repl");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ctxsar: the prompt ended: %s\n", e.what());
  }
  ::sigaction(SIGINT, &impl_->previous_sigint, nullptr);
  const char byte = 1;
  (void)!::write(impl_->stop_pipe[1], &byte, 1);
  impl_->interrupter.join();
  for (int* p : {g_sigint_pipe, impl_->stop_pipe}) {
    ::close(p[0]);
    ::close(p[1]);
    p[0] = p[1] = -1;
  }
}

std::uint16_t PrologShell::listen(const ListenAddress& address) {
  if (impl_->listening) throw LogicError("PrologShell::listen: already listening");
  impl_->runtime.ensureEngine();
  static predicate_t serve = PL_predicate("serve", 2, "ctxsar_repl");
  fid_t fid = PL_open_foreign_frame();
  term_t a = PL_new_term_refs(2);
  int port = 0;
  std::string error = "the server did not start";
  if (PL_put_integer(a, address.port)) {
    qid_t q = PL_open_query(nullptr, PL_Q_NODEBUG | PL_Q_CATCH_EXCEPTION, serve, a);
    if (PL_next_solution(q)) {
      if (!PL_get_integer(a + 1, &port)) port = 0;
    } else if (term_t ex = PL_exception(q)) {
      error = prolog::exceptionMessage(ex);
    }
    PL_cut_query(q);
  }
  PL_discard_foreign_frame(fid);
  if (port <= 0 || port > 65535)
    throw InputError("--listen", 0,
                     "cannot listen on 127.0.0.1:" + std::to_string(address.port) + ": " + error);
  impl_->listening = true;
  return static_cast<std::uint16_t>(port);
}

}  // namespace ctxsar::context
