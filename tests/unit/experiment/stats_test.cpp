// The statistics of the experiment, checked on the paper's own data (Calisi et al. 2009, Table 5)
// against the numbers the paper prints in §5.2, and on small samples whose answers are known.

#include <ctxsar/experiment/stats.hpp>
#include <ctxsar/experiment/stats_json.hpp>

#include <ctxsar/core/error.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace ctxsar::experiment {
namespace {

// Table 5, explored area (m²). C: context-based system, NC: context-free system.
const std::vector<double> kC5 = {7146.27, 7613.97, 6918.8,  4502.93, 5657.4,
                                 6753.07, 6663.03, 6287.63, 3908.43, 7602.77};
const std::vector<double> kC10 = {10164.5, 8538.87, 7589,   5686.27, 8160.17,
                                  8109.8,  9232.87, 6943.8, 4627.73, 10395.73};
const std::vector<double> kC15 = {10276.7, 8541.6,   7589,    5947.27, 8766.03,
                                  8109.8,  11071.57, 7520.93, 8094.13, 11389.77};
const std::vector<double> kNC5 = {5692.4, 6562.4,  3134.07, 7055.73, 6437.57,
                                  7960.6, 5908.93, 4934.7,  6730.97, 6084.87};
const std::vector<double> kNC10 = {10030.2, 6641.47, 3721.5, 7342.63, 6853.93,
                                   7968.27, 6103.77, 4935.9, 8267.7,  6088.57};
const std::vector<double> kNC15 = {10723.23, 6641.47, 4426.9, 7342.63, 9341.5,
                                   7968.27,  6103.77, 4935.9, 8267.7,  6088.57};

// ---- describe ----

TEST(Describe, MeanMadAndSdOfTheFifteenMinuteColumns) {
  const SampleStats c = describe(kC15);
  EXPECT_EQ(c.n, 10u);
  EXPECT_NEAR(c.mean, 8730.68, 1e-9);
  EXPECT_NEAR(c.mad, 1316.27, 1e-9);
  EXPECT_NEAR(c.sd, 1708.8883, 1e-4);
  const SampleStats nc = describe(kNC15);
  EXPECT_NEAR(nc.mean, 7183.994, 1e-9);
  EXPECT_NEAR(nc.mad, 1544.672, 1e-9);
  EXPECT_NEAR(nc.sd, 1952.5584, 1e-4);
}

TEST(Describe, SmallSampleByHand) {
  const std::vector<double> x = {1, 2, 3, 4, 10};  // mean 4, |dev| 3 2 1 0 6, ss 9+4+1+0+36
  const SampleStats s = describe(x);
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
  EXPECT_DOUBLE_EQ(s.mad, 12.0 / 5.0);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(50.0 / 4.0));
}

// Table 5's "Average (± x)" row is mean (± mean absolute deviation), except that the C row's
// 5-min and 15-min deviations are swapped: ±1316.27 belongs to 15 min, ±973.07 to 5 min.
TEST(Describe, PaperAverageRowIsMeanAndMadWithTheCDeviationsOf5And15MinSwapped) {
  EXPECT_NEAR(describe(kC5).mean, 6305.43, 5e-3);
  EXPECT_NEAR(describe(kC10).mean, 7944.87, 5e-3);
  EXPECT_NEAR(describe(kC15).mean, 8730.68, 5e-3);
  EXPECT_NEAR(describe(kC10).mad, 1386.54, 5e-3);
  EXPECT_NEAR(describe(kC5).mad, 973.06, 1e-2);    // printed under 15 min (973.066, truncated)
  EXPECT_NEAR(describe(kC15).mad, 1316.27, 5e-3);  // printed under 5 min
  EXPECT_GT(std::abs(describe(kC15).mad - 973.06), 300.0);
  EXPECT_GT(std::abs(describe(kC15).sd - 973.06), 700.0);  // nor is it the sd

  EXPECT_NEAR(describe(kNC5).mean, 6050.22, 5e-3);
  EXPECT_NEAR(describe(kNC10).mean, 6795.39, 5e-3);
  EXPECT_NEAR(describe(kNC15).mean, 7183.99, 5e-3);
  EXPECT_NEAR(describe(kNC5).mad, 906.16, 5e-3);
  EXPECT_NEAR(describe(kNC10).mad, 1297.15, 5e-3);
  EXPECT_NEAR(describe(kNC15).mad, 1544.67, 5e-3);

  const std::vector<double> victims_c = {3, 1, 2, 1, 1, 3, 3, 2, 1, 2};  // Table 5, last column
  EXPECT_NEAR(describe(victims_c).mean, 1.9, 1e-12);
  EXPECT_NEAR(describe(victims_c).mad, 0.72, 1e-12);
}

TEST(Describe, RejectsTooFewAndNonFiniteValues) {
  EXPECT_THROW(describe(std::vector<double>{1.0}), InputError);
  EXPECT_THROW(describe(std::vector<double>{1.0, std::numeric_limits<double>::quiet_NaN()}),
               InputError);
  EXPECT_THROW(describe(std::vector<double>{1.0, std::numeric_limits<double>::infinity()}),
               InputError);
}

// ---- Grubbs ----

TEST(Grubbs, ReproducesThePaperForC4) {
  const GrubbsResult g = grubbs(kC15);
  EXPECT_EQ(g.index, 4u);
  EXPECT_DOUBLE_EQ(g.value, 5947.27);
  EXPECT_NEAR(g.g, 1.6288, 5e-5);
  EXPECT_NEAR(g.u, 0.6725, 5e-5);
  EXPECT_NEAR(g.p, 0.4192, 5e-5);
}

TEST(Grubbs, ReproducesThePaperForNC1) {
  const GrubbsResult g = grubbs(kNC15);
  EXPECT_EQ(g.index, 1u);
  EXPECT_DOUBLE_EQ(g.value, 10723.23);
  EXPECT_NEAR(g.g, 1.8126, 5e-5);
  EXPECT_NEAR(g.u, 0.5944, 5e-5);
  EXPECT_NEAR(g.p, 0.2384, 5e-5);
}

TEST(Grubbs, UIsTheRatioOfSumsOfSquaresAndMatchesItsClosedForm) {
  for (const auto* x : {&kC5, &kC10, &kC15, &kNC5, &kNC10, &kNC15}) {
    const GrubbsResult g = grubbs(*x);
    const double n = static_cast<double>(x->size());
    EXPECT_NEAR(g.u, 1.0 - n * g.g * g.g / ((n - 1) * (n - 1)), 1e-12);
  }
}

TEST(Grubbs, CandidateIsTheValueFarthestFromTheMeanAndFirstOnTies) {
  EXPECT_EQ(grubbs(std::vector<double>{5, 1, 5.5, 6, 4.5}).index, 2u);
  EXPECT_EQ(grubbs(std::vector<double>{0, 1, 2}).index, 1u);  // 0 and 2 tie: the first
}

TEST(Grubbs, ClearOutlierHasSmallPAndBoundaryCaseIsZero) {
  const GrubbsResult clear = grubbs(std::vector<double>{10.1, 9.9, 10.0, 10.2, 9.8, 10.0, 14.0});
  EXPECT_EQ(clear.index, 7u);
  EXPECT_LT(clear.p, 0.01);
  // One value apart and the rest equal: G reaches its maximum (n - 1) / sqrt(n).
  const GrubbsResult bound = grubbs(std::vector<double>{0, 0, 0, 0, 10});
  EXPECT_NEAR(bound.g, 4.0 / std::sqrt(5.0), 1e-12);
  EXPECT_LT(bound.p, 1e-6);
}

// The one-sided 5 % critical value of Grubbs' test for n = 10 is 2.176 (ASTM E178, Table 1;
// computed from t_{0.05/n, n-2}): a candidate with that G has p = 0.05.
TEST(Grubbs, PAtThePublishedCriticalValueIsFivePercent) {
  // Nine values symmetric about 0 plus one candidate c; solve for the c that gives G = 2.176.
  const double target = 2.176;
  auto gOf = [](double c) {
    std::vector<double> x = {-2, -1.5, -1, -0.5, 0, 0.5, 1, 1.5, 2, c};
    return grubbs(x);
  };
  double lo = 2.0, hi = 100.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (gOf(mid).g < target ? lo : hi) = mid;
  }
  const GrubbsResult g = gOf(lo);
  EXPECT_EQ(g.index, 10u);
  EXPECT_NEAR(g.p, 0.05, 5e-4);
}

TEST(Grubbs, RejectsTooFewAndConstantSamples) {
  EXPECT_THROW(grubbs(std::vector<double>{1, 2}), InputError);
  EXPECT_THROW(grubbs(std::vector<double>{3, 3, 3, 3}), InputError);
}

// ---- Welch ----

TEST(Welch, ReproducesThePaperAfterRemovingC4AndNC1) {
  std::vector<double> c = kC15;
  std::vector<double> nc = kNC15;
  c.erase(c.begin() + 3);    // C4
  nc.erase(nc.begin() + 0);  // NC1
  const WelchResult w = welch(c, nc);
  EXPECT_NEAR(w.p, 0.007, 5e-4);  // the paper: P-value = 0.007
  EXPECT_GT(w.t, 0.0);
}

TEST(Welch, TAndDegreesOfFreedomByHand) {
  // means 3 and 6, variances 2.5 and 10: t = -3 / sqrt(0.5 + 2), df = 2.5² / (0.5²/4 + 2²/4).
  const WelchResult w =
      welch(std::vector<double>{1, 2, 3, 4, 5}, std::vector<double>{2, 4, 6, 8, 10});
  EXPECT_NEAR(w.t, -3.0 / std::sqrt(2.5), 1e-12);
  EXPECT_NEAR(w.df, 6.25 / (0.0625 + 1.0), 1e-12);
  EXPECT_NEAR(w.p, 0.1075, 5e-4);  // R: t.test(1:5, c(2,4,6,8,10)) gives p-value = 0.1075
  const WelchResult swapped =
      welch(std::vector<double>{2, 4, 6, 8, 10}, std::vector<double>{1, 2, 3, 4, 5});
  EXPECT_DOUBLE_EQ(swapped.t, -w.t);
  EXPECT_DOUBLE_EQ(swapped.p, w.p);
}

TEST(Welch, EqualMeansGiveOneAndOneConstantSampleIsAllowed) {
  EXPECT_NEAR(welch(std::vector<double>{1, 2, 3}, std::vector<double>{0, 2, 4}).p, 1.0, 1e-12);
  const WelchResult w = welch(std::vector<double>{5, 5, 5}, std::vector<double>{1, 2, 3});
  EXPECT_NEAR(w.df, 2.0, 1e-12);  // all the variance is b's
  EXPECT_THROW(welch(std::vector<double>{5, 5}, std::vector<double>{1, 1}), InputError);
  EXPECT_THROW(welch(std::vector<double>{5}, std::vector<double>{1, 2}), InputError);
}

// ---- Lilliefors ----

TEST(Lilliefors, ContextSampleMatchesThePaper) {
  const LillieforsResult l = lilliefors(kC15);
  EXPECT_NEAR(l.d, 0.1917, 1e-4);
  // The paper (MATLAB's table): 0.3692. 100000 samples give a standard error of 0.0015.
  EXPECT_NEAR(l.p_monte_carlo, 0.3692, 0.005);
  EXPECT_DOUBLE_EQ(l.p_capped, l.p_monte_carlo);
  EXPECT_NEAR(l.p_dallal_wilkinson, 0.3692, 0.01);
  EXPECT_EQ(l.samples, 100000u);
  EXPECT_EQ(l.seed, kLillieforsSeed);
}

TEST(Lilliefors, ContextFreeSampleIsAboveTheTableAndCapsAtTheHalfThePaperPrints) {
  const LillieforsResult l = lilliefors(kNC15);
  EXPECT_GT(l.p_monte_carlo, 0.5);
  EXPECT_DOUBLE_EQ(l.p_capped, 0.5);  // the paper: P-value = 0.5
  EXPECT_GT(l.p_dallal_wilkinson, 0.5);
}

// Two independent methods, simulation and the published approximation, agree on every column.
TEST(Lilliefors, MonteCarloAgreesWithDallalWilkinsonOnEveryColumn) {
  for (const auto* x : {&kC5, &kC10, &kC15, &kNC5, &kNC10, &kNC15}) {
    const LillieforsResult l = lilliefors(*x);
    EXPECT_NEAR(l.p_monte_carlo, l.p_dallal_wilkinson, 0.01);
  }
}

TEST(Lilliefors, ClearlyNonNormalSampleIsRejected) {
  // Two tight clusters far apart.
  const std::vector<double> x = {0, 0.1, 0.2, 0.1, 0, 0.05, 0.15, 0.1, 0.05, 0.1, 0.2, 0.1, 9, 9.1};
  const LillieforsResult l = lilliefors(x);
  EXPECT_LT(l.p_monte_carlo, 0.01);
  EXPECT_LT(l.p_dallal_wilkinson, 0.01);
  EXPECT_DOUBLE_EQ(lilliefors(x, {.monte_carlo_samples = 1000}).p_monte_carlo, 1.0 / 1001.0);
}

TEST(Lilliefors, IsDeterministicForASeedAndStableAcrossSeeds) {
  const LillieforsOptions a{.monte_carlo_samples = 20000, .seed = 1};
  const LillieforsOptions b{.monte_carlo_samples = 20000, .seed = 2};
  EXPECT_DOUBLE_EQ(lilliefors(kC15, a).p_monte_carlo, lilliefors(kC15, a).p_monte_carlo);
  EXPECT_NE(lilliefors(kC15, a).p_monte_carlo, lilliefors(kC15, b).p_monte_carlo);
  EXPECT_NEAR(lilliefors(kC15, a).p_monte_carlo, lilliefors(kC15, b).p_monte_carlo, 0.02);
}

TEST(Lilliefors, StatisticIsInvariantToLocationAndScale) {
  std::vector<double> scaled;
  for (double v : kC15) scaled.push_back(-3.0 * v + 1e4);
  EXPECT_NEAR(lilliefors(scaled, {.monte_carlo_samples = 0}).d,
              lilliefors(kC15, {.monte_carlo_samples = 0}).d, 1e-12);
}

TEST(Lilliefors, WithoutSimulationTheMonteCarloPIsNaN) {
  const LillieforsResult l = lilliefors(kC15, {.monte_carlo_samples = 0});
  EXPECT_TRUE(std::isnan(l.p_monte_carlo));
  EXPECT_TRUE(std::isnan(l.p_capped));
  EXPECT_FALSE(std::isnan(l.p_dallal_wilkinson));
  EXPECT_TRUE(toJson(compareSamples(kC15, kNC15, {.monte_carlo_samples = 0}))["a"]["lilliefors_p"]
                  .is_null());
}

TEST(Lilliefors, RejectsTooFewAndConstantSamples) {
  EXPECT_THROW(lilliefors(std::vector<double>{1, 2}), InputError);
  EXPECT_THROW(lilliefors(std::vector<double>{2, 2, 2}), InputError);
}

// ---- the whole analysis ----

TEST(CompareSamples, IsThePaperAnalysis) {
  const TwoSampleReport r = compareSamples(kC15, kNC15);
  EXPECT_EQ(r.a.grubbs.index, 4u);
  EXPECT_EQ(r.b.grubbs.index, 1u);
  EXPECT_NEAR(r.welch_trimmed.p, 0.007, 5e-4);
  // Without removing the candidates the difference is not significant at 5 %.
  EXPECT_GT(r.welch.p, 0.05);
  EXPECT_NEAR(r.welch.p, 0.0760, 5e-4);
  EXPECT_EQ(r.a.stats.n, 10u);
  EXPECT_NEAR(r.a.lilliefors.p_monte_carlo, 0.3692, 0.005);
}

TEST(CompareSamples, JsonHasTheContractKeys) {
  const nlohmann::json j = toJson(compareSamples(kC15, kNC15));
  for (const char* s : {"a", "b"}) {
    for (const char* k : {"n", "mean", "mad", "sd", "lilliefors_p"})
      EXPECT_TRUE(j[s].contains(k)) << s << "." << k;
    for (const char* k : {"index", "value", "G", "U", "p"})
      EXPECT_TRUE(j[s]["grubbs"].contains(k)) << k;
  }
  for (const char* s : {"welch", "welch_trimmed"}) {
    for (const char* k : {"t", "df", "p"}) EXPECT_TRUE(j[s][k].is_number()) << s << "." << k;
  }
  EXPECT_EQ(j["a"]["grubbs"]["index"], 4);
  EXPECT_NEAR(j["b"]["grubbs"]["U"].get<double>(), 0.5944, 5e-5);
}

TEST(CompareSamples, RejectsSmallSamples) {
  EXPECT_THROW(compareSamples(std::vector<double>{1, 2}, kNC15), InputError);
  EXPECT_THROW(compareSamples(kC15, std::vector<double>{4, 4, 4}), InputError);
  try {
    compareSamples(kC15, std::vector<double>{4, 4, 4});
  } catch (const InputError& e) {
    EXPECT_EQ(e.message().rfind("sample b: ", 0), 0u) << e.message();
  }
}

}  // namespace
}  // namespace ctxsar::experiment
