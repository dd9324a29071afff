// Reading sample files for `ctxsar stats`: the shipped paper data and every kind of bad input.

#include <ctxsar/experiment/sample_file.hpp>

#include <ctxsar/core/error.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ctxsar::experiment {
namespace {

const std::filesystem::path kData = std::filesystem::path(CTXSAR_TEST_DATA_DIR) / "stats";

class SampleFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("ctxsar_sample_file_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& text) {
    const auto path = dir_ / "sample.txt";
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  /// The InputError readSampleFile throws on `text`.
  InputError errorOf(const std::string& text) {
    try {
      readSampleFile(write(text));
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no InputError for: " << text;
    return InputError("", 0, "");
  }

  std::filesystem::path dir_;
};

TEST_F(SampleFileTest, ReadsThePaperColumns) {
  EXPECT_EQ(readSampleFile(kData / "paper_c_15min.txt"),
            (std::vector<double>{10276.7, 8541.6, 7589, 5947.27, 8766.03, 8109.8, 11071.57, 7520.93,
                                 8094.13, 11389.77}));
  EXPECT_EQ(readSampleFile(kData / "paper_nc_15min.txt"),
            (std::vector<double>{10723.23, 6641.47, 4426.9, 7342.63, 9341.5, 7968.27, 6103.77,
                                 4935.9, 8267.7, 6088.57}));
  for (const char* name :
       {"paper_c_5min.txt", "paper_c_10min.txt", "paper_nc_5min.txt", "paper_nc_10min.txt"}) {
    EXPECT_EQ(readSampleFile(kData / name).size(), 10u) << name;
  }
}

TEST_F(SampleFileTest, SkipsBlankAndCommentLinesAndSurroundingSpace) {
  EXPECT_EQ(readSampleFile(write("# header\n\n  1.5 \r\n\t# indented comment\n+2\n-3e2\r\n   \n4")),
            (std::vector<double>{1.5, 2, -300, 4}));
}

TEST_F(SampleFileTest, BadLineNamesFileLineAndText) {
  const InputError e = errorOf("1\n2\n# c\n\nabc\n3\n");
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.message(), "expected a number, got 'abc'");
  EXPECT_NE(std::string(e.what()).find("sample.txt:5: expected a number, got 'abc'"),
            std::string::npos);
}

TEST_F(SampleFileTest, RejectsPartialNumbersAndNonFiniteValues) {
  for (const char* bad :
       {"3.0 m2", "1,5", "12abc", "nan", "inf", "-inf", "+-1", "+", "1 2", "0x10"}) {
    const InputError e = errorOf(std::string("1\n2\n") + bad + "\n4\n");
    EXPECT_EQ(e.line(), 3) << bad;
    EXPECT_EQ(e.message(), "expected a number, got '" + std::string(bad) + "'");
  }
}

TEST_F(SampleFileTest, TooFewNumbersIsAnError) {
  const InputError e = errorOf("# two\n1\n2\n");
  EXPECT_EQ(e.line(), 0);
  EXPECT_EQ(e.message(), "expected at least 3 numbers, got 2");
  EXPECT_EQ(readSampleFile(write("1\n2\n"), 2).size(), 2u);
}

TEST_F(SampleFileTest, MissingFileAndDirectoryAreErrors) {
  EXPECT_THROW(readSampleFile(dir_ / "does_not_exist.txt"), InputError);
  EXPECT_THROW(readSampleFile(dir_), InputError);
}

TEST_F(SampleFileTest, ShippedBadInputsAreRejected) {
  EXPECT_THROW(readSampleFile(kData / "bad_word.txt"), InputError);
  EXPECT_THROW(readSampleFile(kData / "bad_unit.txt"), InputError);
  EXPECT_THROW(readSampleFile(kData / "too_few.txt"), InputError);
}

}  // namespace
}  // namespace ctxsar::experiment
