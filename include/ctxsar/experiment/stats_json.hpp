#pragma once
/// @file
/// The JSON form of a TwoSampleReport, as `ctxsar stats --json` prints it (DESIGN §5):
/// {"a": {"n", "mean", "mad", "sd", "lilliefors_p", "lilliefors": {...},
///        "grubbs": {"index", "value", "G", "U", "t", "p"}},
///  "b": {...}, "welch": {"t", "df", "p"}, "welch_trimmed": {"t", "df", "p"}}.
/// Kept apart from stats.hpp so that users of the statistics need not see nlohmann/json.

#include <ctxsar/experiment/stats.hpp>

#include <nlohmann/json.hpp>

namespace ctxsar::experiment {

/// `lilliefors_p` is the Monte Carlo p-value; `lilliefors` holds D, the Monte Carlo, capped
/// (MATLAB-range) and Dallal–Wilkinson p-values, the number of samples and the seed.
/// A NaN (Monte Carlo switched off) is written as null.
nlohmann::json toJson(const TwoSampleReport& report);

}  // namespace ctxsar::experiment
