#pragma once
/// @file
/// Paired statistics of an experiment whose two systems ran on the same seeds: pair i is seed i of
/// both (docs/statistics.md, "Paired analysis"). The paper compared its two samples as
/// independent (Welch); with common seeds the per-seed differences are what to test, and the
/// effect is reported with its confidence interval and the power the design had.
///
/// All functions are pure and thread-safe; the bootstrap draws from a generator seeded from its
/// arguments, so a result is the same on every run. Functions throw ctxsar::InputError (file ""
/// and line 0) when the samples differ in size, are too small or a value is not finite.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace ctxsar::experiment {

/// Student's paired t-test of mean(a − b) = 0.
struct PairedTTest {
  std::size_t n = 0;       ///< pairs
  double mean_diff = 0.0;  ///< mean of a_i − b_i
  double sd_diff = 0.0;    ///< standard deviation of a_i − b_i (n − 1)
  double t = 0.0;   ///< mean_diff / (sd_diff / √n); ±inf when sd_diff = 0 and mean_diff ≠ 0
  double df = 0.0;  ///< n − 1
  double p = 0.0;   ///< two-sided
  double ci_low = 0.0;  ///< 95 % confidence interval of mean_diff
  double ci_high = 0.0;
};
/// @throws ctxsar::InputError if the sizes differ, there are fewer than 2 pairs, or a value is
///         not finite.
PairedTTest pairedTTest(std::span<const double> a, std::span<const double> b);

/// Wilcoxon's signed-rank test of the differences a_i − b_i (zero differences dropped, as
/// Wilcoxon's original; tied |differences| get their mean rank), by the normal approximation with
/// the tie correction of the variance and a continuity correction of 0.5.
struct WilcoxonResult {
  std::size_t n = 0;    ///< non-zero differences
  double w_plus = 0.0;  ///< sum of the ranks of the positive differences
  double z = 0.0;
  double p = 1.0;  ///< two-sided; 1 when every difference is zero
};
/// @throws ctxsar::InputError if the sizes differ or a value is not finite.
WilcoxonResult wilcoxonSignedRank(std::span<const double> a, std::span<const double> b);

/// A statistic of the pairs with its percentile bootstrap confidence interval: `resamples`
/// resamples of the n pairs with replacement (pairs stay pairs), drawn by a std::mt19937_64
/// seeded with `seed`.
struct BootstrapInterval {
  double estimate = 0.0;  ///< the statistic on the pairs themselves
  double low = 0.0;
  double high = 0.0;
  double level = 0.95;
  std::size_t resamples = 0;
  std::uint64_t seed = 0;
};

/// The relative effect (mean(a) − mean(b)) / mean(b). A resample whose mean(b) is 0 is left out
/// of the interval. @throws ctxsar::InputError if the sizes differ, there are fewer than 2
/// pairs, a value is not finite, or mean(b) is 0.
BootstrapInterval bootstrapRelativeEffect(std::span<const double> a, std::span<const double> b,
                                          std::uint64_t seed, std::size_t resamples = 10000,
                                          double level = 0.95);
/// The difference mean(a) − mean(b) (for counts, where mean(b) may be 0).
BootstrapInterval bootstrapDifference(std::span<const double> a, std::span<const double> b,
                                      std::uint64_t seed, std::size_t resamples = 10000,
                                      double level = 0.95);

/// Pearson's correlation of the pairs; NaN when a sample has no spread.
double pearson(std::span<const double> a, std::span<const double> b);

/// Power of the two-sided paired t-test at level alpha to detect a true mean difference of
/// `minimal_effect` (in the outcome's unit) when the differences have standard deviation
/// `sd_diff`: P(|T| > t_crit) for T noncentral t with n − 1 degrees of freedom and noncentrality
/// minimal_effect / (sd_diff / √n). A planning figure from the measured spread, never power at
/// the observed effect.
struct PowerResult {
  double minimal_effect = 0.0;
  double sd_diff = 0.0;
  std::size_t n = 0;
  double power = 0.0;            ///< with n pairs
  std::size_t pairs_for_80 = 0;  ///< the fewest pairs with power ≥ 0.8 (0: more than 100 000)
};
/// @throws ctxsar::InputError if n < 2, sd_diff is not positive or a value is not finite.
PowerResult pairedPower(double minimal_effect, double sd_diff, std::size_t n, double alpha = 0.05);

/// Schuirmann's two one-sided tests (TOST) of the equivalence of two independent samples' means
/// within ±margin (in the samples' unit), with Welch's standard error and degrees of freedom:
/// equivalent when both one-sided tests reject at `alpha`, that is when the 1 − 2 alpha
/// (90 %) confidence interval of the difference lies inside (−margin, margin).
struct EquivalenceTest {
  std::size_t n_candidate = 0, n_reference = 0;
  double mean_candidate = 0.0, mean_reference = 0.0;
  double diff = 0.0;    ///< mean_candidate − mean_reference
  double ci_low = 0.0;  ///< the 1 − 2 alpha confidence interval of diff (Welch)
  double ci_high = 0.0;
  double df = 0.0;  ///< Welch–Satterthwaite
  double margin = 0.0;
  double p = 0.0;  ///< the larger of the two one-sided p-values
  bool equivalent = false;
};
/// @throws ctxsar::InputError if a sample has fewer than 2 values, a value is not finite, both
///         samples have zero variance, or the margin is not positive.
EquivalenceTest equivalenceTost(std::span<const double> candidate,
                                std::span<const double> reference, double margin,
                                double alpha = 0.05);

/// Holm's step-down adjustment of a family of p-values, in the given order (each adjusted p is
/// min(1, max over the steps up to it of (m − k) p_(k))).
std::vector<double> holm(std::span<const double> p);

}  // namespace ctxsar::experiment
