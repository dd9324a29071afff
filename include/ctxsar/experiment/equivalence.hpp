#pragma once
/// @file
/// Equivalence of two revisions' experiments (`ctxsar experiment equivalence BASE NEW`,
/// `scripts/equivalence BASE_REV`; docs/statistics.md, "Equivalence of two revisions"): a change
/// meant to keep the robot's behaviour is shown to keep its outcomes, on the same fixed seeds,
/// by two one-sided tests rather than by the absence of a significant difference.

#include <ctxsar/experiment/report.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace ctxsar::experiment {

struct EquivalenceOptions {
  /// The primary margin: the pooled mean area (every mission of both systems) of the new
  /// revision within ± this share of the base revision's.
  double margin = 0.10;
  /// Each system's own 90 % interval of the area difference must lie within ± this share of
  /// that system's base mean, so that a loss in one system cannot hide in the pool.
  double system_margin = 0.15;
};

struct EquivalenceVerdict {
  bool equivalent = false;  ///< the primary TOST and every system's interval pass
  nlohmann::json json;      ///< everything computed (docs/statistics.md gives the keys)
  std::string markdown;     ///< the same as a report
};

/// Compares the candidate revision's experiment with the base revision's. Their settings must
/// agree (world, rules, duration, hazard scale, simulator and robot options, seeds) and every
/// run must have finished in both. The primary measure is the area at the last checkpoint both
/// reached (15 min in full missions).
/// @throws ctxsar::InputError naming what differs, or when a sample is too small.
EquivalenceVerdict compareRevisions(const ExperimentData& base, const ExperimentData& candidate,
                                    const EquivalenceOptions& options = {});

}  // namespace ctxsar::experiment
