#include <ctxsar/core/error.hpp>
#include <ctxsar/sim/failing_planner.hpp>

namespace ctxsar::sim {

FailingPlanner::FailingPlanner(std::unique_ptr<robot::PathPlanner> inner,
                               std::function<bool()> failing)
    : inner_(std::move(inner)), failing_(std::move(failing)) {
  if (!inner_ || !failing_) throw LogicError("FailingPlanner: null planner or predicate");
}

robot::PlanResult FailingPlanner::plan(const world::OccupancyGrid& map,
                                       const robot::PlanRequest& request) const {
  if (failing_()) {
    ++refused_;
    robot::PlanResult r;
    r.status = robot::PlanStatus::NoPathFound;
    return r;
  }
  return inner_->plan(map, request);
}

}  // namespace ctxsar::sim
