#pragma once
/// @file
/// One table over several experiments (the sensitivity study, docs/experiments.md
/// "Sensitivity"): for each experiment folder, a row with the context-based and the context-free
/// explored area (mean ± mean absolute deviation) at the last checkpoint, their difference, Welch's
/// p, unsolvable stalls, victims and time to live. `ctxsar experiment table DIR...` prints it.
///
/// Pure functions, thread-safe.

#include <ctxsar/experiment/report.hpp>

#include <string>
#include <vector>

namespace ctxsar::experiment {

/// One experiment's row.
struct ConditionRow {
  std::string condition;  ///< the label (the folder's name)
  ExperimentSettings settings;
  std::string sample;  ///< "900" (the checkpoint the areas are at) or "final"
  std::size_t n_context = 0, n_free = 0;
  double context_mean_m2 = 0.0, context_mad_m2 = 0.0;
  double free_mean_m2 = 0.0, free_mad_m2 = 0.0;
  double difference_pct = 0.0;  ///< 100 (context − free) / free
  double welch_p = 0.0;         ///< two-sided, full samples; NaN when it cannot be computed
  std::size_t stalled_context = 0, stalled_free = 0;
  double victims_context = 0.0, victims_free = 0.0;  ///< photographed, mean per run
  double ttl_context_s = 0.0, ttl_free_s = 0.0;      ///< mean time to live
  std::size_t failed = 0;
};

/// The row of one experiment's data.
ConditionRow conditionRow(const std::string& condition, const ExperimentData& data);

/// A Markdown table: condition, world, hazard scale, runs, context mean ± MAD, context-free
/// mean ± MAD, difference %, Welch p, unsolvable stalls (C / NC), victims (C / NC), time to live
/// (C / NC).
std::string conditionTableMarkdown(const std::vector<ConditionRow>& rows);

/// The same as CSV (a header and one line per row; numbers unrounded but for 2 decimals).
std::string conditionTableCsv(const std::vector<ConditionRow>& rows);

}  // namespace ctxsar::experiment
