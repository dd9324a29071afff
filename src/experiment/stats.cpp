#include <ctxsar/experiment/stats.hpp>

#include <ctxsar/core/error.hpp>

#include <boost/math/distributions/students_t.hpp>
#include <boost/random/normal_distribution.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

namespace ctxsar::experiment {
namespace {

void requireSize(std::span<const double> x, std::size_t at_least, const char* what) {
  if (x.size() < at_least) {
    throw InputError("", 0,
                     std::string(what) + ": expected at least " + std::to_string(at_least) +
                         " values, got " + std::to_string(x.size()));
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw InputError(
          "", 0,
          std::string(what) + ": value " + std::to_string(i + 1) + " is not a finite number");
    }
  }
}

double mean(std::span<const double> x) {
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

// Sum of squared deviations from the mean, two-pass for accuracy.
double sumSquares(std::span<const double> x, double m) {
  double ss = 0.0;
  for (double v : x) ss += (v - m) * (v - m);
  return ss;
}

double variance(std::span<const double> x) {
  return sumSquares(x, mean(x)) / static_cast<double>(x.size() - 1);
}

void requireSpread(double sd, const char* what) {
  if (!(sd > 0.0)) {
    throw InputError("", 0,
                     std::string(what) + ": all values are equal (sd = 0), the test is undefined");
  }
}

double normalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// Lilliefors' D of `x`, which it sorts in place. The statistic does not depend on location and
// scale, so simulated samples may be standard normal.
double lillieforsD(std::vector<double>& x) {
  const std::size_t n = x.size();
  std::sort(x.begin(), x.end());
  const double m = mean(x);
  const double sd = std::sqrt(sumSquares(x, m) / static_cast<double>(n - 1));
  double d = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double f = normalCdf((x[i] - m) / sd);
    const double above = static_cast<double>(i + 1) / static_cast<double>(n) - f;
    const double below = f - static_cast<double>(i) / static_cast<double>(n);
    d = std::max({d, above, below});
  }
  return d;
}

// R nortest::lillie.test's approximation: Dallal & Wilkinson (1986) for small p, Stephens (1974)
// for the rest.
double dallalWilkinsonP(double d, std::size_t n_values) {
  const double n = static_cast<double>(n_values);
  double kd = d;
  double nd = n;
  if (n_values > 100) {
    kd = d * std::pow(n / 100.0, 0.49);
    nd = 100.0;
  }
  const double p =
      std::exp(-7.01256 * kd * kd * (nd + 2.78019) + 2.99587 * kd * std::sqrt(nd + 2.78019) -
               0.122119 + 0.974598 / std::sqrt(nd) + 1.67997 / nd);
  if (p <= 0.1) return p;
  const double z = (std::sqrt(n) - 0.01 + 0.85 / std::sqrt(n)) * d;
  double q = 0.0;
  if (z <= 0.302) {
    q = 1.0;
  } else if (z <= 0.5) {
    q = 2.76773 - 19.828315 * z + 80.709644 * z * z - 138.55152 * z * z * z +
        81.218052 * z * z * z * z;
  } else if (z <= 0.9) {
    q = -4.901232 + 40.662806 * z - 97.490286 * z * z + 94.029866 * z * z * z -
        32.355711 * z * z * z * z;
  } else if (z <= 1.31) {
    q = 6.198765 - 19.558097 * z + 23.186922 * z * z - 12.234627 * z * z * z +
        2.423045 * z * z * z * z;
  }
  return std::clamp(q, 0.0, 1.0);
}

std::vector<double> without(std::span<const double> x, std::size_t index_1based) {
  std::vector<double> out;
  out.reserve(x.size() - 1);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (i + 1 != index_1based) out.push_back(x[i]);
  }
  return out;
}

}  // namespace

SampleStats describe(std::span<const double> x) {
  requireSize(x, 2, "describe");
  SampleStats s;
  s.n = x.size();
  s.mean = mean(x);
  double abs_sum = 0.0;
  for (double v : x) abs_sum += std::abs(v - s.mean);
  s.mad = abs_sum / static_cast<double>(s.n);
  s.sd = std::sqrt(sumSquares(x, s.mean) / static_cast<double>(s.n - 1));
  return s;
}

LillieforsResult lilliefors(std::span<const double> x, const LillieforsOptions& options) {
  requireSize(x, 3, "Lilliefors test");
  requireSpread(std::sqrt(variance(x)), "Lilliefors test");
  LillieforsResult r;
  std::vector<double> buffer(x.begin(), x.end());
  r.d = lillieforsD(buffer);
  r.p_dallal_wilkinson = dallalWilkinsonP(r.d, x.size());
  r.samples = options.monte_carlo_samples;
  r.seed = options.seed;
  if (options.monte_carlo_samples == 0) {
    r.p_monte_carlo = std::numeric_limits<double>::quiet_NaN();
    r.p_capped = r.p_monte_carlo;
    return r;
  }
  // std::mt19937_64's output is fixed by the standard and Boost.Random's normal distribution
  // (ziggurat) is the same code everywhere, so the simulated samples, unlike those of
  // std::normal_distribution, do not depend on the standard library.
  std::mt19937_64 rng(options.seed);
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  std::size_t at_least_as_extreme = 0;
  for (std::size_t s = 0; s < options.monte_carlo_samples; ++s) {
    for (double& v : buffer) v = normal(rng);
    if (lillieforsD(buffer) >= r.d) ++at_least_as_extreme;
  }
  r.p_monte_carlo = static_cast<double>(at_least_as_extreme + 1) /
                    static_cast<double>(options.monte_carlo_samples + 1);
  r.p_capped = std::clamp(r.p_monte_carlo, 0.001, 0.5);
  return r;
}

GrubbsResult grubbs(std::span<const double> x) {
  requireSize(x, 3, "Grubbs test");
  const std::size_t n = x.size();
  const double m = mean(x);
  const double ss = sumSquares(x, m);
  const double sd = std::sqrt(ss / static_cast<double>(n - 1));
  requireSpread(sd, "Grubbs test");

  GrubbsResult r;
  double farthest = -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dev = std::abs(x[i] - m);
    if (dev > farthest) {
      farthest = dev;
      r.index = i + 1;
      r.value = x[i];
    }
  }
  r.g = farthest / sd;
  const std::vector<double> rest = without(x, r.index);
  r.u = sumSquares(rest, mean(rest)) / ss;

  const double nd = static_cast<double>(n);
  const double denominator = (nd - 1.0) * (nd - 1.0) - nd * r.g * r.g;
  if (denominator <= 0.0) {  // G at its bound (n - 1) / sqrt(n): the others are all equal
    r.t = std::numeric_limits<double>::infinity();
    r.p = 0.0;
    return r;
  }
  r.t = std::sqrt(nd * (nd - 2.0) * r.g * r.g / denominator);
  const boost::math::students_t dist(nd - 2.0);
  r.p = std::min(1.0, nd * boost::math::cdf(boost::math::complement(dist, r.t)));
  return r;
}

WelchResult welch(std::span<const double> a, std::span<const double> b) {
  requireSize(a, 2, "Welch test, first sample");
  requireSize(b, 2, "Welch test, second sample");
  const double na = static_cast<double>(a.size());
  const double nb = static_cast<double>(b.size());
  const double qa = variance(a) / na;
  const double qb = variance(b) / nb;
  if (!(qa + qb > 0.0)) {
    throw InputError("", 0, "Welch test: both samples have zero variance, the test is undefined");
  }
  WelchResult r;
  r.t = (mean(a) - mean(b)) / std::sqrt(qa + qb);
  r.df = (qa + qb) * (qa + qb) / (qa * qa / (na - 1.0) + qb * qb / (nb - 1.0));
  const boost::math::students_t dist(r.df);
  r.p = 2.0 * boost::math::cdf(boost::math::complement(dist, std::abs(r.t)));
  return r;
}

TwoSampleReport compareSamples(std::span<const double> a, std::span<const double> b,
                               const LillieforsOptions& options) {
  // Names the sample in the message, since the tests do not know which one they were given.
  auto report = [&options](std::span<const double> x, const char* name) {
    try {
      SampleReport s;
      s.grubbs = grubbs(x);  // first: it checks size, finiteness and spread
      s.stats = describe(x);
      s.lilliefors = lilliefors(x, options);
      return s;
    } catch (const InputError& e) {
      throw InputError(e.file(), e.line(), std::string(name) + ": " + e.message());
    }
  };
  TwoSampleReport r;
  r.a = report(a, "sample a");
  r.b = report(b, "sample b");
  r.welch = welch(a, b);
  r.welch_trimmed = welch(without(a, r.a.grubbs.index), without(b, r.b.grubbs.index));
  return r;
}

}  // namespace ctxsar::experiment
