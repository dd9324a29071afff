#pragma once
// Internal to the bridge: the only header (with its .cpp files) that includes SWI-Prolog.h.

#include <ctxsar/context/snapshot.hpp>

#include <SWI-Prolog.h>

#include <string>

namespace ctxsar::context::prolog {

/// The snapshot the foreign predicates of the calling thread read (nullptr outside a cycle).
const ContextSnapshot* currentSnapshot();

/// Makes `snapshot` the calling thread's own (kept alive until replaced), as '$set_snapshot'/2
/// does: the prompt's queries read the live robot's latest snapshot this way.
void setThreadSnapshot(SnapshotPtr snapshot);

/// Sets the calling thread's snapshot for the lifetime of the scope (nests).
class SnapshotScope {
 public:
  explicit SnapshotScope(const ContextSnapshot* snapshot);
  ~SnapshotScope();
  SnapshotScope(const SnapshotScope&) = delete;
  SnapshotScope& operator=(const SnapshotScope&) = delete;

 private:
  const ContextSnapshot* previous_;
};

/// Registers the functions of DESIGN §2 as foreign predicates in module ctxsar_fn.
void registerForeignPredicates();

/// Prolog's message for an exception term (uses the rule library's exception_message/2).
std::string exceptionMessage(term_t exception);

/// Text of a term (atom, string, number), UTF-8; "" when it has none.
std::string textOf(term_t t);
/// Text of a term converted with the given CVT_* flags (e.g. CVT_WRITEQ), UTF-8; "" when the
/// conversion fails. Never leaves a string on SWI-Prolog's buffer stack.
std::string textOf(term_t t, unsigned flags);

/// Runs a goal once in module user with PL_Q_NODEBUG|PL_Q_CATCH_EXCEPTION. Returns true on
/// success, false on failure; on an exception, sets *error to its message and returns false.
bool callOnce(term_t goal, std::string* error);

}  // namespace ctxsar::context::prolog
