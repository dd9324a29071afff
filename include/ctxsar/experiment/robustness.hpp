#pragma once
/// @file
/// Robustness of the experiment's conclusion to every constant of the simulator's hazards,
/// photos, victim sensor and battery (`ctxsar experiment robustness`; docs/experiments.md,
/// "Robustness to every constant"): the experiment at the documented constants, then each
/// constant in turn at value × F and value / F on a few pairs (the screen); the constants whose
/// change flips the area effect or halves it are confirmed on more pairs, on other seeds.
///
/// Each setting is an ordinary experiment folder (campaign.hpp), so the study resumes as an
/// experiment does. Robustness is used from one thread.

#include <ctxsar/experiment/campaign.hpp>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ctxsar::experiment {

/// How a constant is scaled: a ratio (value × F), or, for a probability or a share in (0, 1),
/// its odds (p / (1 − p) × F), so that it stays in (0, 1).
enum class RobustnessScale { kRatio, kOdds };

/// One constant the study varies: its `--sim` key, its group (hazard, photo, victim sensor,
/// battery) and how it is scaled.
struct RobustnessConstant {
  std::string key;
  std::string group;
  RobustnessScale scale = RobustnessScale::kRatio;
};

/// The constants varied, in docs/simulation.md's order.
const std::vector<RobustnessConstant>& robustnessConstants();

/// The keys of those groups left out, each with why (a definition, a unit, a computation).
const std::vector<std::pair<std::string, std::string>>& robustnessLeftOut();

/// value scaled up (factor F) or down (1 / F) as `scale` says.
double robustnessScaled(double value, double factor, RobustnessScale scale);

struct RobustnessOptions {
  std::size_t runs = 10;          ///< seed pairs of the screen, per setting
  std::size_t confirm_runs = 30;  ///< seed pairs of a confirmation
  std::size_t confirm = 5;  ///< how many flagged settings are confirmed, most influential first
  double factor = 2.0;      ///< F (> 1)
  std::vector<std::string> only;  ///< `--only`: these keys, empty for every constant
  CampaignOptions campaign;  ///< world, rules, duration, jobs, seed, executable, build; out_dir =
                             ///< the study's folder
};

/// One experiment of the study.
struct RobustnessSetting {
  std::string id;         ///< "documented", "<key>.x2", "<key>.div2" (F printed as given)
  std::string key;        ///< "" for the documented constants
  std::string direction;  ///< "", "x" or "/"
  double value = 0.0;     ///< the constant's value in this setting
  double documented = 0.0;
};

/// What a setting's experiment showed: the area's relative effect and the time-to-live difference
/// C − NC with their 95 % intervals (the paired analysis of report.hpp).
struct RobustnessResult {
  RobustnessSetting setting;
  std::size_t pairs = 0;
  std::optional<double> area_effect, area_low, area_high;  ///< relative, (C − NC) / NC
  std::optional<double> ttl_diff, ttl_low, ttl_high;       ///< seconds
  bool flagged = false;  ///< flips the documented effect's sign or falls below half of it
};

/// The screen's settings: the documented constants, then each chosen constant up and down.
/// @throws ctxsar::InputError for an --only key that is not one of robustnessConstants() (the
///         message names the left-out keys' reasons), or a factor not above 1.
std::vector<RobustnessSetting> robustnessSettings(const RobustnessOptions& options);

/// The outputs of a finished study: robustness.md, robustness.csv and fig_tornado.png in out.
struct RobustnessReport {
  std::vector<RobustnessResult> screen;
  std::vector<RobustnessResult> confirmations;  ///< with the confirmation's pairs
  bool interrupted = false;
  std::size_t failed_runs = 0;
};

/// Runs the study (resumable: every setting is an experiment folder under OUT/screen/ or
/// OUT/confirm/), polls `stop` as an experiment does, and writes its outputs. `on_progress` gets
/// one line per setting started.
RobustnessReport runRobustness(const RobustnessOptions& options, const std::atomic<bool>& stop,
                               const std::function<void(const std::string&)>& on_progress = {});

}  // namespace ctxsar::experiment
