#pragma once
/// @file
/// Interactive Prolog against a live robot (docs/live.md): SWI-Prolog's own toplevel on the
/// terminal, and a Prolog server on loopback, with helper predicates (param/2, why/1, pause/0,
/// step/0,1, resume/0, ...) and the rule functions answering on the robot's latest snapshot.

#include <ctxsar/context/live_robot.hpp>
#include <ctxsar/context/prolog_runtime.hpp>

#include <cstdint>
#include <memory>
#include <string>

namespace ctxsar::context {

/// A loopback address to listen on, parsed from "localhost:PORT" or "127.0.0.1:PORT".
struct ListenAddress {
  std::string host = "127.0.0.1";  ///< always the IPv4 loopback
  std::uint16_t port = 0;          ///< 0: any free port
  /// Throws ctxsar::InputError("--listen", 0, ...) for a malformed address, a port outside
  /// [0, 65535], or a host that is not loopback (only localhost and 127.0.0.1 are accepted:
  /// the server has no authentication).
  static ListenAddress parse(const std::string& text);
};

/// Owns the live layer of the Prolog runtime: one per process, created after the runtime on
/// the thread that created it (the toplevel must run there). The robot must outlive the shell.
///
/// Queries (from the prompt or a client) run in their own Prolog threads, each on the robot's
/// latest published snapshot, taken when the query starts and fixed for its whole run: they
/// never hold the robot. `halt.` typed alone ends the prompt or that client, never the
/// process; halt/0 inside a longer query is refused while the shell lives.
class PrologShell {
 public:
  /// Loads prolog/lib/ctxsar_repl.pl and makes the helpers and the rule functions visible in
  /// module user. Throws ctxsar::LogicError if a shell exists already.
  PrologShell(const PrologRuntime& runtime, LiveRobot& robot);
  ~PrologShell();
  PrologShell(const PrologShell&) = delete;
  PrologShell& operator=(const PrologShell&) = delete;

  /// Runs SWI-Prolog's toplevel on standard input and output (line editing and history with
  /// library(editline) when standard input is a terminal) until end of input or `halt.`.
  /// Ctrl-C (SIGINT) aborts the query running at the prompt; at an idle prompt it prints a
  /// hint. Call on the thread that created the runtime. Returns normally.
  void runToplevel();

  /// Starts the loopback server: each client gets its own toplevel in its own thread. Returns
  /// the port bound (the free port chosen for port 0). Throws ctxsar::InputError when the port
  /// cannot be bound; ctxsar::LogicError when already listening.
  std::uint16_t listen(const ListenAddress& address);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace ctxsar::context
