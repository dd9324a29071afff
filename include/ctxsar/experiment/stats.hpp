#pragma once
/// @file
/// The statistics of the experiment (Calisi et al. 2009, §5.2): describe a sample of explored
/// areas, test it for normality (Lilliefors), find its most extreme value (Grubbs), and compare
/// two samples with Welch's t-test, on the full samples and after removing each sample's Grubbs
/// candidate, as the paper did. docs/statistics.md explains every number and the methods.
///
/// All functions are pure (no global state) and thread-safe; the Monte Carlo Lilliefors p-value
/// draws from a generator seeded from its options, so a result is identical on every run.
/// Functions throw ctxsar::InputError (file "" and line 0: the caller knows where the numbers
/// came from) when a sample is too small or degenerate for the statistic asked, and when a value
/// is not finite.

#include <cstddef>
#include <cstdint>
#include <span>

namespace ctxsar::experiment {

/// Descriptive statistics of one sample.
struct SampleStats {
  std::size_t n = 0;  ///< number of values
  double mean = 0.0;  ///< arithmetic mean
  double mad = 0.0;   ///< mean absolute deviation around the mean, divided by n
  double sd = 0.0;    ///< standard deviation with the n - 1 denominator
};

/// Mean, mean absolute deviation and standard deviation of `x`.
/// @throws ctxsar::InputError if `x` has fewer than 2 values or a value is not finite.
SampleStats describe(std::span<const double> x);

/// The fixed seed of the Monte Carlo Lilliefors p-value (std::mt19937_64), documented in
/// docs/statistics.md so that anyone can reproduce the number.
inline constexpr std::uint64_t kLillieforsSeed = 20090101;

/// How the Lilliefors p-value is estimated.
struct LillieforsOptions {
  /// Number of simulated normal samples of the same size; 0 skips the simulation (p_monte_carlo
  /// and p_capped are then NaN).
  std::size_t monte_carlo_samples = 100000;
  /// Seed of the std::mt19937_64 that draws the simulated samples.
  std::uint64_t seed = kLillieforsSeed;
};

/// Lilliefors' test of normality with unknown mean and variance: the Kolmogorov–Smirnov distance
/// between the sample's empirical CDF and the normal CDF with the sample's mean and sd.
struct LillieforsResult {
  double d = 0.0;  ///< the statistic D = sup |F_n(x) - Φ((x - mean) / sd)|
  /// P(D' >= d) over `samples` simulated normal samples of size n, as (k + 1) / (samples + 1);
  /// the primary p-value. Its Monte Carlo standard error is about sqrt(p (1 - p) / samples).
  double p_monte_carlo = 0.0;
  /// p_monte_carlo clamped to [0.001, 0.5], the range of the table MATLAB's lillietest
  /// interpolates in (it returns 0.5 above it): what the paper's software would print.
  double p_capped = 0.0;
  /// The analytic approximation of R's nortest::lillie.test: Dallal & Wilkinson (1986) when it
  /// gives p <= 0.1, otherwise Stephens' (1974) polynomial in the modified statistic.
  double p_dallal_wilkinson = 0.0;
  std::size_t samples = 0;  ///< simulated samples behind p_monte_carlo
  std::uint64_t seed = 0;   ///< seed behind p_monte_carlo
};

/// Lilliefors' test of `x`.
/// @throws ctxsar::InputError if `x` has fewer than 3 values, a value is not finite, or all
///         values are equal (sd = 0).
LillieforsResult lilliefors(std::span<const double> x, const LillieforsOptions& options = {});

/// Grubbs' test of the value farthest from the mean.
struct GrubbsResult {
  std::size_t index = 0;  ///< 1-based position of the candidate in the sample (first on ties)
  double value = 0.0;     ///< the candidate x_i
  double g = 0.0;         ///< G = |x_i - mean| / sd (sd with n - 1)
  /// U = S²_without / S²_with: Grubbs' (1950) ratio of the sums of squared deviations from the
  /// mean without and with the candidate; U = 1 - n G² / (n - 1)².
  double u = 0.0;
  /// The t statistic G maps to: t = sqrt(n (n - 2) G² / ((n - 1)² - n G²)), n - 2 degrees of
  /// freedom (infinite when G reaches its maximum (n - 1) / sqrt(n)).
  double t = 0.0;
  /// One-sided p-value of the candidate as the paper reports it: min(1, n · P(T_{n-2} > t)),
  /// the Bonferroni bound that is Grubbs' one-sided test for the minimum (or maximum).
  double p = 0.0;
};

/// Grubbs' test of `x`.
/// @throws ctxsar::InputError if `x` has fewer than 3 values, a value is not finite, or all
///         values are equal.
GrubbsResult grubbs(std::span<const double> x);

/// Welch's unequal-variance t-test of mean(a) = mean(b).
struct WelchResult {
  double t = 0.0;   ///< (mean_a - mean_b) / sqrt(s²_a / n_a + s²_b / n_b)
  double df = 0.0;  ///< Welch–Satterthwaite degrees of freedom
  double p = 0.0;   ///< two-sided p-value, 2 P(T_df > |t|)
};

/// Welch's t-test of `a` against `b`.
/// @throws ctxsar::InputError if a sample has fewer than 2 values, a value is not finite, or both
///         samples have zero variance.
WelchResult welch(std::span<const double> a, std::span<const double> b);

/// Everything the paper reports about one sample.
struct SampleReport {
  SampleStats stats;
  LillieforsResult lilliefors;
  GrubbsResult grubbs;
};

/// The paper's analysis of two samples (a: context-based, b: context-free in the paper).
struct TwoSampleReport {
  SampleReport a;
  SampleReport b;
  WelchResult welch;          ///< on the full samples
  WelchResult welch_trimmed;  ///< after removing a.grubbs.index from a and b.grubbs.index from b
};

/// Runs describe, lilliefors and grubbs on each sample, and welch on the full and trimmed
/// samples.
/// @throws ctxsar::InputError if a sample has fewer than 3 values, a value is not finite, or a
///         sample's values are all equal.
TwoSampleReport compareSamples(std::span<const double> a, std::span<const double> b,
                               const LillieforsOptions& options = {});

}  // namespace ctxsar::experiment
