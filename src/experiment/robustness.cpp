// The robustness study: the experiment at the documented constants and at each constant × F and
// / F, the flagged ones confirmed (docs/experiments.md, "Robustness to every constant").

#include <ctxsar/experiment/robustness.hpp>

#include <ctxsar/core/error.hpp>
#include <ctxsar/core/number_text.hpp>
#include <ctxsar/experiment/figures.hpp>
#include <ctxsar/sim/sim_options_text.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

namespace ctxsar::experiment {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string num(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
std::string pct(const std::optional<double>& v) {
  return v ? num(100.0 * *v, 1) + " %" : std::string("n/a");
}

/// The result of one finished experiment.
RobustnessResult resultOf(const RobustnessSetting& s, const ExperimentData& d) {
  RobustnessResult r;
  r.setting = s;
  const json p = pairedJson(d);
  r.pairs = p.value("pairs", 0);
  if (!p.contains("outcomes")) return r;
  for (const json& o : p["outcomes"]) {
    if (o.value("role", "") == "primary" && o.contains("relative_effect")) {
      r.area_effect = o["relative_effect"]["estimate"].get<double>();
      r.area_low = o["relative_effect"]["low"].get<double>();
      r.area_high = o["relative_effect"]["high"].get<double>();
    }
    if (o.value("name", "") == "time_to_live_s" && o.contains("paired_t")) {
      r.ttl_diff = o["paired_t"]["mean_diff"].get<double>();
      r.ttl_low = o["paired_t"]["ci_low"].get<double>();
      r.ttl_high = o["paired_t"]["ci_high"].get<double>();
    }
  }
  return r;
}

/// Flipped sign, or below half of the documented effect (docs/experiments.md).
bool flags(const RobustnessResult& r, const RobustnessResult& documented) {
  if (!r.area_effect || !documented.area_effect) return false;
  const double e = *r.area_effect, e0 = *documented.area_effect;
  if (e0 == 0.0) return e != 0.0;
  return (e > 0.0) != (e0 > 0.0) || e / e0 < 0.5;
}

std::string csvOf(const std::vector<RobustnessResult>& rows, const std::string& phase) {
  std::ostringstream o;
  for (const RobustnessResult& r : rows) {
    const auto opt = [](const std::optional<double>& v, int d) { return v ? num(*v, d) : ""; };
    o << phase << "," << r.setting.id << "," << r.setting.key << "," << r.setting.direction << ","
      << shortestNumber(r.setting.documented) << "," << shortestNumber(r.setting.value) << ","
      << r.pairs << "," << opt(r.area_effect, 4) << "," << opt(r.area_low, 4) << ","
      << opt(r.area_high, 4) << "," << opt(r.ttl_diff, 1) << "," << opt(r.ttl_low, 1) << ","
      << opt(r.ttl_high, 1) << "," << (r.flagged ? "true" : "false") << "\n";
  }
  return o.str();
}

void writeText(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary);
    o << text;
    if (!o) throw InputError(tmp.string(), 0, "cannot write");
  }
  fs::rename(tmp, path);
}

}  // namespace

const std::vector<RobustnessConstant>& robustnessConstants() {
  using enum RobustnessScale;
  static const std::vector<RobustnessConstant> constants = {
      {"track_width_m", "hazard", kRatio},
      {"wheelbase_m", "hazard", kRatio},
      {"com_height_m", "hazard", kRatio},
      {"body_gyration_m", "hazard", kRatio},
      {"slip_max_fraction", "hazard", kOdds},
      {"stall_rate_per_s", "hazard", kRatio},
      {"stall_speed_exponent", "hazard", kRatio},
      {"stall_slope_weight", "hazard", kRatio},
      {"big_ramp_slope_rad", "hazard", kRatio},
      {"escape_rate_per_s", "hazard", kRatio},
      {"escape_speed_scale_mps", "hazard", kRatio},
      {"escape_variety_floor", "hazard", kOdds},
      {"escape_variety_tau_s", "hazard", kRatio},
      {"escape_dv_ref_mps", "hazard", kRatio},
      {"escape_domega_ref_radps", "hazard", kRatio},
      {"escape_min_v_mps", "hazard", kRatio},
      {"escape_min_omega_radps", "hazard", kRatio},
      {"victim_period_s", "victim sensor", kRatio},
      {"victim_range_m", "victim sensor", kRatio},
      {"victim_fov_rad", "victim sensor", kRatio},
      {"victim_detect_max_prob", "victim sensor", kOdds},
      {"victim_pos_noise_std_m", "victim sensor", kRatio},
      {"victim_z_noise_std_m", "victim sensor", kRatio},
      {"false_positive_base_per_run", "victim sensor", kRatio},
      {"false_positive_clutter_per_run", "victim sensor", kRatio},
      {"false_positive_max_z_m", "victim sensor", kRatio},
      {"photo.max_success", "photo", kOdds},
      {"photo.camera_height_m", "photo", kRatio},
      {"photo.vertical_half_fov_rad", "photo", kRatio},
      {"photo.elevation_falloff_rad", "photo", kRatio},
      {"photo.half_resolution_range_m", "photo", kRatio},
      {"photo.resolution_exponent", "photo", kRatio},
      {"photo_max_range_m", "photo", kRatio},
      {"viewpoint_separation_rad", "photo", kRatio},
      {"battery_idle_per_s", "battery", kRatio},
      {"battery_per_m", "battery", kRatio},
      {"battery_rough_factor", "battery", kRatio},
  };
  return constants;
}

const std::vector<std::pair<std::string, std::string>>& robustnessLeftOut() {
  static const std::vector<std::pair<std::string, std::string>> left_out = {
      {"stall_unsolvable_after_s", "a definition: the brief's 60 s that make a stall unsolvable"},
      {"stall_ref_speed_mps", "a unit: the speed at which stall_rate_per_s is stated"},
      {"hole_depth_m",
       "the world's geometry, seen only by the tilted laser: a hole is fatal at any depth"},
      {"clutter_samples", "a computation: how finely the victim sensor's clutter is sampled"},
      {"robot_radius_m",
       "the footprint the navigator plans for: another robot, not another constant"},
      {"tilt_rough_std_rad",
       "the rubble's rocking corrupts the lasers only (roll-over leaves it out)"},
      {"tilt_speed_floor",
       "the rubble's rocking corrupts the lasers only (roll-over leaves it out)"},
  };
  return left_out;
}

double robustnessScaled(double value, double factor, RobustnessScale scale) {
  if (scale == RobustnessScale::kRatio || !(value > 0.0 && value < 1.0)) return value * factor;
  const double odds = value / (1.0 - value) * factor;
  return odds / (1.0 + odds);
}

std::vector<RobustnessSetting> robustnessSettings(const RobustnessOptions& o) {
  if (!(o.factor > 1.0) || !std::isfinite(o.factor))
    throw InputError("", 0, "--factor must be a number above 1 (2: each constant x 2 and / 2)");
  std::set<std::string> only(o.only.begin(), o.only.end());
  for (const std::string& key : only) {
    const auto& all = robustnessConstants();
    if (std::any_of(all.begin(), all.end(), [&](const auto& c) { return c.key == key; })) continue;
    for (const auto& [left, why] : robustnessLeftOut())
      if (left == key)
        throw InputError("", 0, "--only " + key + " is left out of the study: " + why);
    throw InputError("", 0,
                     "--only " + key +
                         " is not a constant of the study (its keys: ctxsar "
                         "experiment robustness --dry-run lists them)");
  }
  sim::SimOptions documented;
  std::vector<RobustnessSetting> settings{{"documented", "", "", 0.0, 0.0}};
  const std::string f = shortestNumber(o.factor);
  for (const RobustnessConstant& c : robustnessConstants()) {
    if (!only.empty() && !only.contains(c.key)) continue;
    const double v = sim::simOptionValue(documented, c.key);
    settings.push_back({c.key + ".x" + f, c.key, "x", robustnessScaled(v, o.factor, c.scale), v});
    settings.push_back(
        {c.key + ".div" + f, c.key, "/", robustnessScaled(v, 1.0 / o.factor, c.scale), v});
  }
  return settings;
}

RobustnessReport runRobustness(const RobustnessOptions& o, const std::atomic<bool>& stop,
                               const std::function<void(const std::string&)>& on_progress) {
  const std::vector<RobustnessSetting> settings = robustnessSettings(o);
  const fs::path out = o.campaign.out_dir;
  RobustnessReport report;
  // Every value is checked before anything runs (a scaled value outside its range is bad input).
  for (const RobustnessSetting& s : settings) {
    if (s.key.empty()) continue;
    sim::SimOverrides ov = o.campaign.sim_overrides;
    ov[s.key] = s.value;
    sim::SimOptions check;
    sim::applySimOverrides(ov, check);
  }
  const auto runOne = [&](const RobustnessSetting& s, const fs::path& dir, std::size_t runs,
                          std::uint64_t first_seed) -> std::optional<RobustnessResult> {
    CampaignOptions c = o.campaign;
    c.runs = runs;
    c.first_seed = first_seed;
    c.out_dir = dir;
    if (!s.key.empty()) c.sim_overrides[s.key] = s.value;
    if (on_progress) on_progress(s.id + ": " + std::to_string(runs) + " pairs -> " + dir.string());
    Campaign campaign(c);
    const CampaignResult r = campaign.run(stop);
    writeOutputs(r.data, dir);
    report.failed_runs += r.data.failed.size();
    if (r.interrupted) {
      report.interrupted = true;
      return std::nullopt;
    }
    return resultOf(s, r.data);
  };
  for (const RobustnessSetting& s : settings) {
    if (stop.load()) break;
    const auto r = runOne(s, out / "screen" / s.id, o.runs, o.campaign.first_seed);
    if (!r) break;
    report.screen.push_back(*r);
  }
  const bool screened = !report.interrupted && report.screen.size() == settings.size();
  if (screened) {
    const RobustnessResult& documented = report.screen.front();
    std::vector<RobustnessResult*> flagged;
    for (RobustnessResult& r : report.screen) {
      if (r.setting.key.empty()) continue;
      r.flagged = flags(r, documented);
      if (r.flagged) flagged.push_back(&r);
    }
    // Most influential first: the farthest effect from the documented one.
    std::stable_sort(flagged.begin(), flagged.end(), [&](const auto* a, const auto* b) {
      return std::fabs(*a->area_effect - *documented.area_effect) >
             std::fabs(*b->area_effect - *documented.area_effect);
    });
    // Confirmations on other seeds than the screen's (S0 + 1000 ...): the screen selected them
    // partly for their luck there.
    const std::uint64_t confirm_seed = o.campaign.first_seed + 1000;
    std::vector<RobustnessSetting> to_confirm = {documented.setting};
    for (std::size_t k = 0; k < flagged.size() && k < o.confirm; ++k)
      to_confirm.push_back(flagged[k]->setting);
    if (to_confirm.size() > 1) {
      for (const RobustnessSetting& s : to_confirm) {
        if (stop.load()) break;
        const auto r = runOne(s, out / "confirm" / s.id, o.confirm_runs, confirm_seed);
        if (!r) break;
        report.confirmations.push_back(*r);
      }
    }
  }

  // The outputs, from what finished.
  std::ostringstream csv;
  csv << "phase,setting,key,direction,documented,value,pairs,area_effect,area_low,area_high,"
         "ttl_diff_s,ttl_low_s,ttl_high_s,flagged\n";
  csv << csvOf(report.screen, "screen") << csvOf(report.confirmations, "confirm");
  writeText(out / "robustness.csv", csv.str());

  std::ostringstream md;
  md << "# Robustness to every constant\n\n";
  md << "The experiment at the documented constants (docs/simulation.md), then each constant of "
        "the hazards, photos, victim sensor and battery in turn at value × "
     << shortestNumber(o.factor) << " and / " << shortestNumber(o.factor)
     << " (a probability on its odds), " << o.runs << " seed pairs each from seed "
     << o.campaign.first_seed
     << ". A setting is **flagged** when the area effect's point estimate flips sign or falls "
        "below half of the documented constants' effect; the "
     << o.confirm << " most influential flagged settings are confirmed with " << o.confirm_runs
     << " pairs on seeds from " << o.campaign.first_seed + 1000
     << ", beside the documented constants on the same seeds. Where the documented constants' "
        "confirmed area effect is significant (its 95 % interval excludes zero), the conclusion "
        "**depends on** a constant when, confirmed, that constant's interval includes zero; where "
        "it is not, a confirmed setting is reported as significant or not, as it is.\n\n";
  md << "Left out (not physical constants):\n\n";
  for (const auto& [key, why] : robustnessLeftOut()) md << "- `" << key << "`: " << why << "\n";
  md << "\n## Screen\n\n| setting | value | pairs | area effect (95 % CI) | time to live C − NC, s "
        "(95 % CI) | flagged |\n|---|---:|---:|---|---|---|\n";
  const auto line = [&](const RobustnessResult& r) {
    md << "| " << (r.setting.key.empty() ? "documented constants" : "`" + r.setting.id + "`")
       << " | " << (r.setting.key.empty() ? "" : shortestNumber(r.setting.value)) << " | "
       << r.pairs << " | " << pct(r.area_effect) << " (" << pct(r.area_low) << ", "
       << pct(r.area_high) << ") | "
       << (r.ttl_diff
               ? num(*r.ttl_diff, 0) + " (" + num(*r.ttl_low, 0) + ", " + num(*r.ttl_high, 0) + ")"
               : std::string("n/a"))
       << " | " << (r.flagged ? "**flagged**" : "") << " |\n";
  };
  for (const RobustnessResult& r : report.screen) line(r);
  if (!screened) md << "\n> The screen is not complete: run the same command again to resume.\n";
  md << "\n## Confirmations\n\n";
  if (report.confirmations.empty()) {
    const bool any_flagged = std::any_of(report.screen.begin(), report.screen.end(),
                                         [](const RobustnessResult& r) { return r.flagged; });
    md << (!screened        ? "Not yet run: the screen is not complete.\n"
           : !any_flagged   ? "No setting was flagged.\n"
           : o.confirm == 0 ? "Settings were flagged; none confirmed (--confirm 0).\n"
                            : "Not yet run: run the same command again to resume.\n");
  } else {
    md << "| setting | value | pairs | area effect (95 % CI) | time to live C − NC, s (95 % CI) "
          "| the conclusion |\n|---|---:|---:|---|---|---|\n";
    // The documented constants' own confirmation: a conclusion to depend on only if its
    // interval excludes zero.
    const RobustnessResult& doc = report.confirmations.front();
    const auto includesZero = [](const RobustnessResult& r) {
      return r.area_low && r.area_high && *r.area_low <= 0.0 && *r.area_high >= 0.0;
    };
    const bool doc_significant = doc.area_low && doc.area_high && !includesZero(doc);
    for (const RobustnessResult& r : report.confirmations) {
      const bool depends = !r.setting.key.empty() && includesZero(r);
      md << "| " << (r.setting.key.empty() ? "documented constants" : "`" + r.setting.id + "`")
         << " | " << (r.setting.key.empty() ? "" : shortestNumber(r.setting.value)) << " | "
         << r.pairs << " | " << pct(r.area_effect) << " (" << pct(r.area_low) << ", "
         << pct(r.area_high) << ") | "
         << (r.ttl_diff ? num(*r.ttl_diff, 0) + " (" + num(*r.ttl_low, 0) + ", " +
                              num(*r.ttl_high, 0) + ")"
                        : std::string("n/a"))
         << " | "
         << (r.setting.key.empty()
                 ? (doc_significant ? "a significant effect" : "no significant effect")
             : doc_significant ? (depends ? "**depends on it**" : "holds")
             : depends         ? "no significant effect either"
                               : "**significant where the documented constants are not**")
         << " |\n";
    }
  }
  md << "\n![Tornado](fig_tornado.png)\n";
  writeText(out / "robustness.md", md.str());

  std::vector<TornadoRow> rows;
  std::optional<double> base;
  for (const RobustnessResult& r : report.screen) {
    if (r.setting.key.empty()) {
      base = r.area_effect;
      continue;
    }
    auto it = std::find_if(rows.begin(), rows.end(),
                           [&](const TornadoRow& t) { return t.label == r.setting.key; });
    if (it == rows.end()) {
      rows.push_back({r.setting.key, {}, {}, {}, {}});
      it = rows.end() - 1;
    }
    if (r.setting.direction == "x") {
      it->up = r.area_effect;
      it->up_ci = r.area_low && r.area_high ? std::optional(std::pair{*r.area_low, *r.area_high})
                                            : std::nullopt;
    } else {
      it->down = r.area_effect;
      it->down_ci = r.area_low && r.area_high ? std::optional(std::pair{*r.area_low, *r.area_high})
                                              : std::nullopt;
    }
  }
  drawTornado(rows, base, shortestNumber(o.factor), out / "fig_tornado.png");
  return report;
}

}  // namespace ctxsar::experiment
