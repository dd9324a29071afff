// The sensitivity study's table: one row per experiment.

#include <ctxsar/experiment/condition_table.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace ctxsar::experiment {
namespace {

RunRecord run(std::uint64_t seed, double area, bool stalled, int victims) {
  RunRecord r;
  r.seed = seed;
  r.explored_m2 = {{300, area / 2}, {600, area * 0.8}, {900, area}};
  r.explored_final_m2 = area;
  r.time_to_live_s = stalled ? 300 : 900;
  r.stalled = stalled;
  r.fate = stalled ? "stall_timeout" : "alive";
  r.victims_photographed = victims;
  return r;
}

TEST(ConditionTable, OneRowPerExperiment) {
  ExperimentData d;
  d.settings.world = "maps/w7";
  d.settings.hazard_scale = 1.5;
  d.context = {run(1, 1100, false, 1), run(2, 1300, false, 0), run(3, 1200, true, 2)};
  d.context_free = {run(1, 900, true, 0), run(2, 1100, true, 0), run(3, 1000, false, 1)};
  const ConditionRow r = conditionRow("hazard_1.5", d);
  EXPECT_EQ(r.sample, "900");
  EXPECT_EQ(r.n_context, 3u);
  EXPECT_DOUBLE_EQ(r.context_mean_m2, 1200);
  EXPECT_NEAR(r.context_mad_m2, 200.0 / 3, 1e-9);
  EXPECT_DOUBLE_EQ(r.free_mean_m2, 1000);
  EXPECT_NEAR(r.difference_pct, 20.0, 1e-9);
  EXPECT_GT(r.welch_p, 0.0);
  EXPECT_LT(r.welch_p, 0.2);  // t = 200 / sqrt(2 * 10000 / 3) = 2.45, df = 4
  EXPECT_EQ(r.stalled_context, 1u);
  EXPECT_EQ(r.stalled_free, 2u);
  EXPECT_DOUBLE_EQ(r.victims_context, 1.0);
  EXPECT_DOUBLE_EQ(r.ttl_free_s, 500);
  const std::string md = conditionTableMarkdown({r});
  EXPECT_NE(md.find("| hazard_1.5 | `maps/w7` | 1.5 | 3 + 3 | 1200 ± 67 | 1000 ± 67 | +20.0 % | "),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 1 / 2 | 1.0 / 0.3 | 11:40 / 8:20 |"), std::string::npos) << md;
  const std::string csv = conditionTableCsv({r});
  EXPECT_EQ(csv.substr(csv.find('\n') + 1, 30), "hazard_1.5,maps/w7,1.5,900,3,3");
}

TEST(ConditionTable, TooFewRunsGiveNoP) {
  ExperimentData d;
  d.context = {run(1, 1000, false, 0)};
  d.context_free = {run(1, 900, false, 0)};
  const ConditionRow r = conditionRow("tiny", d);
  EXPECT_TRUE(std::isnan(r.welch_p));
  EXPECT_NE(conditionTableMarkdown({r}).find("| n/a |"), std::string::npos);
}

}  // namespace
}  // namespace ctxsar::experiment
