#include <ctxsar/core/error.hpp>
#include <ctxsar/mission/module_params.hpp>

#include <string>

namespace ctxsar::mission {
namespace {

double number(const context::Decisions& d, std::string_view param) {
  const auto n = d.numeric(param);
  if (!n)
    throw LogicError("Tc/d: parameter " + std::string(param) + " has no number for value " +
                     d.symbol(param));
  return *n;
}

bool is(const context::Decisions& d, std::string_view param, std::string_view symbol) {
  return d.symbol(param) == symbol;
}

}  // namespace

ModuleParams moduleParams(const context::Decisions& d) {
  ModuleParams p;
  p.navigator.motion_planner = is(d, "motion_planner", "finePlanner")
                                   ? robot::MotionPlanner::Fine
                                   : robot::MotionPlanner::Coarse;
  p.navigator.max_speed_mps = number(d, "max_speed");
  p.navigator.max_jog_radps = number(d, "max_jog");
  p.go_to_comm = is(d, "go_to_comm", "true");
  p.mapper.map_enabled = is(d, "map_enabled", "true");
  p.scan_matcher.scan_match = is(d, "scan_match", "on");
  p.elevation.enabled = is(d, "elevation_mapper", "on");
  p.explorer.expl_enabled = is(d, "expl_enabled", "true");
  p.explorer.mob_weight = number(d, "mob_weight");
  p.explorer.vict_weight = number(d, "vict_weight");
  p.explorer.dist_weight = number(d, "dist_weight");
  p.victims.multi_photo = is(d, "multi_photo", "on");
  p.victims.take_snapshot = is(d, "take_snapshot", "true");
  p.victims.increase_snap_distance = is(d, "increase_snap_distance", "true");
  return p;
}

}  // namespace ctxsar::mission
