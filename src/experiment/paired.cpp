// Paired statistics of an experiment on common seeds (paired.hpp, docs/statistics.md).

#include <ctxsar/experiment/paired.hpp>

#include <ctxsar/core/error.hpp>

#include <boost/math/distributions/non_central_t.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>

namespace ctxsar::experiment {
namespace {

void checkPairs(std::span<const double> a, std::span<const double> b, std::size_t min_pairs) {
  if (a.size() != b.size())
    throw InputError("", 0,
                     "paired samples must have the same size, got " + std::to_string(a.size()) +
                         " and " + std::to_string(b.size()));
  if (a.size() < min_pairs)
    throw InputError("", 0,
                     "a paired statistic needs at least " + std::to_string(min_pairs) +
                         " pairs, got " + std::to_string(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i]))
      throw InputError("", 0,
                       "pair " + std::to_string(i + 1) + " holds a value that is not finite");
  }
}

double mean(std::span<const double> x) {
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

/// Linear interpolation between order statistics (R's type 7) of sorted `x` at probability q.
double quantile(const std::vector<double>& x, double q) {
  const double h = (static_cast<double>(x.size()) - 1.0) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, x.size() - 1);
  return x[lo] + (h - static_cast<double>(lo)) * (x[hi] - x[lo]);
}

/// The percentile interval of `statistic` over resamples of the pair indices.
template <class Statistic>
BootstrapInterval bootstrap(std::span<const double> a, std::span<const double> b,
                            std::uint64_t seed, std::size_t resamples, double level,
                            const Statistic& statistic) {
  checkPairs(a, b, 2);
  if (!(level > 0.0 && level < 1.0)) throw InputError("", 0, "a confidence level is in (0, 1)");
  if (resamples < 100) throw InputError("", 0, "a bootstrap needs at least 100 resamples");
  BootstrapInterval r;
  r.level = level;
  r.resamples = resamples;
  r.seed = seed;
  r.estimate = statistic(a, b);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, a.size() - 1);
  std::vector<double> ra(a.size()), rb(b.size()), stats;
  stats.reserve(resamples);
  for (std::size_t k = 0; k < resamples; ++k) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::size_t j = pick(rng);
      ra[i] = a[j];
      rb[i] = b[j];
    }
    const double s = statistic(ra, rb);
    if (std::isfinite(s)) stats.push_back(s);
  }
  if (stats.empty()) throw InputError("", 0, "no bootstrap resample gave a finite statistic");
  std::sort(stats.begin(), stats.end());
  r.low = quantile(stats, (1.0 - level) / 2.0);
  r.high = quantile(stats, 1.0 - (1.0 - level) / 2.0);
  return r;
}

double powerAt(double minimal_effect, double sd_diff, std::size_t n, double alpha) {
  const double df = static_cast<double>(n) - 1.0;
  const double t_crit = boost::math::quantile(boost::math::students_t(df), 1.0 - alpha / 2.0);
  const double ncp = minimal_effect / (sd_diff / std::sqrt(static_cast<double>(n)));
  const boost::math::non_central_t dist(df, ncp);
  return boost::math::cdf(boost::math::complement(dist, t_crit)) + boost::math::cdf(dist, -t_crit);
}

}  // namespace

PairedTTest pairedTTest(std::span<const double> a, std::span<const double> b) {
  checkPairs(a, b, 2);
  PairedTTest r;
  r.n = a.size();
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  r.mean_diff = mean(d);
  double ss = 0.0;
  for (double x : d) ss += (x - r.mean_diff) * (x - r.mean_diff);
  r.sd_diff = std::sqrt(ss / (static_cast<double>(r.n) - 1.0));
  r.df = static_cast<double>(r.n) - 1.0;
  const double se = r.sd_diff / std::sqrt(static_cast<double>(r.n));
  const boost::math::students_t dist(r.df);
  const double t_crit = boost::math::quantile(dist, 0.975);
  r.ci_low = r.mean_diff - t_crit * se;
  r.ci_high = r.mean_diff + t_crit * se;
  if (se == 0.0) {
    r.t = r.mean_diff == 0.0 ? 0.0
                             : std::copysign(std::numeric_limits<double>::infinity(), r.mean_diff);
    r.p = r.mean_diff == 0.0 ? 1.0 : 0.0;
    return r;
  }
  r.t = r.mean_diff / se;
  r.p = 2.0 * boost::math::cdf(boost::math::complement(dist, std::abs(r.t)));
  return r;
}

WilcoxonResult wilcoxonSignedRank(std::span<const double> a, std::span<const double> b) {
  checkPairs(a, b, 1);
  std::vector<double> d;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) d.push_back(a[i] - b[i]);
  WilcoxonResult r;
  r.n = d.size();
  if (d.empty()) return r;
  std::vector<std::size_t> order(d.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return std::abs(d[i]) < std::abs(d[j]); });
  std::vector<double> rank(d.size());
  double tie_term = 0.0;  // sum of t^3 - t over groups of tied |d|
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && std::abs(d[order[j + 1]]) == std::abs(d[order[i]])) ++j;
    const double mean_rank = (static_cast<double>(i + 1) + static_cast<double>(j + 1)) / 2.0;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = mean_rank;
    const double t = static_cast<double>(j - i + 1);
    tie_term += t * t * t - t;
    i = j + 1;
  }
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i] > 0.0) r.w_plus += rank[i];
  const double n = static_cast<double>(r.n);
  const double mu = n * (n + 1.0) / 4.0;
  const double var = n * (n + 1.0) * (2.0 * n + 1.0) / 24.0 - tie_term / 48.0;
  if (var <= 0.0) return r;
  const double diff = r.w_plus - mu;
  const double corrected = std::max(0.0, std::abs(diff) - 0.5);
  r.z = std::copysign(corrected / std::sqrt(var), diff);
  r.p = std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(
                                boost::math::normal_distribution<double>(), std::abs(r.z))));
  return r;
}

BootstrapInterval bootstrapRelativeEffect(std::span<const double> a, std::span<const double> b,
                                          std::uint64_t seed, std::size_t resamples, double level) {
  checkPairs(a, b, 2);
  if (mean(b) == 0.0)
    throw InputError("", 0, "a relative effect needs a non-zero mean of the second sample");
  return bootstrap(
      a, b, seed, resamples, level, [](std::span<const double> x, std::span<const double> y) {
        const double my = mean(y);
        return my == 0.0 ? std::numeric_limits<double>::quiet_NaN() : (mean(x) - my) / my;
      });
}

BootstrapInterval bootstrapDifference(std::span<const double> a, std::span<const double> b,
                                      std::uint64_t seed, std::size_t resamples, double level) {
  return bootstrap(
      a, b, seed, resamples, level,
      [](std::span<const double> x, std::span<const double> y) { return mean(x) - mean(y); });
}

double pearson(std::span<const double> a, std::span<const double> b) {
  checkPairs(a, b, 2);
  const double ma = mean(a), mb = mean(b);
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  if (saa == 0.0 || sbb == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return sab / std::sqrt(saa * sbb);
}

PowerResult pairedPower(double minimal_effect, double sd_diff, std::size_t n, double alpha) {
  if (n < 2) throw InputError("", 0, "power needs at least 2 pairs");
  if (!std::isfinite(minimal_effect) || !std::isfinite(sd_diff) || !(sd_diff > 0.0))
    throw InputError("", 0, "power needs a finite effect and a positive spread of the differences");
  if (!(alpha > 0.0 && alpha < 1.0)) throw InputError("", 0, "alpha is in (0, 1)");
  PowerResult r;
  r.minimal_effect = minimal_effect;
  r.sd_diff = sd_diff;
  r.n = n;
  r.power = powerAt(minimal_effect, sd_diff, n, alpha);
  // Power grows with n: double until it reaches 0.8, then bisect.
  constexpr std::size_t kMax = 100000;
  std::size_t lo = 1, hi = 2;
  while (powerAt(minimal_effect, sd_diff, hi, alpha) < 0.8) {
    if (hi == kMax) return r;  // pairs_for_80 = 0: more than kMax
    lo = hi;
    hi = std::min(2 * hi, kMax);
  }
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (powerAt(minimal_effect, sd_diff, mid, alpha) >= 0.8 ? hi : lo) = mid;
  }
  r.pairs_for_80 = hi;
  return r;
}

std::vector<double> holm(std::span<const double> p) {
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return p[i] < p[j]; });
  std::vector<double> adjusted(m);
  double running = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - k) * p[order[k]]));
    adjusted[order[k]] = running;
  }
  return adjusted;
}

EquivalenceTest equivalenceTost(std::span<const double> candidate,
                                std::span<const double> reference, double margin, double alpha) {
  if (!(margin > 0.0) || !std::isfinite(margin))
    throw InputError("", 0, "the equivalence margin must be a positive number");
  if (!(alpha > 0.0 && alpha < 0.5)) throw InputError("", 0, "alpha must be in (0, 0.5)");
  const auto moments = [](std::span<const double> x, const char* which) {
    if (x.size() < 2)
      throw InputError("", 0, std::string("the ") + which + " sample has fewer than 2 values");
    double m = 0.0;
    for (double v : x) {
      if (!std::isfinite(v))
        throw InputError("", 0,
                         std::string("the ") + which + " sample has a value that is not finite");
      m += v / x.size();
    }
    double ss = 0.0;
    for (double v : x) ss += (v - m) * (v - m);
    return std::pair{m, ss / (x.size() - 1)};
  };
  const auto [mc, vc] = moments(candidate, "candidate");
  const auto [mr, vr] = moments(reference, "reference");
  const double qc = vc / candidate.size(), qr = vr / reference.size();
  if (qc + qr <= 0.0) throw InputError("", 0, "both samples have zero variance");
  EquivalenceTest r;
  r.n_candidate = candidate.size();
  r.n_reference = reference.size();
  r.mean_candidate = mc;
  r.mean_reference = mr;
  r.diff = mc - mr;
  r.margin = margin;
  const double se = std::sqrt(qc + qr);
  r.df =
      (qc + qr) * (qc + qr) / (qc * qc / (candidate.size() - 1) + qr * qr / (reference.size() - 1));
  const boost::math::students_t t(r.df);
  const double q = boost::math::quantile(boost::math::complement(t, alpha));
  r.ci_low = r.diff - q * se;
  r.ci_high = r.diff + q * se;
  const double p_lower = boost::math::cdf(boost::math::complement(t, (r.diff + margin) / se));
  const double p_upper = boost::math::cdf(t, (r.diff - margin) / se);
  r.p = std::max(p_lower, p_upper);
  r.equivalent = r.p < alpha;
  return r;
}

}  // namespace ctxsar::experiment
