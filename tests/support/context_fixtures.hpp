#pragma once
// Shared by ctxsar_bench and the equivalence test: varied snapshots on the example map, and
// the decisions of prolog/rules/context.pl written by hand in C++ (the floor that systems with
// "hard-coded context" get). The test keeps the two in agreement.

#include <ctxsar/context/decisions.hpp>
#include <ctxsar/context/snapshot.hpp>

#include <map>
#include <random>
#include <string>
#include <vector>

namespace ctxsar::testing {

/// Snapshots spread over the example map (40 m x 20 m: every zone, the unknown band), with
/// stalls, hazards, batteries, plans, victims and `frontiers` frontiers, from a seeded generator.
inline std::vector<context::ContextSnapshot> variedSnapshots(std::shared_ptr<const world::AprioriMap> map,
                                                             int count, int frontiers, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.5, 39.5), uy(0.5, 19.5), u01(0.0, 1.0);
  std::vector<context::ContextSnapshot> out;
  for (int i = 0; i < count; ++i) {
    context::ContextSnapshot s;
    s.time_s = 100.0 + i;
    s.map = map;
    s.map_path = map ? map->source().string() : "";
    s.robot_pose = {ux(rng), uy(rng), 0.0};
    s.battery = {{s.time_s - 10, 0.5 + 0.5 * u01(rng)}, {s.time_s, u01(rng)}};
    double r = u01(rng);
    if (r < 0.15) s.stalls = {{s.time_s - 2.0, std::nullopt}};        // stalled now
    else if (r < 0.3) s.stalls = {{s.time_s - 8.0, s.time_s - 3.0}};  // just escaped
    s.elevation.small_ramp = u01(rng) < 0.1;
    s.elevation.big_ramp = u01(rng) < 0.05;
    s.elevation.hole_ahead = u01(rng) < 0.05;
    if (u01(rng) < 0.8) s.plan = {{ux(rng), uy(rng)}, {ux(rng), uy(rng)}};
    if (u01(rng) < 0.5) {
      s.detections = {{1, {ux(rng), uy(rng)}, 1.5 * u01(rng)}, {2, {ux(rng), uy(rng)}, 0.0}};
      s.current_victim = 1;
    }
    for (int c = 0; c < 3; ++c) s.critical.push_back({ux(rng), uy(rng)});
    for (int f = 0; f < frontiers; ++f) s.frontiers.push_back({f, {ux(rng), uy(rng)}});
    out.push_back(std::move(s));
  }
  return out;
}

/// prolog/rules/context.pl, by hand: symbol per parameter name, and per frontier id the value of
/// invalidate_frontier.
struct HardcodedDecisions {
  std::map<std::string, std::string> params;
  std::map<int, std::string> invalidate_frontier;
};

inline HardcodedDecisions hardcodedContext(const context::ContextSnapshot& s) {
  using world::Mobility;
  using world::VictimDifficulty;
  auto mobAt = [&](double x, double y) { return s.map ? s.map->mobilityAt(x, y) : Mobility::Unknown; };
  auto vicAt = [&](double x, double y) { return s.map ? s.map->victimsAt(x, y) : VictimDifficulty::Unknown; };
  const double t = s.time_s;
  const Mobility mob = mobAt(s.robot_pose.x_m, s.robot_pose.y_m);
  const VictimDifficulty vic = vicAt(s.robot_pose.x_m, s.robot_pose.y_m);
  const bool stalled = s.stalledAt(t);
  const bool hard_hard = mob == Mobility::Hard && vic == VictimDifficulty::Hard;
  const bool easy_easy = mob == Mobility::Easy && vic == VictimDifficulty::Easy;
  const bool next_hard = !s.plan.empty() && mobAt(s.plan[0].x_m, s.plan[0].y_m) == Mobility::Hard;
  const bool next_easy = !s.plan.empty() && mobAt(s.plan[0].x_m, s.plan[0].y_m) == Mobility::Easy;
  const context::Detection* victim = s.current_victim ? s.detection(*s.current_victim) : nullptr;
  const auto& el = s.elevation;
  auto battery = s.batteryAt(t);

  HardcodedDecisions d;
  auto& p = d.params;
  p["motion_planner"] = (stalled || el.hole_ahead || el.big_ramp || mob == Mobility::Hard) ? "finePlanner"
                                                                                          : "coarsePlanner";
  if (stalled || el.hole_ahead || el.big_ramp || next_hard || mob == Mobility::Hard) p["max_speed"] = "lowSpeed";
  else if (el.small_ramp || s.stalledAt(t - 5)) p["max_speed"] = "mediumSpeed";
  else if (easy_easy || next_easy) p["max_speed"] = "highSpeed";
  else p["max_speed"] = "mediumSpeed";
  p["max_jog"] = (stalled || el.hole_ahead || mob == Mobility::Hard) ? "lowJog" : easy_easy ? "highJog" : "mediumJog";
  p["go_to_comm"] = battery && *battery < 0.2 ? "true" : "false";
  p["map_enabled"] = hard_hard ? "false" : "true";
  p["scan_match"] = hard_hard ? "off" : "on";
  p["elevation_mapper"] = "on";
  p["expl_enabled"] = stalled ? "false" : "true";
  static const char* kMob[3][3] = {{"lowMobWeight", "highMobWeight", "highMobWeight"},
                                   {"lowMobWeight", "highMobWeight", "highMobWeight"},
                                   {"highMobWeight", "highMobWeight", "highMobWeight"}};
  static const char* kVict[3][3] = {{"highVictWeight", "highVictWeight", "medVictWeight"},
                                    {"medVictWeight", "medVictWeight", "lowVictWeight"},
                                    {"lowVictWeight", "nullVictWeight", "nullVictWeight"}};
  if (mob != Mobility::Unknown && vic != VictimDifficulty::Unknown) {
    p["mob_weight"] = kMob[static_cast<int>(mob)][static_cast<int>(vic)];
    p["vict_weight"] = kVict[static_cast<int>(mob)][static_cast<int>(vic)];
  } else {
    p["mob_weight"] = "highMobWeight";
    p["vict_weight"] = "medVictWeight";
  }
  p["dist_weight"] = hard_hard ? "lowDistWeight" : "highDistWeight";
  bool victim_hard_zone = victim && vicAt(victim->pos.x_m, victim->pos.y_m) == VictimDifficulty::Hard;
  p["multi_photo"] = (victim_hard_zone || hard_hard) ? "on" : "off";
  p["take_snapshot"] = s.current_victim && next_hard ? "true" : "false";
  bool elevated = victim && victim->z_m > 0.5;
  bool victim_in_hard = victim && mob != Mobility::Hard && mobAt(victim->pos.x_m, victim->pos.y_m) == Mobility::Hard;
  p["increase_snap_distance"] = elevated || victim_in_hard ? "true" : "false";
  for (const auto& f : s.frontiers) {
    bool critical = false;
    for (const auto& c : s.critical)
      critical = critical || std::hypot(c.x_m - f.pos.x_m, c.y_m - f.pos.y_m) <= context::kCriticalRadiusM;
    d.invalidate_frontier[f.id] = (mobAt(f.pos.x_m, f.pos.y_m) == Mobility::Hard || critical) ? "true" : "false";
  }
  return d;
}

}  // namespace ctxsar::testing
