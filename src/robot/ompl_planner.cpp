#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/ompl_planner.hpp>
#include <limits>
#include <memory>
#include <string>

#include "grid_nearest_neighbors.hpp"

namespace ctxsar::robot {

namespace ob = ompl::base;
namespace og = ompl::geometric;

std::string_view toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::Solved:
      return "solved";
    case PlanStatus::StartOffMap:
      return "start_off_map";
    case PlanStatus::StartInCollision:
      return "start_in_collision";
    case PlanStatus::GoalOffMap:
      return "goal_off_map";
    case PlanStatus::GoalInCollision:
      return "goal_in_collision";
    case PlanStatus::NoPathFound:
      return "no_path_found";
  }
  return "unknown";
}

double pathLength(const std::vector<Waypoint>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    length += std::hypot(path[i].x_m - path[i - 1].x_m, path[i].y_m - path[i - 1].y_m);
  return length;
}

namespace {

/// Bound used to clamp the check step: a point inside an obstacle cell between two checked
/// points p (clearance >= r) implies r <= (sqrt(2) - 1/2) * res + step / 2 (cell-centre distance
/// error of both cells plus half a step). See docs/navigation.md, "Why paths never cross walls".
constexpr double kCrossingBoundCells = 1.41421356237 - 0.5;
constexpr double kClearanceFloorM = 0.01;  // avoids 1/0 in the clearance cost
constexpr int kMaxCostSamples = 6;
/// The fine setup's goal is a disc of this radius (the path's last vertex is then moved onto the
/// exact goal); its goal-biased samples fall inside the disc's inner half.
constexpr double kGoalToleranceM = 0.02;
constexpr double kGoalSampleRadiusM = kGoalToleranceM / 2;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::uint32_t subSeed(std::uint64_t seed, std::uint64_t salt) {
  return static_cast<std::uint32_t>(splitmix64(seed ^ splitmix64(salt)) >> 32);
}

/// Clearance the robot must have at a point: robot_radius + inflation, relaxed near the start
/// and the goal to what those points have (never below the footprint): within release_m of
/// them the requirement stays at their clearance, then it ramps up at 1 m per metre.
struct Requirement {
  Requirement(double footprint, double inflated, double release, double start_x, double start_y,
              double start_clearance, double goal_x, double goal_y, double goal_clearance)
      : footprint_m(footprint),
        inflated_m(inflated),
        release_m(release),
        sx(start_x),
        sy(start_y),
        start_clearance_m(start_clearance),
        gx(goal_x),
        gy(goal_y),
        goal_clearance_m(goal_clearance),
        start_far2(farSquared(start_clearance)),
        goal_far2(farSquared(goal_clearance)) {}
  double footprint_m, inflated_m, release_m;
  double sx, sy, start_clearance_m;
  double gx, gy, goal_clearance_m;
  /// Squared distances from the start and the goal beyond which that end's relaxed term is
  /// surely >= inflated_m (see at()).
  double start_far2, goal_far2;

  double relaxed(double x, double y) const {
    return std::min(start_clearance_m + std::max(0.0, std::hypot(x - sx, y - sy) - release_m),
                    goal_clearance_m + std::max(0.0, std::hypot(x - gx, y - gy) - release_m));
  }
  /// The clearance required at (x, y). Most states of a search are far from both ends, where
  /// the answer is inflated_m whatever the exact distances: that is decided on squared
  /// distances with a nanometre to spare, and std::hypot runs only near the ends (the same
  /// value either way; a validity check made two hypot calls before).
  double at(double x, double y) const {
    const double dsx = x - sx, dsy = y - sy, dgx = x - gx, dgy = y - gy;
    if (dsx * dsx + dsy * dsy > start_far2 && dgx * dgx + dgy * dgy > goal_far2) return inflated_m;
    return std::min(inflated_m, std::max(footprint_m, relaxed(x, y)));
  }
  /// The least at() within `slack_m` of (x, y): each point's relaxed term is least where the
  /// disc comes nearest to that point, and never below that point's own clearance. (The bound
  /// relaxed(x, y) - slack_m was looser: beside a start of clearance 0.62 m it let cells of
  /// 0.48 m pass for a 0.55 m requirement, and a robot in a pocket behind such cells spent the
  /// coarse planner's whole budget on every frontier; docs/performance.md.)
  double lowerBound(double x, double y, double slack_m) const {
    const double near_start = std::max(0.0, std::hypot(x - sx, y - sy) - slack_m - release_m);
    const double near_goal = std::max(0.0, std::hypot(x - gx, y - gy) - slack_m - release_m);
    const double least = std::min(start_clearance_m + near_start, goal_clearance_m + near_goal);
    return std::min(inflated_m, std::max(footprint_m, least));
  }

 private:
  /// An end of clearance c: its term c + max(0, d - release_m) is >= inflated_m once d >=
  /// release_m + (inflated_m - c). Beyond that plus 2 nm the term is surely >= inflated_m: d^2
  /// and hypot, and the term's own roundings, agree to ~1e-14 m at these coordinates.
  double farSquared(double c) const {
    if (c >= inflated_m) return 0.0;  // the term is >= c >= inflated_m everywhere (d^2 > 0)
    if (!(c < inflated_m)) return std::numeric_limits<double>::infinity();  // NaN: never skip
    const double d = release_m + (inflated_m - c) + 2e-9;
    return d * d;
  }
};

const double* xy(const ob::State* s) {
  return s->as<ob::RealVectorStateSpace::StateType>()->values;
}

/// The planners' trees in a GridNearestNeighbors of `cell_m` buckets instead of OMPL's default
/// GNAT: the same neighbours (exact, ties by insertion order), a fraction of GNAT's work at these
/// tree sizes (docs/performance.md).
template <typename Motion>
std::shared_ptr<GridNearestNeighbors<Motion*>> gridNeighbours(double cell_m) {
  auto nn = std::make_shared<GridNearestNeighbors<Motion*>>();
  nn->configure(cell_m, [](Motion* const& m) {
    const double* p = xy(m->state);
    return typename GridNearestNeighbors<Motion*>::Point{p[0], p[1]};
  });
  return nn;
}

class GridRRTstar final : public og::RRTstar {
 public:
  GridRRTstar(const ob::SpaceInformationPtr& si, double cell_m) : RRTstar(si), cell_m_(cell_m) {}
  void setup() override {
    nn_ = gridNeighbours<Motion>(cell_m_);
    RRTstar::setup();  // keeps nn_, gives it the distance function
  }

 private:
  double cell_m_;
};

class GridRRTConnect final : public og::RRTConnect {
 public:
  GridRRTConnect(const ob::SpaceInformationPtr& si, double cell_m)
      : RRTConnect(si), cell_m_(cell_m) {}
  void setup() override {
    tStart_ = gridNeighbours<Motion>(cell_m_);
    tGoal_ = gridNeighbours<Motion>(cell_m_);
    RRTConnect::setup();
  }

 private:
  double cell_m_;
};

/// OMPL's "what is valid" half: reads the clearance field.
class FieldValidityChecker final : public ob::StateValidityChecker {
 public:
  FieldValidityChecker(const ob::SpaceInformationPtr& si, const ClearanceField& field,
                       Requirement req)
      : ob::StateValidityChecker(si), field_(field), req_(req) {
    specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
  }
  bool isValid(const ob::State* s) const override {
    const double* p = xy(s);
    return field_.clearanceAt(p[0], p[1]) >= req_.at(p[0], p[1]);
  }
  double clearance(const ob::State* s) const override {
    const double* p = xy(s);
    return field_.clearanceAt(p[0], p[1]);
  }

 private:
  const ClearanceField& field_;
  Requirement req_;
};

/// Uniform sampling from a locally seeded OMPL RNG, plus goal biasing from the same RNG (so that
/// RRT*'s own, process-seeded goal-bias draw can be switched off).
class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed, double gx, double gy,
                double goal_bias)
      : ob::RealVectorStateSampler(space), gx_(gx), gy_(gy), goal_bias_(goal_bias) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* state) override {
    if (goal_bias_ > 0.0 && rng_.uniform01() < goal_bias_) {
      // A point of the goal disc, never the goal itself: exact copies of one state in the tree
      // tie in OMPL's nearest-neighbour queries, and GNAT breaks ties by pointer, i.e. by
      // allocation order, which made RRT*'s path differ between runs of one seed.
      auto* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
      const double angle = rng_.uniformReal(0.0, 2.0 * M_PI);
      const double radius = kGoalSampleRadiusM * std::sqrt(rng_.uniform01());
      v[0] = gx_ + radius * std::cos(angle);
      v[1] = gy_ + radius * std::sin(angle);
      return;
    }
    ob::RealVectorStateSampler::sampleUniform(state);
  }

 private:
  double gx_, gy_, goal_bias_;
};

/// OMPL's path simplifier with its RNG seeded locally.
class SeededSimplifier final : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, const ob::GoalPtr& goal,
                   const ob::OptimizationObjectivePtr& obj, std::uint32_t seed)
      : og::PathSimplifier(si, goal, obj) {
    rng_.setLocalSeed(seed);
  }
};

/// Path length weighted by inverse clearance: cost of a motion = ∫ (1 + w / max(c(s), 1 cm)) ds,
/// integrated with the midpoint rule at `step_m`.
class LengthClearanceObjective final : public ob::OptimizationObjective {
 public:
  LengthClearanceObjective(const ob::SpaceInformationPtr& si, const ClearanceField& field,
                           double weight_m, double step_m)
      : ob::OptimizationObjective(si), field_(field), weight_m_(weight_m), step_m_(step_m) {
    description_ = "path length + clearance";
    setCostThreshold(ob::Cost(0.0));  // never "satisfied": RRT* spends its whole budget
  }
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    const double* a = xy(s1);
    const double* b = xy(s2);
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const double length = std::sqrt(dx * dx + dy * dy);  // hypot's care costs more than the rest
    // At most kMaxCostSamples per motion: RRT* prices every k-nearest candidate, often metres
    // long, before checking it; clearance is 1-Lipschitz, so coarse sampling errs smoothly.
    const int n = std::clamp(static_cast<int>(std::ceil(length / step_m_)), 1, kMaxCostSamples);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double t = (i + 0.5) / n;
      const double c = field_.clearanceAt(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
      sum += 1.0 + weight_m_ / std::max(c, kClearanceFloorM);
    }
    return ob::Cost(sum * length / n);
  }
  ob::Cost motionCostHeuristic(const ob::State* s1, const ob::State* s2) const override {
    return ob::Cost(si_->distance(s1, s2));  // admissible: every metre costs at least 1
  }

 private:
  const ClearanceField& field_;
  double weight_m_, step_m_;
};

void requireFinitePositive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0.0)
    throw LogicError(std::string("OmplPlannerOptions.") + field +
                     " must be positive and finite, got " + std::to_string(value));
}

using Box = OmplPlanner::Box;

/// Clearances within this distance of a search box's edge are exact although the field covers
/// only the box grown by it (m): more than any requirement (robot radius + inflation).
constexpr double kFieldPadM = 2.0;

/// The retry's margin (m): a detour of up to this much around start and goal. Wider than any
/// room or block of the shipped worlds; never the whole of a large arena, whose field (10^6
/// cells, each asked whether it is critical) cost more than the rest of the plan.
constexpr double kRetryMarginM = 40.0;

/// The search boxes of a request, in the order they are tried: the bounding box of start and
/// goal grown by `margin_m`, then grown by max(kRetryMarginM, 3 margin_m) (each clipped to the
/// grid; the retry only when it is larger). margin_m <= 0: the whole grid.
std::vector<Box> searchBoxes(const world::GridGeometry& g, const PlanRequest& request,
                             double margin_m) {
  const double res = g.resolution_m;
  const Box whole{g.origin_x_m, g.origin_y_m, g.origin_x_m + g.width * res,
                  g.origin_y_m + g.height * res};
  if (!(margin_m > 0.0)) return {whole};
  const double sx = request.start.x_m, sy = request.start.y_m;
  const double gx = request.goal.x_m, gy = request.goal.y_m;
  auto grown = [&](double m) {
    return Box{std::max(whole.x0, std::min(sx, gx) - m), std::max(whole.y0, std::min(sy, gy) - m),
               std::min(whole.x1, std::max(sx, gx) + m), std::min(whole.y1, std::max(sy, gy) + m)};
  };
  const Box local = grown(margin_m), wide = grown(std::max(kRetryMarginM, 3.0 * margin_m));
  if (local.x0 > wide.x0 || local.y0 > wide.y0 || local.x1 < wide.x1 || local.y1 < wide.y1)
    return {local, wide};
  return {local};
}

/// Throws ctxsar::LogicError unless the request's start and goal are finite.
void requireFiniteEnds(const PlanRequest& request) {
  if (!std::isfinite(request.start.x_m) || !std::isfinite(request.start.y_m) ||
      !std::isfinite(request.goal.x_m) || !std::isfinite(request.goal.y_m))
    throw LogicError("OmplPlanner::plan: start and goal must be finite");
}

/// Runs `attempt(box, index, enclosed)` for each box in turn until one ends other than
/// NoPathFound, or sets `enclosed` (no wider box can succeed); the iterations of every attempt
/// made are summed into the result.
template <typename Attempt>
PlanResult firstConclusive(const std::vector<Box>& boxes, Attempt attempt) {
  PlanResult result;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    bool enclosed = false;
    PlanResult r = attempt(boxes[i], i, enclosed);
    result.iterations += r.iterations;
    ++result.attempts;
    if (r.status != PlanStatus::NoPathFound) {
      r.iterations = result.iterations;
      r.attempts = result.attempts;
      return r;
    }
    if (enclosed) break;
  }
  result.status = PlanStatus::NoPathFound;
  return result;
}

/// The cells of `map` that cover `box` grown by `pad_m`, clipped to the grid, as a grid of its
/// own (same resolution, origin moved to the crop's lower-left cell).
world::OccupancyGrid cropGrid(const world::OccupancyGrid& map, const Box& box, double pad_m) {
  const auto& g = map.geometry;
  const double res = g.resolution_m;
  auto cell = [&](double v, double origin, int n) {
    return std::clamp(static_cast<int>(std::floor((v - origin) / res)), 0, n - 1);
  };
  const int x0 = cell(box.x0 - pad_m, g.origin_x_m, g.width);
  const int x1 = cell(box.x1 + pad_m, g.origin_x_m, g.width);
  const int y0 = cell(box.y0 - pad_m, g.origin_y_m, g.height);
  const int y1 = cell(box.y1 + pad_m, g.origin_y_m, g.height);
  if (x0 == 0 && y0 == 0 && x1 == g.width - 1 && y1 == g.height - 1) return map;
  world::OccupancyGrid crop;
  crop.geometry = g;
  crop.geometry.width = x1 - x0 + 1;
  crop.geometry.height = y1 - y0 + 1;
  crop.geometry.origin_x_m = g.origin_x_m + x0 * res;
  crop.geometry.origin_y_m = g.origin_y_m + y0 * res;
  crop.data.resize(static_cast<std::size_t>(crop.geometry.width) * crop.geometry.height);
  for (int iy = y0; iy <= y1; ++iy) {
    const auto* src = map.data.data() + static_cast<std::size_t>(iy) * g.width + x0;
    std::copy(src, src + crop.geometry.width,
              crop.data.begin() + static_cast<std::ptrdiff_t>(iy - y0) * crop.geometry.width);
  }
  return crop;
}

/// What the reachability check found.
enum class Reach {
  kConnected,  ///< a chain of cells links start and goal inside the box
  kOpen,       ///< no chain inside the box, but the start's cells reach the box's edge
  kEnclosed,   ///< no chain, and the start's cells stay off the box's edge: walled in
};

/// Whether an 8-connected chain of cells inside `box`, each of whose clearance meets the least
/// requirement of any point in the cell, links the start's cell to the goal's. Every valid state
/// lies in such a cell, so without a chain no search can succeed. Without a chain, whether the
/// cells reached from the start's touch the box's outermost cells: if not, they are walled in
/// (by cells that fail the requirement) and no wider box can link them to the goal either, as
/// long as its field gives the same cells the same pass or fail (docs/navigation.md).
Reach cellsConnect(const ClearanceField& field, const Requirement& req, const Box& box, double sx,
                   double sy, double gx, double gy) {
  const auto& g = field.geometry();
  const double res = g.resolution_m;
  auto col = [&](double x) { return static_cast<int>(std::floor((x - g.origin_x_m) / res)); };
  auto row = [&](double y) { return static_cast<int>(std::floor((y - g.origin_y_m) / res)); };
  const int x0 = std::max(0, col(box.x0)), x1 = std::min(g.width - 1, col(box.x1));
  const int y0 = std::max(0, row(box.y0)), y1 = std::min(g.height - 1, row(box.y1));
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  const int start_x = col(sx) - x0, start_y = row(sy) - y0;
  const int goal_x = col(gx) - x0, goal_y = row(gy) - y0;
  if (w <= 0 || h <= 0 || start_x < 0 || start_y < 0 || start_x >= w || start_y >= h ||
      goal_x < 0 || goal_y < 0 || goal_x >= w || goal_y >= h)
    return Reach::kOpen;
  const double slack = 0.71 * res;
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(w) * h, 0);
  auto passable = [&](int ix, int iy) {
    const double x = g.origin_x_m + (ix + x0 + 0.5) * res;
    const double y = g.origin_y_m + (iy + y0 + 0.5) * res;
    return field.clearanceAt(x, y) >= req.lowerBound(x, y, slack);
  };
  std::vector<int> queue{start_y * w + start_x};
  seen[static_cast<std::size_t>(queue.front())] = 1;
  bool edge = false;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int ix = queue[head] % w, iy = queue[head] / w;
    if (ix == goal_x && iy == goal_y) return Reach::kConnected;
    edge = edge || ix == 0 || iy == 0 || ix == w - 1 || iy == h - 1;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = ix + dx, ny = iy + dy;
        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const std::size_t k = static_cast<std::size_t>(ny) * w + nx;
        if (seen[k]) continue;
        seen[k] = 1;
        if (passable(nx, ny)) queue.push_back(static_cast<int>(k));
      }
  }
  return edge ? Reach::kOpen : Reach::kEnclosed;
}

std::vector<Waypoint> densify(const std::vector<Waypoint>& in, double spacing_m) {
  std::vector<Waypoint> out;
  if (in.empty()) return out;
  out.push_back(in.front());
  for (std::size_t i = 1; i < in.size(); ++i) {
    const Waypoint a = in[i - 1], b = in[i];
    const double length = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
    const int n = std::max(1, static_cast<int>(std::ceil(length / spacing_m - 1e-9)));
    for (int k = 1; k < n; ++k) {
      const double t = static_cast<double>(k) / n;
      out.push_back({a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m)});
    }
    out.push_back(b);
  }
  return out;
}

}  // namespace

OmplPlannerOptions OmplPlannerOptions::coarse() {
  OmplPlannerOptions o;
  o.setup = OmplSetup::Coarse;
  o.inflation_m = 0.30;
  o.check_step_cells = 1.0;
  o.max_iterations = 200000;
  o.range_m = 4.0;
  o.goal_bias = 0.0;
  o.waypoint_spacing_m = 1.0;
  return o;
}

OmplPlannerOptions OmplPlannerOptions::fine() {
  OmplPlannerOptions o;
  o.setup = OmplSetup::Fine;
  o.inflation_m = 0.05;
  o.check_step_cells = 0.25;
  o.max_iterations = 2000;
  // converged_iterations stays 0 (the whole budget): ending at 400 iterations without a 1 %
  // gain halved the fine planner's cost but its escapes from stalls failed more often (seed 1,
  // context.pl: an unsolvable stall at 274 s instead of none; docs/navigation.md).
  o.range_m = 1.5;
  o.planning_margin_m = 6.0;
  o.goal_bias = 0.05;
  o.clearance_weight_m = 0.3;
  o.waypoint_spacing_m = 0.5;
  return o;
}

void OmplPlannerOptions::validate() const {
  requireFinitePositive(robot_radius_m, "robot_radius_m");
  if (!std::isfinite(inflation_m) || inflation_m < 0.0)
    throw LogicError("OmplPlannerOptions.inflation_m must be finite and >= 0, got " +
                     std::to_string(inflation_m));
  requireFinitePositive(check_step_cells, "check_step_cells");
  if (max_iterations == 0) throw LogicError("OmplPlannerOptions.max_iterations must be > 0");
  requireFinitePositive(range_m, "range_m");
  if (!std::isfinite(goal_bias) || goal_bias < 0.0 || goal_bias >= 1.0)
    throw LogicError("OmplPlannerOptions.goal_bias must be in [0, 1), got " +
                     std::to_string(goal_bias));
  if (!std::isfinite(clearance_weight_m) || clearance_weight_m < 0.0)
    throw LogicError("OmplPlannerOptions.clearance_weight_m must be finite and >= 0, got " +
                     std::to_string(clearance_weight_m));
  requireFinitePositive(rewire_factor, "rewire_factor");
  if (!std::isfinite(converged_fraction) || converged_fraction < 0.0 || converged_fraction >= 1.0)
    throw LogicError("OmplPlannerOptions.converged_fraction must be in [0, 1), got " +
                     std::to_string(converged_fraction));
  if (!std::isfinite(release_m) || release_m < 0.0)
    throw LogicError("OmplPlannerOptions.release_m must be finite and >= 0, got " +
                     std::to_string(release_m));
  if (!std::isfinite(planning_margin_m))
    throw LogicError("OmplPlannerOptions.planning_margin_m must be finite, got " +
                     std::to_string(planning_margin_m));
  requireFinitePositive(waypoint_spacing_m, "waypoint_spacing_m");
  if (cells.occupied_threshold < 1 || cells.occupied_threshold > 100)
    throw LogicError("OmplPlannerOptions.cells.occupied_threshold must be in [1, 100], got " +
                     std::to_string(cells.occupied_threshold));
}

OmplPlanner::OmplPlanner(OmplPlannerOptions options) : options_(options) {
  options_.validate();
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

std::string_view OmplPlanner::name() const {
  return options_.setup == OmplSetup::Coarse ? "coarse" : "fine";
}

PlanResult OmplPlanner::plan(const world::OccupancyGrid& map, const PlanRequest& request) const {
  requireFiniteEnds(request);
  const auto& g = map.geometry;
  if (g.width <= 0 || g.height <= 0 ||
      map.data.size() != static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height)) {
    const ClearanceField field(map, options_.cells, request.is_critical);  // throws the reason
    return plan(field, request);
  }
  // The field is built only where the search may sample (plus a pad, so that clearances up to
  // kFieldPadM inside the box are exact): building it on a whole 10^6-cell arena for every plan
  // dominated a mission's time (docs/performance.md).
  return firstConclusive(searchBoxes(g, request, options_.planning_margin_m),
                         [&](const Box& box, std::size_t attempt, bool& enclosed) {
                           const ClearanceField field(cropGrid(map, box, kFieldPadM),
                                                      options_.cells, request.is_critical);
                           return planInBox(field, request, box, attempt, enclosed);
                         });
}

PlanResult OmplPlanner::plan(const ClearanceField& field, const PlanRequest& request) const {
  requireFiniteEnds(request);
  return firstConclusive(searchBoxes(field.geometry(), request, options_.planning_margin_m),
                         [&](const Box& box, std::size_t attempt, bool& enclosed) {
                           return planInBox(field, request, box, attempt, enclosed);
                         });
}

PlanResult OmplPlanner::planInBox(const ClearanceField& field, const PlanRequest& request,
                                  const Box& box, std::size_t attempt, bool& enclosed) const {
  const double res = field.geometry().resolution_m;
  const double r = options_.robot_radius_m;
  const double max_step = 2.0 * (r - kCrossingBoundCells * res);
  if (max_step <= 0.0)
    throw LogicError("OmplPlanner: robot_radius_m " + std::to_string(r) + " is too small for a " +
                     std::to_string(res) + " m grid (needs > " +
                     std::to_string(kCrossingBoundCells * res) +
                     " m so that motions cannot cross obstacle cells)");
  const double step = std::min(options_.check_step_cells * res, 0.95 * max_step);

  PlanResult result;
  auto fail = [&result](PlanStatus status) {
    result.status = status;
    return result;
  };
  const double sx = request.start.x_m, sy = request.start.y_m;
  const double gx = request.goal.x_m, gy = request.goal.y_m;
  if (!field.contains(sx, sy)) return fail(PlanStatus::StartOffMap);
  const double cs = field.clearanceAt(sx, sy);
  if (cs < r) return fail(PlanStatus::StartInCollision);
  if (!field.contains(gx, gy)) return fail(PlanStatus::GoalOffMap);
  const double cg = field.clearanceAt(gx, gy);
  if (cg < r) return fail(PlanStatus::GoalInCollision);

  const Requirement req{r, r + options_.inflation_m, options_.release_m, sx, sy, cs, gx, gy, cg};
  // No OMPL search where the footprint cannot fit through: a chain of cells meeting the
  // requirement is necessary for a valid path (docs/navigation.md, "Reachability first").
  switch (cellsConnect(field, req, box, sx, sy, gx, gy)) {
    case Reach::kConnected:
      break;
    case Reach::kEnclosed:
      // A wider box's field gives these cells the same pass or fail: clearances below
      // kFieldPadM are exact in both fields, and no requirement exceeds it.
      enclosed = req.inflated_m <= kFieldPadM;
      return fail(PlanStatus::NoPathFound);
    case Reach::kOpen:
      return fail(PlanStatus::NoPathFound);
  }
  const bool fine = options_.setup == OmplSetup::Fine;
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, box.x0);
  bounds.setHigh(0, box.x1);
  bounds.setLow(1, box.y0);
  bounds.setHigh(1, box.y1);
  space->setBounds(bounds);
  const std::uint64_t attempt_seed = splitmix64(request.seed + 0x51ED * (attempt + 1));
  auto sampler_count = std::make_shared<std::uint64_t>(0);
  const double goal_bias = fine ? options_.goal_bias : 0.0;
  space->setStateSamplerAllocator(
      [attempt_seed, sampler_count, gx, gy, goal_bias](const ob::StateSpace* s) {
        return std::make_shared<SeededSampler>(s, subSeed(attempt_seed, ++*sampler_count), gx, gy,
                                               goal_bias);
      });

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<FieldValidityChecker>(si, field, req));
  si->setStateValidityCheckingResolution(step / space->getMaximumExtent());
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
  start[0] = sx;
  start[1] = sy;
  goal[0] = gx;
  goal[1] = gy;
  pdef->setStartAndGoalStates(start, goal, fine ? kGoalToleranceM : 1e-9);
  ob::OptimizationObjectivePtr objective;
  if (fine) {
    objective = std::make_shared<LengthClearanceObjective>(si, field, options_.clearance_weight_m,
                                                           2.0 * res);
    pdef->setOptimizationObjective(objective);
  }

  ob::PlannerPtr planner;
  std::shared_ptr<og::RRTstar> rrt_star;
  // A third of the extension range: a k-nearest query of a 2000-vertex tree reads a few dozen
  // buckets.
  const double neighbour_cell_m = std::max(res, options_.range_m / 3.0);
  if (fine) {
    rrt_star = std::make_shared<GridRRTstar>(si, neighbour_cell_m);
    rrt_star->setRange(options_.range_m);
    rrt_star->setRewireFactor(options_.rewire_factor);
    rrt_star->setGoalBias(
        0.0);  // the seeded sampler biases instead (RRT*'s own RNG is process-seeded)
    planner = rrt_star;
  } else {
    auto rrt_connect = std::make_shared<GridRRTConnect>(si, neighbour_cell_m);
    rrt_connect->setRange(options_.range_m);
    planner = rrt_connect;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();

  std::uint64_t iterations = 0;
  const std::uint64_t budget = options_.max_iterations;
  // RRT* refines its path for the whole budget; most of a short plan's budget bought nothing
  // (the best cost had stopped moving), so the search ends once it converged. OMPL evaluates
  // the condition once per iteration, hence the count stays deterministic.
  const std::uint64_t window = rrt_star ? options_.converged_iterations : 0;
  const double gain = options_.converged_fraction;
  double best = std::numeric_limits<double>::infinity();
  std::uint64_t best_at = 0;
  const og::RRTstar* star = rrt_star.get();
  const ob::PlannerTerminationCondition ptc([&] {
    if (++iterations > budget) return true;
    if (window == 0) return false;
    const double cost = star->bestCost().value();  // NaN or infinite before a solution
    if (!std::isfinite(cost)) return false;
    if (cost < best * (1.0 - gain)) {
      best = cost;
      best_at = iterations;
    }
    return iterations - best_at > window;
  });
  const ob::PlannerStatus status = planner->solve(ptc);
  result.iterations += std::min(iterations, budget);
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution())
    return fail(PlanStatus::NoPathFound);

  og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
  SeededSimplifier simplifier(si, pdef->getGoal(), objective, subSeed(attempt_seed, 0xC0FFEE));
  if (fine) {
    simplifier.shortcutPath(path);  // cost-aware: keeps the clearance the objective bought
  } else {
    simplifier.reduceVertices(path);
    simplifier.shortcutPath(path);
    simplifier.reduceVertices(path);
  }

  std::vector<Waypoint> vertices;
  vertices.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    const double* p = xy(path.getState(i));
    vertices.push_back({p[0], p[1]});
  }
  // The endpoints are exactly the request's (OMPL copies them), but make it explicit.
  vertices.front() = {sx, sy};
  vertices.back() = {gx, gy};
  result.path = densify(vertices, options_.waypoint_spacing_m);
  result.length_m = pathLength(result.path);
  double min_clearance = field.clearanceAt(sx, sy);
  for (std::size_t i = 1; i < result.path.size(); ++i) {
    const Waypoint a = result.path[i - 1], b = result.path[i];
    const double length = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
    const int n = std::max(1, static_cast<int>(std::ceil(length / (0.25 * res))));
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      min_clearance = std::min(min_clearance, field.clearanceAt(a.x_m + t * (b.x_m - a.x_m),
                                                                a.y_m + t * (b.y_m - a.y_m)));
    }
  }
  result.min_clearance_m = min_clearance;
  result.status = PlanStatus::Solved;
  return result;
}

bool seedOmplProcessOnce(std::uint32_t seed) {
  static std::atomic<bool> done{false};
  bool expected = false;
  if (!done.compare_exchange_strong(expected, true)) return false;
  ompl::RNG::setSeed(seed);
  return true;
}

}  // namespace ctxsar::robot
