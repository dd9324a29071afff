// The experiment's outputs on synthetic runs: the paper's own Table 5 as input reproduces the
// paper's statistics in summary.json; runs.csv, report.md (Table 5/6 analogs, "(stalled)" marks,
// absent checkpoints), readRunSummary's errors, and the figures as real PNG files.

#include <ctxsar/core/error.hpp>
#include <ctxsar/experiment/figures.hpp>
#include <ctxsar/experiment/paired.hpp>
#include <ctxsar/experiment/report.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace ctxsar::experiment {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

ExperimentData paperData() {
  ExperimentData d;
  d.context = paperTables().context;
  d.context_free = paperTables().context_free;
  d.settings.world = "paper";
  d.settings.duration_s = 900;
  for (std::uint64_t s = 1; s <= 10; ++s) d.settings.seeds.push_back(s);
  return d;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path tempDir() {
  const fs::path d = fs::path(::testing::TempDir()) /
                     ("ctxsar_report_" +
                      std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool isPng(const fs::path& p) {
  const std::string s = slurp(p);
  return s.size() > 1000 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

TEST(Summary, PaperTable5ReproducesThePaperStatistics) {
  const json j = summaryJson(paperData());
  ASSERT_EQ(j["systems"]["context"]["runs"].size(), 10u);
  ASSERT_EQ(j["systems"]["context_free"]["runs"].size(), 10u);
  const json& run = j["systems"]["context"]["runs"][2];  // C3
  EXPECT_EQ(run["seed"], 3);
  EXPECT_DOUBLE_EQ(run["explored_m2"]["600"].get<double>(), 7589);
  EXPECT_EQ(run["stalled"], true);
  EXPECT_TRUE(run.contains("victims_photographed"));
  EXPECT_TRUE(run.contains("time_to_live_s"));

  EXPECT_EQ(j["stats_sample"], "explored_m2.900");
  const json& s = j["stats"];
  EXPECT_NEAR(s["a"]["mean"].get<double>(), 8730.68, 1e-6);
  EXPECT_NEAR(s["a"]["mad"].get<double>(), 1316.27, 0.01);
  EXPECT_NEAR(s["a"]["lilliefors_p"].get<double>(), 0.37, 0.01);
  EXPECT_EQ(s["a"]["grubbs"]["index"], 4);  // C4
  EXPECT_NEAR(s["a"]["grubbs"]["G"].get<double>(), 1.6288, 5e-5);
  EXPECT_NEAR(s["a"]["grubbs"]["U"].get<double>(), 0.6725, 5e-5);
  EXPECT_NEAR(s["a"]["grubbs"]["p"].get<double>(), 0.4192, 5e-5);
  EXPECT_EQ(s["b"]["grubbs"]["index"], 1);  // NC1
  EXPECT_NEAR(s["b"]["grubbs"]["G"].get<double>(), 1.8126, 5e-5);
  EXPECT_NEAR(s["b"]["grubbs"]["U"].get<double>(), 0.5944, 5e-5);
  EXPECT_NEAR(s["welch_trimmed"]["p"].get<double>(), 0.007, 5e-4);

  // The other checkpoints (docs/statistics.md's table).
  EXPECT_NEAR(j["stats_by_checkpoint"]["300"]["welch"]["p"].get<double>(), 0.662, 5e-4);
  EXPECT_NEAR(j["stats_by_checkpoint"]["600"]["welch_trimmed"]["p"].get<double>(), 0.0155, 5e-4);
  EXPECT_TRUE(j["stats_victims"].is_null());  // every NC run found 1 victim: no spread
  EXPECT_EQ(j["settings"]["checkpoints_s"], json::array({300, 600, 900}));
  EXPECT_EQ(j["settings"]["runs"], 10);
  EXPECT_TRUE(j["failed"].empty());
}

TEST(Summary, FewRunsGiveNullStatsWithAReason) {
  ExperimentData d = paperData();
  d.context.resize(2);
  const json j = summaryJson(d);
  EXPECT_TRUE(j["stats"].is_null());
  EXPECT_NE(j["stats_note"].get<std::string>().find("context 2 runs"), std::string::npos)
      << j["stats_note"];
}

TEST(Summary, FailedRunsAreListed) {
  ExperimentData d = paperData();
  d.failed.push_back({kContextFree, 7, 2, 0, "ctxsar: broken.pl:2: syntax error"});
  const json j = summaryJson(d, {.monte_carlo_samples = 0});
  ASSERT_EQ(j["failed"].size(), 1u);
  EXPECT_EQ(j["failed"][0]["seed"], 7);
  EXPECT_EQ(j["failed"][0]["exit_code"], 2);
  const auto [settings, failed] = settingsFromSummary(j, "x");
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0].stderr_tail, "ctxsar: broken.pl:2: syntax error");
  EXPECT_EQ(settings.seeds.size(), 10u);
  const std::string md = reportMarkdown(d, j, {});
  EXPECT_NE(md.find("| context_free | 7 | status 2 | ctxsar: broken.pl:2: syntax error |"),
            std::string::npos)
      << md;
}

TEST(Csv, OneRowPerRunWithEmptyCellsForAbsentCheckpoints) {
  ExperimentData d = paperData();
  d.context[0].explored_m2.erase(900);
  const std::string csv = runsCsv(d);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "system,seed,explored_300,explored_600,explored_900,victims_photographed,"
            "victims_reported,time_to_live_s,stalled,fate,distance_m,wall_s");
  std::getline(in, line);
  EXPECT_EQ(line.rfind("context,1,7146.27,10164.50,,3,0,900.0,false,alive,", 0), 0u) << line;
  std::size_t rows = 1;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 20u);
  EXPECT_NE(csv.find("context_free,2,6562.40,6641.47,6641.47,1,0,600.0,true,"), std::string::npos);
}

TEST(Report, Table5MarksStalledRunsFromTheirStallOnAndPrintsThePaperBeside) {
  const ExperimentData d = paperData();
  const std::string md = reportMarkdown(d, summaryJson(d, {.monte_carlo_samples = 0}), {"fig.png"});
  // C3 stalled by 10 min: marked at 10 and 15 min, not at 5 min. No "final" column: the
  // missions ended at the last checkpoint.
  EXPECT_NE(md.find("| 3 | 6918.80 | 7589.00 (stalled) | 7589.00 (stalled) | 2 |"),
            std::string::npos)
      << md;
  // NC1 stalled only by 15 min.
  EXPECT_NE(md.find("| 5692.40 | 10030.20 | 10723.23 (stalled) |"), std::string::npos);
  // The paper's Average row: mean ± MAD (C 15 min: 8730.68 ± 1316.27), beside ours.
  EXPECT_NE(md.find("8730.68 (±1316.27)"), std::string::npos);
  EXPECT_NE(md.find("| paper | 14 min 20 s | 8 min 12 s |"), std::string::npos);
  EXPECT_NE(md.find("Grubbs G | 1.6288 | 1.8126 |"), std::string::npos) << md;
  EXPECT_NE(md.find("![fig.png](fig.png)"), std::string::npos);
  EXPECT_EQ(md.find("Checkpoints not reached"), std::string::npos);
  // The legend once; C3 2 cells; NC1 and NC3 1 cell each; the 7 NC runs stalled by 10 min 2 each.
  EXPECT_EQ(count(md, "(stalled)"), 1u + 2u + 1u + 1u + 7u * 2u);
  EXPECT_EQ(md.find("C final"), std::string::npos);
}

TEST(Report, ShortMissionsSayWhichCheckpointsAreAbsent) {
  ExperimentData d = paperData();
  d.settings.duration_s = 400;
  for (auto* runs : {&d.context, &d.context_free}) {
    for (RunRecord& r : *runs) {
      r.explored_m2.erase(600);
      r.explored_m2.erase(900);
      r.explored_final_m2 = r.explored_m2.at(300) + 10;
    }
  }
  EXPECT_EQ(commonCheckpoints(d), std::vector<int>{300});
  const json j = summaryJson(d, {.monte_carlo_samples = 0});
  EXPECT_EQ(j["stats_sample"], "explored_m2.300");
  const std::string md = reportMarkdown(d, j, {});
  EXPECT_NE(md.find("Checkpoints not reached by every run (the duration is 400 s): 10 min 15 min"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("C 10 min |"), std::string::npos);
  EXPECT_NE(md.find("| C 5 min | C final | C victims |"), std::string::npos);

  for (auto* runs : {&d.context, &d.context_free}) {
    for (RunRecord& r : *runs) r.explored_m2.clear();
  }
  EXPECT_TRUE(commonCheckpoints(d).empty());
  EXPECT_EQ(summaryJson(d, {.monte_carlo_samples = 0})["stats_sample"], "explored_final_m2");
}

TEST(Report, MinutesSeconds) {
  EXPECT_EQ(minutesSeconds(860), "14 min 20 s");
  EXPECT_EQ(minutesSeconds(492), "8 min 12 s");
  EXPECT_EQ(minutesSeconds(59.6), "1 min 0 s");
}

TEST(ReadRunSummary, ReadsTheMissionKeysAndNamesTheFileOnErrors) {
  const fs::path d = tempDir();
  const fs::path good = d / "summary.json";
  std::ofstream(good) << R"({"seed": 4, "duration_s": 600, "explored_m2": {"300": 10.5, "600": 20},
    "explored_final_m2": 21, "explored_timeline": [[0, 0], [10, 5]], "victims_photographed": 2,
    "victims_reported": 1, "time_to_live_s": 512.5, "stalled": true, "fate": "fell_in_hole",
    "distance_m": 40, "wall_s": 3.5, "world": "w", "rules": "r"})";
  const RunRecord r = readRunSummary(good);
  EXPECT_EQ(r.seed, 4u);
  EXPECT_EQ(r.explored_m2.size(), 2u);
  EXPECT_DOUBLE_EQ(r.explored_m2.at(300), 10.5);
  EXPECT_EQ(r.explored_timeline.size(), 2u);
  EXPECT_TRUE(r.stalled);
  EXPECT_EQ(r.fate, "fell_in_hole");
  EXPECT_EQ(r.dir, d);

  const fs::path bad = d / "bad.json";
  std::ofstream(bad) << R"({"seed": 4, "duration_s": 600})";
  try {
    readRunSummary(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: missing key \"explored_m2\""),
              std::string::npos)
        << e.what();
  }
  std::ofstream(d / "half.json") << R"({"seed": 4, "dur)";
  EXPECT_THROW(readRunSummary(d / "half.json"), InputError);
  EXPECT_THROW(readRunSummary(d / "none.json"), InputError);
  fs::remove_all(d);
}

TEST(WriteOutputs, WritesEveryFileAndTheMapCompositeWhenMapsExist) {
  const fs::path d = tempDir();
  ExperimentData data = paperData();
  for (int k = 0; k < 10; ++k) {
    for (auto* runs : {&data.context, &data.context_free}) {
      RunRecord& r = (*runs)[k];
      r.explored_timeline = {
          {0, 0}, {300, r.explored_m2[300]}, {600, r.explored_m2[600]}, {900, r.explored_m2[900]}};
    }
  }
  // A picture to stand for each first run's map.png.
  const fs::path maps = d / "maps";
  for (const char* system : {"c", "nc"}) {
    fs::create_directories(maps / system);
    drawBoxPlots({1, 2, 3}, {2, 3, 4}, "x", maps / system / "map.png");
  }
  data.context[0].dir = maps / "c";
  data.context_free[0].dir = maps / "nc";
  const auto figures = writeOutputs(data, d / "out", {.monte_carlo_samples = 2000});
  ASSERT_EQ(figures.size(), 4u);
  for (const fs::path& f : figures) EXPECT_TRUE(isPng(f)) << f;
  EXPECT_TRUE(fs::exists(d / "out" / "fig_maps.png"));
  for (const char* f : {"runs.csv", "summary.json", "report.md"}) {
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  }
  const json j = json::parse(slurp(d / "out" / "summary.json"));
  EXPECT_EQ(j["systems"]["context"]["runs"].size(), 10u);
  EXPECT_NE(slurp(d / "out" / "report.md").find("![fig_maps.png](fig_maps.png)"),
            std::string::npos);
  fs::remove_all(d);
}

TEST(Figures, EmptySamplesStillDrawAndBadPathsAreInputErrors) {
  const fs::path d = tempDir();
  drawBoxPlots({}, {}, "x", d / "a.png");
  drawNormalFits({5.0}, {}, "x", d / "b.png");
  drawTimelines(ExperimentData{}, d / "c.png");
  for (const char* f : {"a.png", "b.png", "c.png"}) EXPECT_TRUE(isPng(d / f)) << f;
  EXPECT_THROW(drawBoxPlots({1, 2}, {3, 4}, "x", d / "no_dir" / "a.png"), InputError);
  std::ofstream(d / "not.png") << "text";
  EXPECT_THROW(drawMapsSideBySide(d / "not.png", "a", d / "a.png", "b", d / "m.png"), InputError);
  fs::remove_all(d);
}

}  // namespace
}  // namespace ctxsar::experiment

namespace ctxsar::experiment {
namespace {

TEST(Paired, OutcomesInReportOrderThePrimaryFirstWithHolmOverTheSecondaryOnes) {
  const ExperimentData d = paperData();  // seeds 1..10 in both systems: 10 pairs
  const json p = summaryJson(d)["paired"];
  ASSERT_EQ(p["pairs"], 10);
  EXPECT_EQ(p["primary"], "explored_m2.900");
  std::vector<std::string> names;
  for (const json& o : p["outcomes"]) names.push_back(o["name"]);
  EXPECT_EQ(names,
            (std::vector<std::string>{"explored_m2.900", "explored_m2.600", "explored_m2.300",
                                      "time_to_live_s", "victims_photographed"}));
  const json& primary = p["outcomes"][0];
  EXPECT_EQ(primary["role"], "primary");
  EXPECT_FALSE(primary.contains("p_holm"));
  double mc = 0, mnc = 0;
  for (const RunRecord& r : d.context) mc += r.explored_m2.at(900) / 10.0;
  for (const RunRecord& r : d.context_free) mnc += r.explored_m2.at(900) / 10.0;
  EXPECT_NEAR(primary["paired_t"]["mean_diff"].get<double>(), mc - mnc, 1e-9);
  EXPECT_NEAR(primary["relative_effect"]["estimate"].get<double>(), (mc - mnc) / mnc, 1e-12);
  EXPECT_LE(primary["relative_effect"]["low"].get<double>(),
            primary["relative_effect"]["high"].get<double>());
  // Holm over the four secondary outcomes' paired-t p-values.
  std::vector<double> raw;
  for (std::size_t k = 1; k < names.size(); ++k) raw.push_back(p["outcomes"][k]["paired_t"]["p"]);
  const std::vector<double> adjusted = holm(raw);
  for (std::size_t k = 1; k < names.size(); ++k) {
    EXPECT_EQ(p["outcomes"][k]["role"], "secondary");
    EXPECT_DOUBLE_EQ(p["outcomes"][k]["p_holm"].get<double>(), adjusted[k - 1]) << names[k];
  }
  EXPECT_TRUE(p["outcomes"][4].contains("difference"));  // victims: a difference, not a ratio
  ASSERT_TRUE(p.contains("power"));
  EXPECT_EQ(p["power"]["pairs"], 10);
  EXPECT_GT(p["power"]["power"].get<double>(), 0.0);

  const std::string md = reportMarkdown(d, summaryJson(d), {});
  const auto section = md.find("## Paired analysis (per seed)");
  ASSERT_NE(section, std::string::npos);
  EXPECT_LT(md.find("| explored_m2.900 | primary |", section),
            md.find("| explored_m2.600 |", section));
  EXPECT_NE(md.find("Power of the paired t-test", section), std::string::npos);
}

TEST(Paired, FewerThanTwoPairsGiveANote) {
  ExperimentData d = paperData();
  d.context_free.resize(1);
  const json p = summaryJson(d)["paired"];
  EXPECT_EQ(p["pairs"], 1);
  EXPECT_FALSE(p.contains("outcomes"));
  EXPECT_NE(
      reportMarkdown(d, summaryJson(d), {}).find("fewer than 2 seeds finished in both systems"),
      std::string::npos);
}

TEST(Provenance, TheReportPrintsCommitsBuildsAndHashes) {
  ExperimentData d = paperData();
  for (RunRecord& r : d.context) {
    r.commit = "abc123";
    r.build = "RelWithDebInfo, GNU 12.2.0, -O3";
    r.file_sha256 = {{"context.pl", "feed"}};
  }
  const std::string md = reportMarkdown(d, summaryJson(d), {});
  EXPECT_NE(md.find("| commit `abc123` | 10 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| (no provenance recorded) | 10 |"), std::string::npos);
  EXPECT_NE(md.find("| `context.pl` | `feed` |"), std::string::npos);
}

}  // namespace

// --baseline: the third system's runs, its rows, and context against it in "paired.baseline".
TEST(Baseline, PairedAgainstTheBaselineHasPairedsShapeAndTheReportASection) {
  ExperimentData d = paperData();
  d.settings.rules_baseline = "best.pl";
  d.baseline = paperTables().context_free;
  for (RunRecord& r : d.baseline) r.explored_m2.at(900) += 100.0;  // a stronger fixed robot
  const json s = summaryJson(d);
  EXPECT_EQ(s["systems"]["baseline"]["runs"].size(), 10u);
  EXPECT_EQ(s["settings"]["rules_baseline"], "best.pl");
  EXPECT_EQ(s["paired"]["against"], "context_free");
  const json& b = s["paired"]["baseline"];
  EXPECT_EQ(b["against"], "baseline");
  EXPECT_EQ(b["pairs"], 10);
  const json& nc = s["paired"]["outcomes"][0];
  EXPECT_NEAR(b["outcomes"][0]["paired_t"]["mean_diff"].get<double>(),
              nc["paired_t"]["mean_diff"].get<double>() - 100.0, 1e-9);
  EXPECT_EQ(count(runsCsv(d), "\nbaseline,"), 10u);
  const std::string md = reportMarkdown(d, s, {});
  const auto section = md.find("## Against the strongest fixed baseline");
  ASSERT_NE(section, std::string::npos);
  EXPECT_NE(md.find("| outcome | role | pairs | mean C | mean B | C − B (95 % CI)", section),
            std::string::npos);
  // Without a baseline there is neither key nor section.
  const ExperimentData plain = paperData();
  EXPECT_FALSE(summaryJson(plain)["paired"].contains("baseline"));
  EXPECT_EQ(reportMarkdown(plain, summaryJson(plain), {}).find("strongest fixed baseline"),
            std::string::npos);
}

// --worlds generated: per world the pairs on it, and the spread between and within worlds.
TEST(Worlds, PerWorldRowsAndTheSpreadBetweenAndWithinWorlds) {
  ExperimentData d = paperData();  // 10 pairs; put pairs 1-5 on world-1 and 6-10 on world-2
  d.settings.world = kGeneratedWorlds;
  d.settings.pairs_per_world = 5;
  for (auto* runs : {&d.context, &d.context_free})
    for (RunRecord& r : *runs) r.world = r.seed <= 5 ? "out/worlds/world-1" : "out/worlds/world-2";
  const std::vector<WorldRow> rows = worldRows(d);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].world, "world-1");
  EXPECT_EQ(rows[0].pairs, 5u);
  double c = 0, nc = 0;
  for (int k = 0; k < 5; ++k) {
    c += d.context[k].explored_m2.at(900) / 5;
    nc += d.context_free[k].explored_m2.at(900) / 5;
  }
  EXPECT_NEAR(rows[0].mean_c, c, 1e-9);
  EXPECT_NEAR(rows[0].relative_effect, (c - nc) / nc, 1e-12);
  const json w = summaryJson(d)["worlds"];
  EXPECT_EQ(w["worlds"], 2);
  EXPECT_NEAR(w["sd_diff_between_worlds"].get<double>(),
              std::fabs(rows[0].mean_diff - rows[1].mean_diff) / std::sqrt(2.0), 1e-9);
  EXPECT_FALSE(w["sd_diff_within_worlds"].is_null());  // 5 pairs per world
  const std::string md = reportMarkdown(d, summaryJson(d), {});
  EXPECT_NE(md.find("## Worlds"), std::string::npos);
  EXPECT_NE(md.find("| world-2 | 5 |"), std::string::npos);
  // One world: no section.
  EXPECT_FALSE(summaryJson(paperData()).contains("worlds"));
  const fs::path dir = tempDir();
  drawWorldEffects(rows, "explored area at 15 min (m²)", dir / "w.png");
  EXPECT_TRUE(isPng(dir / "w.png"));
}

}  // namespace ctxsar::experiment
