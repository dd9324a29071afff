// Uses the installed ctxsar: starts the reasoner, loads the shipped context rules, evaluates one
// snapshot, and prints a decision. Exit 0 only when that all works.
#include <ctxsar/context/reasoner.hpp>
#include <ctxsar/context/snapshot.hpp>

#include <iostream>

int main() {
  ctxsar::context::PrologRuntimeOptions options;
  options.prolog_dir = CONSUMER_PROLOG_DIR;
  ctxsar::context::PrologRuntime runtime(options);
  ctxsar::context::Reasoner reasoner(runtime);
  if (!reasoner.load(std::string(CONSUMER_PROLOG_DIR) + "/rules/context.pl").ok) return 1;
  ctxsar::context::ContextSnapshot snapshot;
  snapshot.time_s = 10.0;
  snapshot.stalls = {{5.0, std::nullopt}};
  auto decisions = reasoner.evaluate(snapshot);
  std::cout << "max_speed = " << decisions.symbol("max_speed") << "\n";
  return decisions.symbol("max_speed") == "lowSpeed" ? 0 : 1;
}
