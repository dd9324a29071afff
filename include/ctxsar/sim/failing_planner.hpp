#pragma once
/// @file
/// The planner fault of the simulator's fault injection (SimEventType::kPlannerFailure): a
/// robot::PathPlanner decorator that answers NoPathFound while a fault is active, as a planner
/// whose process hangs or crashes would, and otherwise forwards to the real planner.

#include <ctxsar/robot/path_planner.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <string_view>

namespace ctxsar::sim {

class FailingPlanner final : public robot::PathPlanner {
 public:
  /// Owns `inner`; `failing` is asked at every plan() (e.g. Simulator::faultActive). Throws
  /// ctxsar::LogicError when either is empty.
  FailingPlanner(std::unique_ptr<robot::PathPlanner> inner, std::function<bool()> failing);

  /// NoPathFound with no path and no iterations while failing(), else inner's result.
  robot::PlanResult plan(const world::OccupancyGrid& map,
                         const robot::PlanRequest& request) const override;
  std::string_view name() const override { return inner_->name(); }
  /// Plans refused so far because of the fault.
  std::size_t refused() const { return refused_.load(); }

 private:
  std::unique_ptr<robot::PathPlanner> inner_;
  std::function<bool()> failing_;
  mutable std::atomic<std::size_t> refused_{0};
};

}  // namespace ctxsar::sim
