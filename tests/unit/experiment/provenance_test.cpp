#include <gtest/gtest.h>

#include "support/temp_dir.hpp"

#include <ctxsar/core/error.hpp>
#include <ctxsar/experiment/provenance.hpp>
#include <ctxsar/experiment/report.hpp>

#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using namespace ctxsar::experiment;
using ctxsar::testing::TempDir;

// FIPS 180-2's examples, as sha256sum prints them.
TEST(Provenance, Sha256OfKnownTexts) {
  const TempDir dir("provenance_sha");
  EXPECT_EQ(sha256File(dir.write("empty", "")),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256File(dir.write("abc", "abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256File(dir.write("two_blocks",
                                 "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_THROW(sha256File(dir.path() / "no_such_file"), ctxsar::InputError);
}

TEST(Provenance, RecordsTheBuildAndEveryFileOfTheWorld) {
  const TempDir dir("provenance_world");
  fs::create_directories(dir.path() / "w" / "sub");
  dir.write("w/world.yaml", "start: [0, 0, 0]\n");
  dir.write("w/walls.pgm", "P5\n1 1\n255\n\n");
  dir.write("w/sub/ignored.txt", "not read: not directly in the folder\n");
  const auto files = worldFiles(dir.path() / "w");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "walls.pgm");  // sorted
  EXPECT_TRUE(worldFiles(dir.path() / "no_such_world").empty());

  const BuildInfo build{"0.1.0", "0123abc", true, "RelWithDebInfo", "GNU 12.2.0", "-O3"};
  const auto j = provenanceJson(build, files);
  EXPECT_EQ(j.at("commit"), "0123abc");
  EXPECT_EQ(j.at("tree_modified"), true);
  EXPECT_EQ(j.at("cxx_flags"), "-O3");
  EXPECT_EQ(j.at("files").size(), 2u);
  EXPECT_EQ(j.at("files").at(files[1].lexically_normal().string()), sha256File(files[1]));
}

TEST(Provenance, TheExperimentSumsUpItsMissionsCommitsAndFlagsADifferingFile) {
  ExperimentData data;
  RunRecord a;
  a.commit = "c1";
  a.build = "RelWithDebInfo, GNU 12.2.0, -O3";
  a.file_sha256 = {{"rules.pl", "aa"}, {"world.yaml", "bb"}};
  RunRecord b = a;
  b.tree_modified = true;
  b.file_sha256["rules.pl"] = "cc";
  RunRecord old;  // an older ctxsar recorded none
  data.context = {a, b};
  data.context_free = {old};
  const auto p = provenanceSummary(data);
  EXPECT_EQ(p.at("commits").at("c1"), 1);
  EXPECT_EQ(p.at("commits").at("c1+modified"), 1);
  EXPECT_EQ(p.at("builds").at("RelWithDebInfo, GNU 12.2.0, -O3"), 2);
  EXPECT_EQ(p.at("files").at("world.yaml"), "bb");
  EXPECT_EQ(p.at("files").at("rules.pl"), "differs between missions");
  EXPECT_EQ(p.at("missions_without_provenance"), 1);
}
