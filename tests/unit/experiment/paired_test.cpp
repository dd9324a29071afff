// Paired statistics (experiment/paired.hpp), against values computed with R 4.x:
//   t.test(a, b, paired = TRUE); wilcox.test(a, b, paired = TRUE, exact = FALSE, correct = TRUE);
//   pwr::pwr.t.test(d = 0.5, power = 0.8, type = "paired"); p.adjust(p, "holm").
#include <gtest/gtest.h>

#include <ctxsar/core/error.hpp>
#include <ctxsar/experiment/paired.hpp>

#include <cmath>
#include <random>
#include <vector>

using namespace ctxsar::experiment;

namespace {
const std::vector<double> kA = {1, 2, 3, 4, 5};
const std::vector<double> kB = {1, 1, 2, 2, 4};  // differences 0 1 1 2 1
}  // namespace

TEST(Paired, TTestMatchesR) {
  const PairedTTest t = pairedTTest(kA, kB);
  EXPECT_EQ(t.n, 5u);
  EXPECT_DOUBLE_EQ(t.mean_diff, 1.0);
  EXPECT_NEAR(t.sd_diff, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(t.t, 3.162278, 1e-6);
  EXPECT_EQ(t.df, 4.0);
  EXPECT_NEAR(t.p, 0.03411, 5e-5);
  EXPECT_NEAR(t.ci_low, 0.1220, 1e-4);  // R: 0.1220 1.8780
  EXPECT_NEAR(t.ci_high, 1.8780, 1e-4);
  EXPECT_THROW(pairedTTest(kA, std::vector<double>{1, 2}), ctxsar::InputError);
  EXPECT_THROW(pairedTTest(std::vector<double>{1}, std::vector<double>{2}), ctxsar::InputError);
}

TEST(Paired, WilcoxonDropsZerosAndCorrectsForTies) {
  const WilcoxonResult w = wilcoxonSignedRank(kA, kB);
  EXPECT_EQ(w.n, 4u);                // the zero difference is dropped
  EXPECT_DOUBLE_EQ(w.w_plus, 10.0);  // ranks 2, 2, 2 (three tied 1s) and 4
  EXPECT_NEAR(w.z, 4.5 / std::sqrt(7.0), 1e-12);
  EXPECT_NEAR(w.p, 0.08897, 5e-5);  // R: V = 10, p-value = 0.08897
  EXPECT_EQ(wilcoxonSignedRank(kA, kA).p, 1.0);
}

TEST(Paired, BootstrapIntervalsAreSeededAndCoverAnExactEffect) {
  std::vector<double> b = {100, 120, 90, 110, 130, 80}, a;
  for (double x : b) a.push_back(1.2 * x);
  const BootstrapInterval r = bootstrapRelativeEffect(a, b, 7);
  EXPECT_NEAR(r.estimate, 0.2, 1e-12);
  EXPECT_NEAR(r.low, 0.2, 1e-12);
  EXPECT_NEAR(r.high, 0.2, 1e-12);
  // Noisy pairs: the interval holds the estimate, and the same seed gives the same interval.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 10.0);
  for (double& x : a) x += noise(rng);
  const BootstrapInterval n1 = bootstrapDifference(a, b, 11), n2 = bootstrapDifference(a, b, 11);
  EXPECT_LT(n1.low, n1.estimate);
  EXPECT_GT(n1.high, n1.estimate);
  EXPECT_EQ(n1.low, n2.low);
  EXPECT_EQ(n1.high, n2.high);
  EXPECT_THROW(bootstrapRelativeEffect(a, std::vector<double>(a.size(), 0.0), 1),
               ctxsar::InputError);
}

TEST(Paired, PowerMatchesTheClassicalFigure) {
  // d = 0.5: 80 % needs 33.4 pairs (R's pwr), so 34.
  const PowerResult p = pairedPower(0.5, 1.0, 34);
  EXPECT_EQ(p.pairs_for_80, 34u);
  EXPECT_NEAR(p.power, 0.808, 0.003);
  EXPECT_LT(pairedPower(0.5, 1.0, 33).power, 0.8);
  EXPECT_THROW(pairedPower(0.5, 0.0, 30), ctxsar::InputError);
}

TEST(Paired, HolmAndPearson) {
  const std::vector<double> p = {0.01, 0.04, 0.03};
  const auto adj = holm(p);
  EXPECT_NEAR(adj[0], 0.03, 1e-12);
  EXPECT_NEAR(adj[1], 0.06, 1e-12);
  EXPECT_NEAR(adj[2], 0.06, 1e-12);
  EXPECT_NEAR(pearson(kA, std::vector<double>{2, 4, 6, 8, 10}), 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(pearson(kA, std::vector<double>(5, 3.0))));
}

// TOST by hand: two samples of 4, means 10 and 10.5, each variance 2/3 (values m +- 1, m +- 0
// ... here {m-1, m, m, m+1}): se = sqrt(2 * (2/3) / 4) = 0.57735, df = 6; the 90 % interval is
// 0.5 +- 1.94318 * 0.57735 = (-0.62190, 1.62190).
TEST(Equivalence, TostByHandAndItsVerdictIsTheIntervalInsideTheMargin) {
  const std::vector<double> ref{9.0, 10.0, 10.0, 11.0}, cand{9.5, 10.5, 10.5, 11.5};
  const EquivalenceTest wide = equivalenceTost(cand, ref, 2.0);
  EXPECT_NEAR(wide.diff, 0.5, 1e-12);
  EXPECT_NEAR(wide.df, 6.0, 1e-9);
  EXPECT_NEAR(wide.ci_low, -0.62190, 1e-4);
  EXPECT_NEAR(wide.ci_high, 1.62190, 1e-4);
  EXPECT_TRUE(wide.equivalent);
  // p is the upper one-sided test's: P(T_6 <= (0.5 - 2) / 0.57735 = -2.598) = 0.0204.
  EXPECT_NEAR(wide.p, 0.0204, 5e-4);
  const EquivalenceTest narrow = equivalenceTost(cand, ref, 1.5);  // the interval reaches 1.62
  EXPECT_FALSE(narrow.equivalent);
  EXPECT_GT(narrow.p, 0.05);
  // Large identical samples are equivalent within a small margin; a shift of 20 % is not.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> area(4000.0, 1200.0);
  std::vector<double> a(400), b(400), shifted(400);
  for (std::size_t k = 0; k < a.size(); ++k) {
    a[k] = area(rng);
    b[k] = area(rng);
    shifted[k] = 1.2 * area(rng);
  }
  EXPECT_TRUE(equivalenceTost(a, b, 400.0).equivalent);
  EXPECT_FALSE(equivalenceTost(shifted, b, 400.0).equivalent);
  EXPECT_THROW(equivalenceTost(a, b, 0.0), ctxsar::InputError);
  EXPECT_THROW(equivalenceTost(std::vector<double>{1.0}, b, 1.0), ctxsar::InputError);
}
