// The functions of the rule language (DESIGN §2), answered on demand from the calling thread's
// immutable snapshot. Argument errors raise Prolog's instantiation_error / type_error.

#include "bridge.hpp"

#include <ctxsar/context/snapshot_json.hpp>
#include <ctxsar/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

namespace ctxsar::context::prolog {
namespace {

// initial-exec: every foreign call reads this; the default model for position-independent code
// goes through __tls_get_addr on each access.
#if defined(__GNUC__)
#define CTXSAR_TLS_FAST __attribute__((tls_model("initial-exec")))
#else
#define CTXSAR_TLS_FAST
#endif
thread_local const ContextSnapshot* tl_snapshot CTXSAR_TLS_FAST = nullptr;
// A snapshot owned by the thread, set from Prolog with '$set_snapshot'/2 (rules test, REPL).
thread_local std::shared_ptr<const ContextSnapshot> tl_owned;

struct Atoms {
  atom_t robotPos, unknown, pos;
  atom_t plus, minus, times, divide;
  atom_t mob[4], vict[4];
  functor_t pos2;
};

const Atoms& atoms() {
  static const Atoms a = [] {
    Atoms x{};
    x.robotPos = PL_new_atom("robotPos");
    x.unknown = PL_new_atom("unknown");
    x.pos = PL_new_atom("pos");
    x.plus = PL_new_atom("+");
    x.minus = PL_new_atom("-");
    x.times = PL_new_atom("*");
    x.divide = PL_new_atom("/");
    const char* mob[] = {"easyMobility", "mediumMobility", "hardMobility", "unknown"};
    const char* vict[] = {"easyIdVictims", "mediumIdVictims", "hardIdVictims", "unknown"};
    for (int i = 0; i < 4; ++i) {
      x.mob[i] = PL_new_atom(mob[i]);
      x.vict[i] = PL_new_atom(vict[i]);
    }
    x.pos2 = PL_new_functor(x.pos, 2);
    return x;
  }();
  return a;
}

// Every predicate starts here: no snapshot is an existence error, never a crash.
const ContextSnapshot* snapshotOrRaise() {
  if (tl_snapshot) return tl_snapshot;
  term_t t = PL_new_term_ref();
  PL_put_atom_chars(t, "current");
  PL_existence_error("context_snapshot", t);
  return nullptr;
}

bool getNumber(term_t t, double& out) {
  if (PL_get_float(t, &out)) return true;  // floats and integers; the checks below only on failure
  if (PL_is_variable(t)) return PL_instantiation_error(t);
  return PL_type_error("number", t);
}

// A time argument: a number, or arithmetic over numbers (T - 5 with T bound).
bool evalTime(term_t t, double& out, int depth = 0) {
  if (PL_is_variable(t)) return PL_instantiation_error(t);
  if (PL_is_number(t)) return PL_get_float(t, &out);
  atom_t name;
  size_t arity;
  if (depth < 16 && PL_get_name_arity(t, &name, &arity)) {
    const Atoms& a = atoms();
    term_t arg = PL_new_term_ref();
    double x = 0, y = 0;
    if (arity == 2 && (name == a.plus || name == a.minus || name == a.times || name == a.divide)) {
      if (!PL_get_arg(1, t, arg) || !evalTime(arg, x, depth + 1)) return false;
      if (!PL_get_arg(2, t, arg) || !evalTime(arg, y, depth + 1)) return false;
      if (name == a.plus) out = x + y;
      else if (name == a.minus) out = x - y;
      else if (name == a.times) out = x * y;
      else {
        if (y == 0.0) return PL_representation_error("nonzero_divisor");
        out = x / y;
      }
      return true;
    }
    if (arity == 1 && name == a.minus) {
      if (!PL_get_arg(1, t, arg) || !evalTime(arg, x, depth + 1)) return false;
      out = -x;
      return true;
    }
  }
  return PL_type_error("time", t);
}

// A position: robotPos, or pos(X, Y) with numbers in metres.
bool getPos(term_t t, const ContextSnapshot& s, double& x, double& y) {
  if (PL_is_variable(t)) return PL_instantiation_error(t);
  const Atoms& a = atoms();
  atom_t atom;
  if (PL_get_atom(t, &atom)) {
    if (atom == a.robotPos) {
      x = s.robot_pose.x_m;
      y = s.robot_pose.y_m;
      return true;
    }
    return PL_type_error("position", t);
  }
  if (PL_is_functor(t, a.pos2)) {
    term_t arg = PL_new_term_ref();
    return PL_get_arg(1, t, arg) && getNumber(arg, x) && PL_get_arg(2, t, arg) && getNumber(arg, y);
  }
  return PL_type_error("position", t);
}

bool unifyPos(term_t t, double x, double y) {
  // Cheaper than the varargs PL_unify_term: put two floats, build pos/2, unify once.
  term_t xy = PL_new_term_refs(3);
  return PL_put_float(xy, x) && PL_put_float(xy + 1, y) && PL_cons_functor_v(xy + 2, atoms().pos2, xy) &&
         PL_unify(t, xy + 2);
}

bool getId(term_t t, int& id) {
  if (PL_is_variable(t)) return PL_instantiation_error(t);
  if (!PL_get_integer(t, &id)) return PL_type_error("integer", t);
  return true;
}

#define SNAPSHOT_OR_RAISE                         \
  const ContextSnapshot* s = snapshotOrRaise();   \
  if (!s) return FALSE

foreign_t pl_mobility(term_t a0, int, control_t) {
  SNAPSHOT_OR_RAISE;
  double x, y;
  if (!getPos(a0, *s, x, y)) return FALSE;
  auto level = s->map ? s->map->mobilityAt(x, y) : world::Mobility::Unknown;
  return PL_unify_atom(a0 + 1, atoms().mob[static_cast<int>(level)]);
}

foreign_t pl_victims(term_t a0, int, control_t) {
  SNAPSHOT_OR_RAISE;
  double x, y;
  if (!getPos(a0, *s, x, y)) return FALSE;
  auto level = s->map ? s->map->victimsAt(x, y) : world::VictimDifficulty::Unknown;
  return PL_unify_atom(a0 + 1, atoms().vict[static_cast<int>(level)]);
}

foreign_t pl_batteryLevel(term_t a0, int, control_t) {
  SNAPSHOT_OR_RAISE;
  double t;
  if (!evalTime(a0, t)) return FALSE;
  auto level = s->batteryAt(t);
  return level && PL_unify_float(a0 + 1, *level);
}

foreign_t pl_robotStalled0(term_t, int, control_t) {
  SNAPSHOT_OR_RAISE;
  return s->stalledAt(s->time_s);
}

foreign_t pl_robotStalled1(term_t a0, int, control_t) {
  SNAPSHOT_OR_RAISE;
  double t;
  if (!evalTime(a0, t)) return FALSE;
  return s->stalledAt(t);
}

foreign_t pl_now(term_t a0, int, control_t) {
  SNAPSHOT_OR_RAISE;
  return PL_unify_float(a0, s->time_s);
}

foreign_t pl_robotPose(term_t a0, int, control_t) {
  SNAPSHOT_OR_RAISE;
  term_t time = a0 + 1;
  if (PL_is_variable(time)) {
    return unifyPos(a0, s->robot_pose.x_m, s->robot_pose.y_m) && PL_unify_float(time, s->time_s);
  }
  double t;
  if (!evalTime(time, t)) return FALSE;
  auto pose = s->poseAt(t);
  return pose && unifyPos(a0, pose->x_m, pose->y_m);
}

foreign_t pl_plan(term_t a0, int, control_t) {
  SNAPSHOT_OR_RAISE;
  if (s->plan.empty()) return FALSE;
  atom_t cur;
  bool is_robot_pos = PL_get_atom(a0, &cur) && cur == atoms().robotPos;  // plan(robotPos, Next)
  return (is_robot_pos || unifyPos(a0, s->robot_pose.x_m, s->robot_pose.y_m)) &&
         unifyPos(a0 + 1, s->plan[0].x_m, s->plan[0].y_m);
}

// ?Id over one of the snapshot's id lists, in order (detectedVictim/1 over the detections,
// '$frontier'/1 over the frontiers, for frontier/1 at a prompt where no frontier is being
// evaluated): a given id succeeds when the list has it; an unbound one enumerates them.
template <auto kList>
foreign_t pl_snapshot_id(term_t a0, int, control_t ctx) {
  std::size_t i = 0;
  switch (PL_foreign_control(ctx)) {
    case PL_FIRST_CALL: i = 0; break;
    case PL_REDO: i = static_cast<std::size_t>(PL_foreign_context(ctx)); break;
    case PL_PRUNED: return TRUE;
  }
  SNAPSHOT_OR_RAISE;
  const auto& list = s->*kList;
  if (!PL_is_variable(a0)) {
    int id;
    if (!getId(a0, id)) return FALSE;
    return std::any_of(list.begin(), list.end(), [id](const auto& e) { return e.id == id; });
  }
  if (i >= list.size()) return FALSE;
  if (!PL_unify_integer(a0, list[i].id)) return FALSE;
  if (i + 1 < list.size()) PL_retry(static_cast<intptr_t>(i + 1));
  return TRUE;
}

foreign_t pl_detectedVictimPos(term_t a0, int, control_t) {
  SNAPSHOT_OR_RAISE;
  int id;
  if (!getId(a0, id)) return FALSE;
  const Detection* d = s->detection(id);
  return d && unifyPos(a0 + 1, d->pos.x_m, d->pos.y_m);
}

foreign_t pl_victimElevation(term_t a0, int, control_t) {
  SNAPSHOT_OR_RAISE;
  int id;
  if (!getId(a0, id)) return FALSE;
  const Detection* d = s->detection(id);
  return d && PL_unify_float(a0 + 1, d->z_m);
}

foreign_t pl_currentVictim(term_t a0, int, control_t) {
  SNAPSHOT_OR_RAISE;
  return s->current_victim && PL_unify_integer(a0, *s->current_victim);
}

foreign_t pl_smallRamp(term_t, int, control_t) {
  SNAPSHOT_OR_RAISE;
  return s->elevation.small_ramp;
}
foreign_t pl_bigRamp(term_t, int, control_t) {
  SNAPSHOT_OR_RAISE;
  return s->elevation.big_ramp;
}
foreign_t pl_holeAhead(term_t, int, control_t) {
  SNAPSHOT_OR_RAISE;
  return s->elevation.hole_ahead;
}

foreign_t pl_critical(term_t a0, int, control_t) {
  SNAPSHOT_OR_RAISE;
  double x, y;
  if (!getPos(a0, *s, x, y)) return FALSE;
  for (const auto& c : s->critical)
    if (std::hypot(c.x_m - x, c.y_m - y) <= kCriticalRadiusM) return TRUE;
  return FALSE;
}

foreign_t pl_frontierPos(term_t a0, int, control_t) {
  SNAPSHOT_OR_RAISE;
  int id;
  if (!getId(a0, id)) return FALSE;
  const FrontierInfo* f = s->frontier(id);
  return f && unifyPos(a0 + 1, f->pos.x_m, f->pos.y_m);
}

// '$set_snapshot'(+JsonText, +BaseDir): parses a snapshot and makes it the thread's own, for
// plunit tests of rules and for interactive use. Bad JSON raises ctxsar_error(Message).
foreign_t pl_set_snapshot(term_t a0, int, control_t) {
  std::string text = textOf(a0), base = textOf(a0 + 1);
  static const MapLoader loader = cachingMapLoader();
  try {
    tl_owned = std::make_shared<const ContextSnapshot>(parseSnapshot(text, "snapshot", base, loader));
  } catch (const std::exception& e) {
    term_t ex = PL_new_term_ref();
    return PL_unify_term(ex, PL_FUNCTOR_CHARS, "ctxsar_error", 1, PL_UTF8_CHARS, e.what()) && PL_raise_exception(ex);
  }
  tl_snapshot = tl_owned.get();
  return TRUE;
}

}  // namespace

const ContextSnapshot* currentSnapshot() { return tl_snapshot; }

void setThreadSnapshot(SnapshotPtr snapshot) {
  tl_owned = std::move(snapshot);
  tl_snapshot = tl_owned.get();
}

SnapshotScope::SnapshotScope(const ContextSnapshot* snapshot) : previous_(tl_snapshot) { tl_snapshot = snapshot; }
SnapshotScope::~SnapshotScope() { tl_snapshot = previous_; }

std::string textOf(term_t t, unsigned flags) {
  // BUF_STACK strings are freed only when a foreign predicate returns; called from C++ they
  // would pile up until SWI-Prolog aborts ("Too many stacked strings"). Mark, copy, release.
  std::string out;
  buf_mark_t mark;
  PL_mark_string_buffers(&mark);
  char* s = nullptr;
  size_t len = 0;
  if (PL_get_nchars(t, &len, &s, flags | REP_UTF8 | BUF_STACK)) out.assign(s, len);
  PL_release_string_buffers_from_mark(mark);
  return out;
}

std::string textOf(term_t t) { return textOf(t, CVT_ATOM | CVT_STRING | CVT_NUMBER | CVT_LIST); }

void registerForeignPredicates() {
  struct Entry {
    const char* name;
    int arity;
    foreign_t (*fn)(term_t, int, control_t);
    int flags;
  };
  const Entry entries[] = {
      {"mobility", 2, pl_mobility, 0},
      {"victims", 2, pl_victims, 0},
      {"batteryLevel", 2, pl_batteryLevel, 0},
      {"robotStalled", 0, pl_robotStalled0, 0},
      {"robotStalled", 1, pl_robotStalled1, 0},
      {"now", 1, pl_now, 0},
      {"robotPose", 2, pl_robotPose, 0},
      {"plan", 2, pl_plan, 0},
      {"detectedVictim", 1, pl_snapshot_id<&ContextSnapshot::detections>, PL_FA_NONDETERMINISTIC},
      {"detectedVictimPos", 2, pl_detectedVictimPos, 0},
      {"victimElevation", 2, pl_victimElevation, 0},
      {"currentVictim", 1, pl_currentVictim, 0},
      {"smallRamp", 0, pl_smallRamp, 0},
      {"bigRamp", 0, pl_bigRamp, 0},
      {"holeAhead", 0, pl_holeAhead, 0},
      {"critical", 1, pl_critical, 0},
      {"frontierPos", 2, pl_frontierPos, 0},
      {"$set_snapshot", 2, pl_set_snapshot, 0},
      {"$frontier", 1, pl_snapshot_id<&ContextSnapshot::frontiers>, PL_FA_NONDETERMINISTIC},
  };

  for (const auto& e : entries)
    PL_register_foreign_in_module("ctxsar_fn", e.name, e.arity, reinterpret_cast<pl_function_t>(e.fn),
                                  PL_FA_VARARGS | e.flags);
}

}  // namespace ctxsar::context::prolog
