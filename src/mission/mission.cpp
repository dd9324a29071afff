#include <ctxsar/context/json_text.hpp>
#include <ctxsar/context/reasoner.hpp>
#include <ctxsar/context/snapshot_json.hpp>
#include <ctxsar/core/error.hpp>
#include <ctxsar/mission/map_picture.hpp>
#include <ctxsar/mission/mission.hpp>
#include <ctxsar/mission/mission_control.hpp>
#include <ctxsar/mission/parameter_timeline.hpp>
#include <ctxsar/mission/snapshot_builder.hpp>
#include <ctxsar/mission/victim_manager.hpp>
#include <ctxsar/robot/ompl_planner.hpp>
#include <ctxsar/sim/failing_planner.hpp>
#include <ctxsar/sim/simulator.hpp>
#include <ctxsar/sim/world.hpp>

#include "context_worker.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <thread>
#include <utility>

namespace ctxsar::mission {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

constexpr int kCheckpoints[] = {300, 600, 900};
/// Frontiers put in a snapshot (and so asked invalidate_frontier): the nearest ones by path.
constexpr std::size_t kMaxSnapshotFrontiers = 100;
/// Critical cells listed in a snapshot around the robot (m).
constexpr double kCriticalNearRobotM = 10.0;
/// The robot's grid (m): 0.2 m keeps the planners' clearance fields at a million cells on a
/// 200 m arena (at 0.1 m each plan's distance transform dominated the mission's time).
constexpr double kMapResolutionM = 0.2;
/// Length of the back-up-and-turn manoeuvre when a plan cannot start (s).
constexpr double kUnstickS = 2.0;
/// When every frontier is blacklisted, the blacklist is cleared at most this often (s).
constexpr double kBlacklistRetryS = 30.0;
/// The coarse planner's iteration budget in a mission (see Impl::load).
constexpr std::uint64_t kCoarsePlanIterations = 30000;
/// The trajectories in map.png keep a point every this many metres of motion.
constexpr double kTrajectoryStepM = 0.2;
/// A frontier goal whose straight-line distance has not shrunk by kProgressM in this long is
/// given up and blacklisted, as explore_lite's progress_timeout does: a frontier seen through a
/// slit the robot cannot pass keeps the planner looping through the unknown otherwise
/// (measured: 400 m driven up and down one corridor, seed 3).
constexpr double kProgressTimeoutS = 30.0;
constexpr double kProgressM = 0.5;
/// A comm point this close counts as reached (m).
constexpr double kCommReachedM = 1.0;

std::string fateName(sim::Fate f) {
  switch (f) {
    case sim::Fate::kAlive:
      return "alive";
    case sim::Fate::kFellInHole:
      return "fell_in_hole";
    case sim::Fate::kRolledOver:
      return "rolled_over";
    case sim::Fate::kStallTimeout:
      return "stall_timeout";
  }
  return "unknown";
}

namespace jt = context::json_text;

/// One decision's object without its closing brace, keys in ordered_json's insertion order as
/// the tree that `rules eval --json` dumps: value, numeric, unit (if any), rule, module.
void appendDecisionFields(std::string& out, const context::Decisions& ds,
                          const context::Decision& d) {
  const auto& v = ds.value(d);
  out += "{\"value\":";
  jt::appendString(out, v.symbol);
  out += ",\"numeric\":";
  jt::appendNumber(out, v.numeric);
  if (!v.unit.empty()) {
    out += ",\"unit\":";
    jt::appendString(out, v.unit);
  }
  out += ",\"rule\":";
  jt::appendString(out, ds.ruleOf(d));
  out += ",\"module\":";
  jt::appendString(out, ds.spec(d).module);
}

/// The decisions object of a cycle record: the per-cycle parameters in schema order, then each
/// per-frontier parameter with its default and the decision for every frontier. Written
/// directly, byte for byte as the ordered_json tree it replaces dumped (building and dumping
/// that tree was about half of a cycle record's cost).
void appendDecisions(std::string& out, const context::Decisions& ds) {
  out += '{';
  bool first = true;
  const auto key = [&](const std::string& name) {
    if (!first) out += ',';
    first = false;
    jt::appendKey(out, name);
  };
  for (const auto& d : ds.params) {
    key(ds.spec(d).name);
    appendDecisionFields(out, ds, d);
    out += '}';
  }
  for (int p : ds.schema->frontierParams()) {
    const auto& spec = ds.schema->at(p);
    key(spec.name);
    appendDecisionFields(out, ds, context::Decision{p, spec.default_index, 0, {}});
    out += ",\"frontiers\":[";
    bool first_frontier = true;
    for (const auto& f : ds.frontiers)
      for (const auto& d : f.decisions)
        if (d.param == p) {
          if (!first_frontier) out += ',';
          first_frontier = false;
          appendDecisionFields(out, ds, d);
          out += ",\"id\":";
          jt::appendNumber(out, f.frontier_id);
          out += '}';
        }
    out += "]}";
  }
  out += '}';
}

/// Appends to decisions.jsonl the per-cycle parameters whose value changed from `before` to
/// `after` (a cycle's outcome), one {"type": "change", ...} line each; a failed cycle gets one
/// {"type": "cycle_error", ...} line. Returns the number of change lines.
std::size_t logChanges(std::ostream* out, const context::Decisions& before,
                       const context::Decisions& after, bool ok, const std::string& error) {
  std::size_t n = 0;
  if (!ok && out) {
    json j;
    j["type"] = "cycle_error";
    j["t"] = after.time_s;
    j["error"] = error;
    *out << j.dump() << std::endl;
  }
  for (const auto& d : after.params) {
    const context::Decision* old = before.find(after.spec(d).name);
    if (old && old->value == d.value) continue;
    ++n;
    if (!out) continue;
    json j;
    j["type"] = "change";
    j["t"] = after.time_s;
    j["param"] = after.spec(d).name;
    j["old"] = old ? json(before.value(*old).symbol) : json(nullptr);
    j["new"] = after.value(d).symbol;
    j["rule"] = after.ruleOf(d);
    *out << j.dump() << std::endl;
  }
  return n;
}

/// Adds the wall-clock time of its scope to `total` (seconds).
class ScopedTimer {
 public:
  explicit ScopedTimer(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { stop(); }
  void stop() {
    if (stopped_) return;
    stopped_ = true;
    total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
  bool stopped_ = false;
};

bool sameNav(const robot::NavigatorParams& a, const robot::NavigatorParams& b) {
  return a.motion_planner == b.motion_planner && a.max_speed_mps == b.max_speed_mps &&
         a.max_jog_radps == b.max_jog_radps;
}

}  // namespace

std::string cycleRecordJson(const context::ContextSnapshot& snapshot,
                            const context::Decisions& decisions) {
  context::SnapshotJsonWriter writer;
  return cycleRecordJson(snapshot, decisions, writer);
}

std::string cycleRecordJson(const context::ContextSnapshot& snapshot,
                            const context::Decisions& decisions,
                            context::SnapshotJsonWriter& writer) {
  std::string line = "{\"snapshot\":";
  writer.append(line, snapshot);
  line += ",\"decisions\":";
  appendDecisions(line, decisions);
  line += '}';
  return line;
}

void MissionOptions::validate() const {
  auto bad = [](const std::string& what) { throw InputError("", 0, what); };
  if (!(duration_s > 0.0) || !std::isfinite(duration_s))
    bad("duration must be a positive number of seconds");
  if (!(s_step_s >= 0.01 && s_step_s <= 0.2)) bad("the S step must be in [0.01, 0.2] s");
  if (!(context_period_s >= s_step_s) || !std::isfinite(context_period_s))
    bad("the context period must be at least one S step");
  if (!(realtime >= 0.0) || !std::isfinite(realtime))
    bad("--realtime must be >= 0 (0: as fast as possible; X: X simulated seconds per second)");
  if (!(hazard_scale > 0.0) || !std::isfinite(hazard_scale))
    bad("--hazard-scale must be a positive number (1: the simulator as documented)");
  if (threaded_context && !(realtime > 0.0))
    bad("the threaded context loop (live mode) needs --realtime > 0");
  sim::SimOptions checked;
  sim::applySimOverrides(sim_overrides, checked);  // throws InputError naming the key
  robot::NavigatorOptions navigator;
  robot::applyRobotOverrides(robot_overrides, navigator);
}

std::string MissionSummary::toJson() const {
  json j;
  j["seed"] = seed;
  j["rules"] = rules;
  j["world"] = world;
  j["duration_s"] = duration_s;
  j["hazard_scale"] = hazard_scale;
  json sim_options = json::object();
  for (const auto& [key, v] : sim_overrides) sim_options[key] = v;
  j["sim_options"] = sim_options;
  json robot_options = json::object();
  for (const auto& [key, v] : robot_overrides) robot_options[key] = v;
  j["robot_options"] = robot_options;
  if (!provenance_json.empty()) j["provenance"] = json::parse(provenance_json);
  j["end_time_s"] = end_time_s;
  json e = json::object();
  for (const auto& [t, a] : explored_m2) e[std::to_string(t)] = a;
  j["explored_m2"] = e;
  j["explored_final_m2"] = explored_final_m2;
  json tl = json::array();
  for (const auto& [t, a] : explored_timeline) tl.push_back({t, a});
  j["explored_timeline"] = tl;
  j["victims_detected"] = victims_detected;
  j["victims_photographed"] = victims_photographed;
  j["victims_reported"] = victims_reported;
  j["victims_confirmed"] = victims_confirmed;
  j["photos_taken"] = photos_taken;
  j["time_to_live_s"] = time_to_live_s;
  j["alive"] = alive;
  j["fate"] = fate;
  j["stalled"] = stalled;
  j["stalls"] = stalls;
  j["distance_m"] = distance_m;
  j["battery"] = battery;
  j["cycles"] = cycles;
  j["failed_cycles"] = failed_cycles;
  j["parameter_changes"] = parameter_changes;
  j["reloads"] = reloads;
  j["failed_reloads"] = failed_reloads;
  j["skipped_cycles"] = skipped_cycles;
  j["wall_s"] = wall_s;
  j["pictures_s"] = pictures_s;
  j["warnings"] = warnings;
  const MissionProfile& p = profile;
  j["profile"] = {{"sim_s", p.sim_s},
                  {"scan_match_s", p.scan_match_s},
                  {"mapping_s", p.mapping_s},
                  {"elevation_s", p.elevation_s},
                  {"frontiers_s", p.frontiers_s},
                  {"navigation_s", p.navigation_s},
                  {"victims_s", p.victims_s},
                  {"snapshot_s", p.snapshot_s},
                  {"reasoning_s", p.reasoning_s},
                  {"logging_s", p.logging_s},
                  {"plans", p.plans},
                  {"plans_failed", p.plans_failed},
                  {"plans_by_status", p.plans_by_status},
                  {"plan_iterations", p.plan_iterations},
                  {"frontier_updates", p.frontier_updates},
                  {"frontiers_timed_out", p.frontiers_timed_out},
                  {"recoveries", p.recoveries}};
  return j.dump(2);
}

struct Mission::Impl {
  enum class GoalKind { None, Frontier, Victim, Comm };

  Impl(const context::PrologRuntime& rt, MissionOptions o)
      : runtime(rt), opt(std::move(o)), reasoner(rt) {}

  const context::PrologRuntime& runtime;
  MissionOptions opt;
  std::optional<sim::World> world;
  std::shared_ptr<const world::AprioriMap> apriori;
  context::Reasoner reasoner;
  std::unique_ptr<sim::Simulator> sim;
  std::unique_ptr<robot::OccupancyMapper> mapper;
  robot::ScanMatcher matcher;
  robot::ElevationMapper elevation;
  std::unique_ptr<robot::FrontierExplorer> explorer;
  std::unique_ptr<robot::Navigator> nav;
  VictimManager victims;
  std::unique_ptr<SnapshotBuilder> builder;
  std::unique_ptr<LiveContextSource> source;
  std::function<void(const CycleRecord&)> on_cycle;
  std::function<void(const StepRecord&)> on_step;
  // Live layer (docs/live.md): hot reload and pause/step/resume/stop.
  std::optional<RuleWatcher> watcher;
  std::function<void(const ReloadRecord&)> on_reload;
  MissionControl* live_control = nullptr;
  bool ran = false;
  MissionProfile prof;
  std::vector<MapPoint> trajectory, true_trajectory, stall_points;  ///< for map.png

  /// Adds the poses of this step to the trajectories and the onset of a new stall.
  void track();
  /// map.png and timeline.png in out_dir; a failure becomes a warning (the data is written).
  void drawPictures(const MissionSummary& sum, std::vector<std::string>& warnings) const;

  context::Decisions in_force;  ///< the decisions the modules run with
  bool go_to_comm = false;
  robot::Pose2D pose;  ///< the robot's estimate
  GoalKind goal_kind = GoalKind::None;
  std::optional<robot::Waypoint> goal;
  robot::FrontierId goal_frontier = 0;
  double goal_best_distance_m = 0.0;  ///< closest the robot came to the frontier goal
  double goal_progress_s = 0.0;       ///< when it last came kProgressM closer
  bool explore_now = true;
  double unstick_until_s = -1.0;
  bool nav_fresh = false;  ///< nav->lastOutput() is from the previous step
  double blacklist_cleared_s = -1e300;

  void load();
  /// Hot reload at a cycle boundary: when the rule file changed, load it (validated first) and
  /// log the outcome. Returns whether a reload was tried (`ok` says how it went).
  bool pollReload(double t_s, std::ostream* log, bool& ok);
  void apply(const context::Decisions& d);
  ModuleParams readBack() const;
  void perceive(const sim::StepOutput& out);
  robot::VelocityCommand control(double t_s, bool explore_tick);
  void setGoal(GoalKind kind, const robot::Waypoint& w, double t_s);
  context::SnapshotPtr snapshot(double t_s);
  CycleMetrics metrics() const {
    return {mapper->exploredAreaM2(),
            victims.victimsPhotographed(),
            victims.confirmedCount(),
            sim->battery(),
            sim->stalled(),
            sim->stalls().size(),
            sim->distanceTravelled(),
            sim->alive(),
            sim->inComm()};
  }
  /// Re-expresses points of the simulator's (true) frame in the robot's estimated frame:
  /// compose(pose, compose(inverse(truth), point)), with the sines and cosines of both
  /// compositions computed once for all the points of a step rather than for each (the same
  /// expressions, hence the same values bit for bit; they were 1 % of a mission).
  class ToEstimate {
   public:
    ToEstimate(const robot::Pose2D& truth, const robot::Pose2D& estimate)
        : inv_(robot::inverse(truth)),
          est_(estimate),
          c_inv_(std::cos(inv_.yaw_rad)),
          s_inv_(std::sin(inv_.yaw_rad)),
          c_est_(std::cos(est_.yaw_rad)),
          s_est_(std::sin(est_.yaw_rad)) {}
    robot::Waypoint operator()(double x, double y) const {
      const double rx = inv_.x_m + c_inv_ * x - s_inv_ * y;  // compose(inverse(truth), point)
      const double ry = inv_.y_m + s_inv_ * x + c_inv_ * y;
      return {est_.x_m + c_est_ * rx - s_est_ * ry, est_.y_m + s_est_ * rx + c_est_ * ry};
    }

   private:
    robot::Pose2D inv_, est_;
    double c_inv_, s_inv_, c_est_, s_est_;
  };
  ToEstimate toEstimate() const { return ToEstimate(sim->truePose(), pose); }
};

void Mission::Impl::load() {
  opt.validate();
  const fs::path yaml = opt.world_dir / "world.yaml";
  if (!fs::is_regular_file(yaml))
    throw InputError(opt.world_dir.string(), 0,
                     "no world.yaml in this folder (expected a world, e.g. maps/german_open_2008)");
  world = sim::World::load(yaml);
  if (opt.start) {
    if (!world->isFloorAt(opt.start->x_m, opt.start->y_m))
      throw InputError(yaml.string(), 0,
                       "the start given instead of the world's is not on its floor");
    world = sim::World(world->walls(), world->terrain(), world->victims(), world->commStations(),
                       world->events(), *opt.start, world->aprioriPath(), world->source());
  }
  if (world->aprioriPath().empty())
    throw InputError(yaml.string(), 0, "the world names no a priori map (key `apriori`)");
  apriori =
      std::make_shared<const world::AprioriMap>(world::AprioriMap::load(world->aprioriPath()));
  if (!fs::is_regular_file(opt.rules_file))
    throw InputError(opt.rules_file.string(), 0, "no such rule file");
  const context::LoadResult loaded = reasoner.load(opt.rules_file);
  if (!loaded.ok) {
    std::string msg = "the rule file does not load:";
    for (const auto& d : loaded.diagnostics) msg += "\n  " + d.format();
    throw InputError(opt.rules_file.string(), 0, msg);
  }
  robot::seedOmplProcessOnce(static_cast<std::uint32_t>(opt.seed));

  sim::SimOptions so;
  sim::applySimOverrides(opt.sim_overrides, so);
  so.dt_s = opt.s_step_s;
  so.hazard_scale = opt.hazard_scale;
  sim = std::make_unique<sim::Simulator>(*world, so, opt.seed, opt.events);

  const auto& g = world->geometry();
  robot::OccupancyMapperOptions mo;
  mo.resolution_m = kMapResolutionM;
  const double margin = 2.0;
  mo.origin_x_m = g.origin_x_m - margin;
  mo.origin_y_m = g.origin_y_m - margin;
  mo.size_x_m = g.width * g.resolution_m + 2 * margin;
  mo.size_y_m = g.height * g.resolution_m + 2 * margin;
  mapper = std::make_unique<robot::OccupancyMapper>(mo);
  explorer = std::make_unique<robot::FrontierExplorer>(robot::FrontierExplorerOptions{},
                                                       robot::aprioriTerms(*apriori));
  explorer->setInvalidator([this](const robot::Frontier& f) {
    // Answered from the last context cycle (never Prolog inside the S step): false if not asked.
    const auto* d = in_force.frontierDecision(static_cast<int>(f.id), "invalidate_frontier");
    return d && in_force.value(*d).symbol == "true";
  });
  robot::NavigatorOptions no;
  robot::applyRobotOverrides(opt.robot_overrides, no);  // --robot (validated by validate())
  no.seed = opt.seed;
  // A coarse plan to an unreachable frontier spends its whole budget (200000 iterations, ~0.5 s
  // of CPU on a 10^6-cell map) and the navigator retries every second: in a mission that
  // dominated the run time. Frontier goals are cheap to give up on (the next one is chosen).
  no.coarse.max_iterations = kCoarsePlanIterations;
  // Both planners answer through the simulator's planner_failure fault (sim/failing_planner).
  auto failing = [this] { return sim->faultActive(sim::SimEventType::kPlannerFailure); };
  nav = std::make_unique<robot::Navigator>(
      no,
      std::make_unique<sim::FailingPlanner>(std::make_unique<robot::OmplPlanner>(no.coarse),
                                            failing),
      std::make_unique<sim::FailingPlanner>(std::make_unique<robot::OmplPlanner>(no.fine),
                                            failing));

  const auto& s = world->start();
  pose = {s.x_m, s.y_m, s.yaw_rad};
  builder = std::make_unique<SnapshotBuilder>(
      apriori, fs::absolute(world->aprioriPath()).lexically_normal().string());
  in_force = reasoner.current();
  apply(in_force);
  if (opt.watch_rules) watcher.emplace(opt.rules_file);
  source = std::make_unique<LiveContextSource>(snapshot(0.0));
}

bool Mission::Impl::pollReload(double t_s, std::ostream* log, bool& ok) {
  if (!watcher || !watcher->changed()) return false;
  ReloadRecord r;
  r.t_s = t_s;
  r.file = opt.rules_file.string();
  const context::LoadResult loaded = reasoner.load(opt.rules_file);
  r.ok = loaded.ok;
  for (const auto& d : loaded.diagnostics)
    if (d.severity == context::Diagnostic::Severity::Error) r.errors.push_back(d.format());
  if (!r.ok && r.errors.empty()) r.errors.push_back(r.file + ": the rule file does not load");
  if (log) *log << r.toJson() << std::endl;
  if (on_reload) on_reload(r);
  ok = r.ok;
  return true;
}

void Mission::Impl::apply(const context::Decisions& d) {
  const ModuleParams p = moduleParams(d);
  if (!sameNav(p.navigator, nav->params())) nav->setParams(p.navigator);
  mapper->setParams(p.mapper);
  matcher.setParams(p.scan_matcher);
  elevation.setParams(p.elevation);
  explorer->setParams(p.explorer);
  victims.setParams(p.victims);
  go_to_comm = p.go_to_comm;
  in_force = d;
}

ModuleParams Mission::Impl::readBack() const {
  ModuleParams p;
  p.navigator = nav->params();
  p.mapper = mapper->params();
  p.scan_matcher = matcher.params();
  p.elevation = elevation.params();
  p.explorer = explorer->params();
  p.victims = victims.params();
  p.go_to_comm = go_to_comm;
  return p;
}

void Mission::Impl::perceive(const sim::StepOutput& out) {
  if (!sim->alive()) return;  // the mission ended
  if (out.scan.ranges_m.empty()) {
    // No scan (a laser dropout): dead reckoning through the last correction, nothing mapped.
    pose = robot::compose(matcher.correction(), sim->odometryPose());
  } else {
    {
      ScopedTimer timer(prof.scan_match_s);
      pose = matcher.update(out.scan, sim->odometryPose()).pose;
    }
    ScopedTimer timer(prof.mapping_s);
    mapper->integrate(out.scan, pose);
  }
  ScopedTimer elevation_timer(prof.elevation_s);
  // The simulator hands the tilted sweep and detections in its own (true) frame; re-express
  // them through the sensor's frame in the robot's estimated frame, as a robot would.
  robot::TiltedScanCloud cloud;
  const ToEstimate toEstimate = this->toEstimate();
  const robot::Waypoint o = toEstimate(out.tilted.sensor_origin.x_m, out.tilted.sensor_origin.y_m);
  cloud.sensor_origin = {o.x_m, o.y_m, out.tilted.sensor_origin.z_m};
  cloud.hits.reserve(out.tilted.hits.size());
  for (const auto& h : out.tilted.hits) {
    const robot::Waypoint w = toEstimate(h.x_m, h.y_m);
    cloud.hits.push_back({w.x_m, w.y_m, h.z_m});
  }
  for (const auto& h : out.tilted.no_returns) {
    const robot::Waypoint w = toEstimate(h.x_m, h.y_m);
    cloud.no_returns.push_back({w.x_m, w.y_m, h.z_m});
  }
  const bool swept = !out.tilted.hits.empty() || !out.tilted.no_returns.empty();  // else a dropout
  if (swept && elevation.integrate(cloud))
    elevation.detectAhead(pose, out.tilted.sensor_origin.z_m);
  elevation_timer.stop();
  if (out.victim_sensor_ran && !out.detections.empty()) {
    std::vector<sim::VictimDetection> ds = out.detections;
    for (auto& d : ds) {
      const robot::Waypoint w = toEstimate(d.x_m, d.y_m);
      d.x_m = w.x_m;
      d.y_m = w.y_m;
    }
    victims.addDetections(ds);
  }
}

void Mission::Impl::setGoal(GoalKind kind, const robot::Waypoint& w, double t_s) {
  if (goal_kind == kind && goal && std::hypot(goal->x_m - w.x_m, goal->y_m - w.y_m) < 1e-9) return;
  goal_kind = kind;
  goal = w;
  goal_best_distance_m = std::hypot(w.x_m - pose.x_m, w.y_m - pose.y_m);
  goal_progress_s = t_s;
  nav->setGoal(w);
}

robot::VelocityCommand Mission::Impl::control(double t_s, bool explore_tick) {
  // The navigator's last status counts only if it was updated in the previous step (not during
  // the back-up manoeuvre, not since a cancel).
  const robot::NavStatus last = nav->lastOutput().status;
  const bool failed = nav_fresh && last == robot::NavStatus::PlanFailed;
  const bool reached = nav_fresh && last == robot::NavStatus::GoalReached;
  nav_fresh = false;
  std::optional<robot::Waypoint> vm_goal;
  {
    ScopedTimer timer(prof.victims_s);
    vm_goal = victims.update(t_s, pose, goal_kind == GoalKind::Victim && failed,
                             [this](int id) { return sim->takePhoto(id); });
  }
  bool comm = false;
  if (go_to_comm && !apriori->commPoints().empty()) {
    const auto& cps = apriori->commPoints();
    const auto best = std::min_element(cps.begin(), cps.end(), [&](const auto& a, const auto& b) {
      return std::hypot(a.x_m - pose.x_m, a.y_m - pose.y_m) <
             std::hypot(b.x_m - pose.x_m, b.y_m - pose.y_m);
    });
    comm = true;
    if (std::hypot(best->x_m - pose.x_m, best->y_m - pose.y_m) > kCommReachedM) {
      setGoal(GoalKind::Comm, {best->x_m, best->y_m}, t_s);
    } else if (goal_kind == GoalKind::Comm) {
      nav->cancel();
      goal.reset();
    }
  }
  if (!comm && vm_goal) {
    setGoal(GoalKind::Victim, *vm_goal, t_s);
  } else if (!comm) {
    if (goal_kind != GoalKind::Frontier) {  // back from a victim or the comm point
      if (goal_kind != GoalKind::None) nav->cancel();
      goal_kind = GoalKind::None;
      goal.reset();
      explore_now = true;
    }
    if (goal_kind == GoalKind::Frontier && failed) {
      const robot::PlanStatus why = nav->lastOutput().plan_status;
      if (why == robot::PlanStatus::StartInCollision || why == robot::PlanStatus::StartOffMap)
        unstick_until_s = t_s + kUnstickS;  // the robot's own spot is the problem, not the frontier
      else
        explorer->blacklist(goal_frontier);
      nav->cancel();
      goal_kind = GoalKind::None;
      goal.reset();
      // the next choice waits for the next explore tick: a failed plan can cost 0.5 s of CPU
    }
    if (goal_kind == GoalKind::Frontier && goal) {
      const double d = std::hypot(goal->x_m - pose.x_m, goal->y_m - pose.y_m);
      if (d < goal_best_distance_m - kProgressM) {
        goal_best_distance_m = d;
        goal_progress_s = t_s;
      } else if (t_s - goal_progress_s > kProgressTimeoutS) {
        ++prof.frontiers_timed_out;
        explorer->blacklist(goal_frontier);
        nav->cancel();
        goal_kind = GoalKind::None;
        goal.reset();
        explore_now = true;
      }
    }
    if (goal_kind == GoalKind::Frontier && reached) {
      // Reached and still a frontier (e.g. behind the robot, in the laser's blind sector):
      // never chosen again, so the explorer moves on.
      explorer->blacklist(goal_frontier);
      explore_now = true;
    }
    if (explore_tick || explore_now) {
      const bool explore_now_forced = explore_now;
      ScopedTimer timer(prof.frontiers_s);
      const auto& r = explorer->update(mapper->grid(), pose.x_m, pose.y_m, &mapper->exploredBox());
      ++prof.frontier_updates;
      timer.stop();
      explore_now = false;
      // Hysteresis: keep driving to the frontier chosen before while it is still there (every
      // new goal is a new plan); a new weighting applies to the next choice.
      const bool keep =
          goal_kind == GoalKind::Frontier && !explore_now_forced &&
          std::any_of(r.frontiers.begin(), r.frontiers.end(), [&](const robot::Frontier& f) {
            return f.id == goal_frontier && !f.invalidated && !f.blacklisted;
          });
      if (!keep && explorer->params().expl_enabled && r.goal) {
        const robot::Frontier& f = r.frontiers[*r.goal];
        goal_frontier = f.id;
        setGoal(GoalKind::Frontier, {f.goal_x_m, f.goal_y_m}, t_s);
      } else if (!keep && explorer->params().expl_enabled && !r.frontiers.empty() &&
                 t_s - blacklist_cleared_s >= kBlacklistRetryS) {
        // Every frontier left failed once: the map has changed since, try them again.
        explorer->clearBlacklist();
        blacklist_cleared_s = t_s;
        explore_now = true;
      }
    }
  }
  if (t_s < unstick_until_s) {
    // The planners refuse to start inside an obstacle of the robot's map: back up, then turn.
    const bool back = unstick_until_s - t_s > kUnstickS / 2;
    return back ? robot::VelocityCommand{-0.15, 0.0} : robot::VelocityCommand{0.0, 0.6};
  }
  robot::CriticalQuery critical = [this](double x, double y) { return elevation.isCritical(x, y); };
  nav_fresh = true;
  ScopedTimer timer(prof.navigation_s);
  const robot::NavigatorOutput& out = nav->update(pose, t_s, mapper->grid(), critical);
  // The navigator's failure recovery clears the robot's transient obstacles (only while the
  // mapper runs: a frozen map would stay cleared).
  if (out.clear_around_m > 0.0 && mapper->params().map_enabled)
    mapper->clearAround(pose.x_m, pose.y_m, out.clear_around_m);
  return out.command;
}

context::SnapshotPtr Mission::Impl::snapshot(double t_s) {
  SInputs in;
  in.time_s = t_s;
  in.robot_pose = {pose.x_m, pose.y_m, pose.yaw_rad};
  in.battery_level = sim->battery();
  for (const auto& w : nav->remainingPath()) in.plan.push_back({w.x_m, w.y_m});
  in.detections = victims.detections();
  in.current_victim = victims.currentVictim();
  const auto& e = elevation.detections();
  in.elevation = {e.small_ramp, e.big_ramp, e.hole_ahead};
  std::vector<const robot::Frontier*> fs;
  for (const auto& f : explorer->result().frontiers)
    if (!f.blacklisted) fs.push_back(&f);
  if (fs.size() > kMaxSnapshotFrontiers) {
    std::stable_sort(fs.begin(), fs.end(),
                     [](auto* a, auto* b) { return a->path_distance_m < b->path_distance_m; });
    fs.resize(kMaxSnapshotFrontiers);
    std::sort(fs.begin(), fs.end(), [](auto* a, auto* b) { return a->id < b->id; });
  }
  std::set<std::pair<double, double>> critical;
  for (const auto& c : elevation.criticalNear(pose.x_m, pose.y_m, kCriticalNearRobotM))
    critical.insert(c);
  for (const auto* f : fs) {
    in.frontiers.push_back({static_cast<int>(f->id), {f->centroid_x_m, f->centroid_y_m}});
    for (const auto& c :
         elevation.criticalNear(f->centroid_x_m, f->centroid_y_m, context::kCriticalRadiusM))
      critical.insert(c);
  }
  for (const auto& [x, y] : critical) in.critical.push_back({x, y});
  return builder->build(in);
}

void Mission::Impl::track() {
  auto add = [](std::vector<MapPoint>& line, double x, double y) {
    if (line.empty() || std::hypot(line.back().x_m - x, line.back().y_m - y) >= kTrajectoryStepM)
      line.push_back({x, y});
  };
  add(trajectory, pose.x_m, pose.y_m);
  const auto truth = sim->truePose();
  add(true_trajectory, truth.x_m, truth.y_m);
  if (stall_points.size() < sim->stalls().size()) stall_points.push_back({truth.x_m, truth.y_m});
}

void Mission::Impl::drawPictures(const MissionSummary& sum,
                                 std::vector<std::string>& warnings) const {
  try {
    MapPicture pic;
    pic.robot_map = &mapper->grid();
    pic.apriori = apriori.get();
    pic.true_walls = &world->walls();
    pic.trajectory = trajectory;
    pic.true_trajectory = true_trajectory;
    for (const auto& f : explorer->result().frontiers)
      if (!f.blacklisted) pic.frontier_goals.push_back({f.goal_x_m, f.goal_y_m});
    const auto& photographed = victims.photographedIds();
    for (const auto& v : world->victims())
      (photographed.count(v.id) ? pic.victims_found : pic.victims_missed).push_back({v.x_m, v.y_m});
    for (const auto& d : victims.detections()) pic.detections.push_back({d.pos.x_m, d.pos.y_m});
    pic.stalls = stall_points;
    const auto truth = sim->truePose();
    pic.end = {truth.x_m, truth.y_m};
    pic.ended_fatally = !sim->alive();
    double range = 0.0;
    for (const auto& c : world->commStations()) range = std::max(range, c.range_m);
    pic.comm_range_m = range;
    char title[256];
    std::snprintf(title, sizeof title, "%s, seed %llu: %.0f m2 explored, %zu victims, %s at %.0f s",
                  opt.rules_file.filename().string().c_str(),
                  static_cast<unsigned long long>(opt.seed), sum.explored_final_m2,
                  sum.victims_photographed, sum.fate.c_str(), sum.end_time_s);
    pic.title = title;
    writeMapPicture(pic, opt.out_dir / "map.png");
  } catch (const std::exception& e) {
    warnings.push_back(std::string("map.png: ") + e.what());
  }
  try {
    TimelineMarks marks;
    for (const auto& st : sim->stalls()) marks.stall_onsets_s.push_back(st.start_s);
    marks.end_time_s = sum.end_time_s;
    marks.title = "parameters over time: " + opt.rules_file.filename().string() + ", seed " +
                  std::to_string(opt.seed);
    writeParameterTimeline(opt.out_dir / "decisions.jsonl", opt.out_dir / "timeline.png", marks);
  } catch (const std::exception& e) {
    warnings.push_back(std::string("timeline.png: ") + e.what());
  }
}

Mission::Mission(const context::PrologRuntime& runtime, MissionOptions options)
    : impl_(std::make_unique<Impl>(runtime, std::move(options))) {
  impl_->load();
}

Mission::~Mission() = default;

void Mission::onCycle(std::function<void(const CycleRecord&)> callback) {
  impl_->on_cycle = std::move(callback);
}

void Mission::onStep(std::function<void(const StepRecord&)> callback) {
  impl_->on_step = std::move(callback);
}

const LiveContextSource& Mission::contextSource() const { return *impl_->source; }

void Mission::onReload(std::function<void(const ReloadRecord&)> callback) {
  impl_->on_reload = std::move(callback);
}

void Mission::attach(MissionControl& control) {
  impl_->live_control = &control;
  control.bind(impl_->source.get(), &impl_->reasoner,
               impl_->opt.out_dir.empty() ? fs::path() : impl_->opt.out_dir / "decisions.jsonl",
               impl_->opt.threaded_context ? "threaded" : "stepped");
}

const context::Reasoner& Mission::reasoner() const { return impl_->reasoner; }

MissionSummary Mission::run() {
  Impl& m = *impl_;
  if (m.ran) throw LogicError("Mission::run: a mission runs once");
  m.ran = true;
  const auto wall_start = std::chrono::steady_clock::now();
  std::ofstream jsonl, changes;
  context::SnapshotJsonWriter snapshot_writer;  // used where jsonl is written
  if (!m.opt.out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(m.opt.out_dir, ec);
    jsonl.open(m.opt.out_dir / "snapshots.jsonl", std::ios::trunc);
    changes.open(m.opt.out_dir / "decisions.jsonl", std::ios::trunc);
    if (ec || !jsonl || !changes)
      throw InputError(m.opt.out_dir.string(), 0, "cannot write the output folder");
  }
  std::ostream* changes_out = changes.is_open() ? &changes : nullptr;
  std::set<int> reported;

  MissionSummary sum;
  sum.seed = m.opt.seed;
  sum.rules = m.opt.rules_file.string();
  sum.world = m.opt.world_dir.string();
  sum.duration_s = m.opt.duration_s;
  sum.hazard_scale = m.opt.hazard_scale;
  sum.sim_overrides = m.opt.sim_overrides;
  sum.robot_overrides = m.opt.robot_overrides;
  sum.provenance_json = m.opt.provenance_json;

  const double dt = m.opt.s_step_s;
  const long steps = std::lround(m.opt.duration_s / dt);
  const long cycle_every = std::max(1L, std::lround(m.opt.context_period_s / dt));
  // A parked or stopped mission still tells its control it ended (waiters are released).
  struct EndNotice {
    MissionControl* control;
    ~EndNotice() {
      if (control) control->ended();
    }
  } end_notice{m.live_control};

  // One context cycle on a snapshot: hot reload, R, the two logs. `before` is what the
  // previous cycle decided (for the change lines). Stepped: on this thread; threaded: on the
  // context thread, which alone then touches the logs, the watcher and these counters.
  auto cycleOn = [&](const context::SnapshotPtr& snap, const context::Decisions& before,
                     double& reasoning_s, double& logging_s) {
    bool reload_ok = false;
    if (m.pollReload(snap->time_s, changes_out, reload_ok)) {
      ++sum.reloads;
      if (!reload_ok) ++sum.failed_reloads;
    }
    ScopedTimer reasoning_timer(reasoning_s);
    const context::CycleResult r = m.reasoner.cycle(*snap, context::EvalOptions{false, true, true});
    reasoning_timer.stop();
    ++sum.cycles;
    if (!r.ok) ++sum.failed_cycles;
    ScopedTimer logging_timer(logging_s);
    if (jsonl.is_open())
      jsonl << cycleRecordJson(*snap, r.decisions, snapshot_writer) << std::endl;  // flushed
    sum.parameter_changes += logChanges(changes_out, before, r.decisions, r.ok, r.error);
    logging_timer.stop();
    return CycleRecord{snap, r.decisions, r.ok, r.error, {}, {}};
  };
  // Live mode: the context loop on its own thread (docs/mission.md, "Timing").
  double worker_reasoning_s = 0.0, worker_logging_s = 0.0;
  context::Decisions worker_before = m.in_force;
  std::unique_ptr<ContextWorker<CycleRecord>> worker;
  if (m.opt.threaded_context)
    worker = std::make_unique<ContextWorker<CycleRecord>>([&](const context::SnapshotPtr& snap) {
      CycleRecord r;
      try {
        r = cycleOn(snap, worker_before, worker_reasoning_s, worker_logging_s);
      } catch (const std::exception& e) {  // never out of the thread: a failed cycle instead
        r = CycleRecord{snap, worker_before, false, e.what(), {}, {}};
      }
      worker_before = r.decisions;
      return r;
    });

  std::optional<CycleRecord> pending;
  auto applyPending = [&] {
    if (!pending) return;
    m.apply(pending->decisions);
    pending->applied = m.readBack();
    if (m.live_control) m.live_control->applied(pending->snapshot, pending->decisions);
    if (m.on_cycle) m.on_cycle(*pending);
    pending.reset();
  };
  robot::VelocityCommand cmd;
  double t = 0.0;
  double parked_s = 0.0;  // wall time spent parked: the pacing skips it
  bool stop = false;
  long k = 0;
  for (;; ++k) {
    if (k > 0) {
      if (worker)
        if (auto done = worker->take()) {
          pending = std::move(done);
          pending->metrics = m.metrics();  // threaded: when the cycle is taken, on this thread
        }
      applyPending();  // decisions of the snapshot at t - dt (threaded: the latest ready) now
      if (m.live_control && (k - 1) % cycle_every == 0 && m.live_control->parkNow()) {
        // Parked right after the cycle at t: its decisions in force (threaded: wait for them).
        if (worker) {
          worker->drain();
          if (auto done = worker->take()) {
            pending = std::move(done);
            pending->metrics = m.metrics();  // threaded: when the cycle is taken, on this thread
          }
          applyPending();
        }
        parked_s += m.live_control->park(t);
      }
      if (m.live_control && m.live_control->stopRequested()) stop = true;
      ScopedTimer sim_timer(m.prof.sim_s);
      const sim::StepOutput& out = m.sim->step({cmd.v_mps, cmd.omega_radps});
      sim_timer.stop();
      // The simulator's clock accumulates dt; the mission's is k / steps-per-second, exact at
      // every whole second (the context cycles' times).
      t = static_cast<double>(k) * dt;
      if (std::abs(1.0 / dt - std::round(1.0 / dt)) < 1e-9)
        t = static_cast<double>(k) / std::round(1.0 / dt);
      (void)out.time_s;
      m.perceive(out);
      m.track();
      if (m.on_step) {
        const auto& truth = m.sim->truePose();
        m.on_step(StepRecord{t, truth.x_m, truth.y_m, truth.yaw_rad, m.pose.x_m, m.pose.y_m,
                             m.mapper->exploredAreaM2(), m.sim->alive()});
      }
      if (m.opt.realtime > 0.0)  // pacing only: nothing the mission computes depends on it
        std::this_thread::sleep_until(
            wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(parked_s + t / m.opt.realtime)));
      for (int c : kCheckpoints)
        if (k == std::lround(c / dt)) sum.explored_m2[c] = m.mapper->exploredAreaM2();
      if (m.sim->inComm())
        reported.insert(m.victims.photographedIds().begin(), m.victims.photographedIds().end());
    }
    if (k % std::max(1L, std::lround(kTimelinePeriodS / dt)) == 0)
      sum.explored_timeline.emplace_back(t, m.mapper->exploredAreaM2());
    const bool alive = m.sim->alive();
    const bool cycle_now = k % cycle_every == 0;
    if (alive) cmd = m.control(t, cycle_now);
    m.builder->observeStall(t,
                            m.nav_fresh && m.nav->lastOutput().status == robot::NavStatus::Stalled);
    if (cycle_now || !alive || k >= steps || stop) {
      ScopedTimer snapshot_timer(m.prof.snapshot_s);
      context::SnapshotPtr snap = m.snapshot(t);
      m.source->publish(snap);
      snapshot_timer.stop();
      if (worker)
        worker->post(std::move(snap));  // never waits for R
      else {
        pending = cycleOn(snap, m.in_force, m.prof.reasoning_s, m.prof.logging_s);
        pending->metrics = m.metrics();
      }
    }
    if (!alive || k >= steps || stop) break;
  }
  if (worker) {
    worker->finish();  // the last snapshot's cycle, then the thread ends
    if (auto done = worker->take()) {
      pending = std::move(done);
      pending->metrics = m.metrics();  // threaded: when the cycle is taken, on this thread
    }
    sum.skipped_cycles = worker->skipped();
    m.prof.reasoning_s += worker_reasoning_s;
    m.prof.logging_s += worker_logging_s;
  }
  applyPending();

  sum.end_time_s = t;
  sum.explored_final_m2 = m.mapper->exploredAreaM2();
  for (int c : kCheckpoints)
    if (c <= m.opt.duration_s + 1e-9 && !sum.explored_m2.contains(c))
      sum.explored_m2[c] = sum.explored_final_m2;
  if (sum.explored_timeline.empty() || sum.explored_timeline.back().first < t)
    sum.explored_timeline.emplace_back(t, sum.explored_final_m2);
  sum.victims_detected = m.victims.confirmedCount();
  sum.victims_photographed = m.victims.victimsPhotographed();
  sum.victims_reported = reported.size();
  sum.victims_confirmed = sum.victims_detected;
  sum.photos_taken = m.victims.photosTaken();
  sum.alive = m.sim->alive();
  sum.fate = fateName(m.sim->fate());
  sum.time_to_live_s = m.sim->timeToLive().value_or(t);
  sum.stalled = m.sim->fate() == sim::Fate::kStallTimeout;
  sum.stalls = m.sim->stalls().size();
  sum.distance_m = m.sim->distanceTravelled();
  sum.battery = m.sim->battery();
  sum.profile = m.prof;
  sum.profile.plans = m.nav->stats().plans;
  sum.profile.plans_failed = m.nav->stats().plans_failed;
  sum.profile.plan_iterations = m.nav->stats().iterations;
  sum.profile.recoveries = m.nav->stats().recoveries;
  for (std::size_t i = 0; i < m.nav->stats().by_status.size(); ++i)
    if (m.nav->stats().by_status[i] > 0)
      sum.profile.plans_by_status[std::string(robot::toString(static_cast<robot::PlanStatus>(i)))] =
          m.nav->stats().by_status[i];
  if (!m.opt.out_dir.empty()) {
    changes.close();  // complete before the timeline reads it
    ScopedTimer timer(sum.pictures_s);
    m.drawPictures(sum, sum.warnings);
  }
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (!m.opt.out_dir.empty()) {
    // Written beside and renamed: summary.json marks a finished mission (an experiment's resume
    // skips it), so it never exists half-written, even if the process is killed meanwhile.
    const std::filesystem::path file = m.opt.out_dir / "summary.json";
    std::filesystem::path tmp = file;
    tmp += ".tmp";
    {
      std::ofstream s(tmp, std::ios::trunc);
      s << sum.toJson() << "\n";
      s.flush();
      if (!s) throw InputError(file.string(), 0, "cannot write the summary");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, file, ec);
    if (ec) throw InputError(file.string(), 0, "cannot write the summary: " + ec.message());
  }
  return sum;
}

}  // namespace ctxsar::mission
