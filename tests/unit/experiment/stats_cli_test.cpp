// `ctxsar stats` run as a process (the binary's path comes from CTXSAR_BINARY): its JSON on the
// paper's data, its table, and exit code 2 with a message on stderr for bad input and usage.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

const std::filesystem::path kData = std::filesystem::path(CTXSAR_TEST_DATA_DIR) / "stats";

struct Result {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Runs `ctxsar <args>` with stdout and stderr captured in files.
Result ctxsar(const std::string& args) {
  const auto dir = std::filesystem::path(::testing::TempDir()) /
                   ("ctxsar_stats_cli_" +
                    std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  std::filesystem::create_directories(dir);
  const auto out = dir / "stdout";
  const auto err = dir / "stderr";
  const std::string command =
      quote(CTXSAR_BINARY) + " " + args + " >" + quote(out.string()) + " 2>" + quote(err.string());
  const int status = std::system(command.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove_all(dir);
  return r;
}

std::string data(const char* name) { return quote((kData / name).string()); }

TEST(StatsCli, JsonOnThePaperFifteenMinuteColumns) {
  const Result r =
      ctxsar("stats " + data("paper_c_15min.txt") + " " + data("paper_nc_15min.txt") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);

  EXPECT_EQ(j["a"]["n"], 10);
  EXPECT_NEAR(j["a"]["mean"].get<double>(), 8730.68, 1e-6);
  EXPECT_NEAR(j["a"]["mad"].get<double>(), 1316.27, 1e-6);
  EXPECT_NEAR(j["a"]["sd"].get<double>(), 1708.8883, 1e-4);
  EXPECT_NEAR(j["a"]["lilliefors_p"].get<double>(), 0.3692, 0.005);
  EXPECT_EQ(j["a"]["grubbs"]["index"], 4);
  EXPECT_DOUBLE_EQ(j["a"]["grubbs"]["value"].get<double>(), 5947.27);
  EXPECT_NEAR(j["a"]["grubbs"]["G"].get<double>(), 1.6288, 5e-5);
  EXPECT_NEAR(j["a"]["grubbs"]["U"].get<double>(), 0.6725, 5e-5);
  EXPECT_NEAR(j["a"]["grubbs"]["p"].get<double>(), 0.4192, 5e-5);

  EXPECT_NEAR(j["b"]["mean"].get<double>(), 7183.994, 1e-6);
  EXPECT_GT(j["b"]["lilliefors_p"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["b"]["lilliefors"]["p_capped"].get<double>(), 0.5);
  EXPECT_EQ(j["b"]["grubbs"]["index"], 1);
  EXPECT_NEAR(j["b"]["grubbs"]["G"].get<double>(), 1.8126, 5e-5);
  EXPECT_NEAR(j["b"]["grubbs"]["U"].get<double>(), 0.5944, 5e-5);
  EXPECT_NEAR(j["b"]["grubbs"]["p"].get<double>(), 0.2384, 5e-5);

  EXPECT_NEAR(j["welch_trimmed"]["p"].get<double>(), 0.007, 5e-4);
  EXPECT_GT(j["welch_trimmed"]["t"].get<double>(), 0.0);
  EXPECT_GT(j["welch_trimmed"]["df"].get<double>(), 0.0);
  EXPECT_NEAR(j["welch"]["p"].get<double>(), 0.0760, 5e-4);
}

TEST(StatsCli, JsonIsDeterministic) {
  const std::string args =
      "stats " + data("paper_c_10min.txt") + " " + data("paper_nc_10min.txt") + " --json";
  const Result first = ctxsar(args);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(ctxsar(args).out, first.out);
}

TEST(StatsCli, TableIsReadable) {
  const Result r = ctxsar("stats " + data("paper_c_15min.txt") + " " + data("paper_nc_15min.txt"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* text :
       {"mean", "8730.6800", "Grubbs G", "1.6288", "0.4192", "Welch", "without A[4] and B[1]"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text << "\n" << r.out;
  }
  EXPECT_FALSE(nlohmann::json::accept(r.out));
}

TEST(StatsCli, NonNumericLineIsExit2WithFileAndLine) {
  const Result r =
      ctxsar("stats " + data("bad_word.txt") + " " + data("paper_nc_15min.txt") + " --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("bad_word.txt:5: expected a number, got 'abc'"), std::string::npos) << r.err;
}

TEST(StatsCli, NumberWithUnitIsExit2) {
  const Result r = ctxsar("stats " + data("paper_c_15min.txt") + " " + data("bad_unit.txt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad_unit.txt:3: expected a number, got '3.0 m2'"), std::string::npos)
      << r.err;
}

TEST(StatsCli, FewerThanThreeValuesIsExit2) {
  const Result r = ctxsar("stats " + data("too_few.txt") + " " + data("paper_nc_15min.txt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("too_few.txt: expected at least 3 numbers, got 2"), std::string::npos)
      << r.err;
}

TEST(StatsCli, ConstantSampleIsExit2NamingTheFile) {
  const Result r =
      ctxsar("stats " + data("paper_c_15min.txt") + " " + data("constant.txt") + " --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("constant.txt: all values are equal"), std::string::npos) << r.err;
}

TEST(StatsCli, MissingFileIsExit2) {
  const Result r = ctxsar("stats " + data("no_such_file.txt") + " " + data("paper_nc_15min.txt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_such_file.txt"), std::string::npos) << r.err;
}

TEST(StatsCli, MissingArgumentIsExit2) {
  const Result r = ctxsar("stats " + data("paper_c_15min.txt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(r.err.empty());
}

TEST(StatsCli, NegativeSeedIsExit2) {
  const Result r = ctxsar("stats " + data("paper_c_15min.txt") + " " + data("paper_nc_15min.txt") +
                          " --seed -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("non-negative"), std::string::npos) << r.err;
}

TEST(StatsCli, SeedAndSampleCountChangeOnlyTheMonteCarloP) {
  const Result r = ctxsar("stats " + data("paper_c_15min.txt") + " " + data("paper_nc_15min.txt") +
                          " --json --seed 7 --lilliefors-samples 5000");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["a"]["lilliefors"]["seed"], 7);
  EXPECT_EQ(j["a"]["lilliefors"]["samples"], 5000);
  EXPECT_NEAR(j["a"]["lilliefors_p"].get<double>(), 0.37, 0.03);
  EXPECT_NEAR(j["a"]["grubbs"]["p"].get<double>(), 0.4192, 5e-5);
}

TEST(StatsCli, HelpIsExit0) {
  const Result r = ctxsar("stats --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--json"), std::string::npos) << r.out;
}

}  // namespace
