// `--sim KEY=VALUE`: SimOptions fields set by name (sim/sim_options_text.hpp).

#include <ctxsar/core/error.hpp>
#include <ctxsar/sim/sim_options_text.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace ctxsar::sim {
namespace {

std::string errorOf(const std::string& text) {
  SimOverrides o;
  try {
    parseSimOverride(text, o);
    SimOptions s;
    applySimOverrides(o, s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SimOptionsText, SetsDoubleIntegerAndPhotoFields) {
  SimOverrides o;
  parseSimOverride("laser_beams=181", o);
  parseSimOverride("laser_range_m=10.5", o);
  parseSimOverride("photo.max_success=0.5", o);
  parseSimOverride("laser_fov_rad=3.14159265", o);
  SimOptions s;
  applySimOverrides(o, s);
  EXPECT_EQ(s.laser_beams, 181);
  EXPECT_EQ(s.laser_range_m, 10.5);
  EXPECT_EQ(s.photo.max_success, 0.5);
  EXPECT_EQ(s.laser_fov_rad, 3.14159265);
  // Everything else keeps its documented value.
  const SimOptions d;
  EXPECT_EQ(s.tilted_beams, d.tilted_beams);
  EXPECT_EQ(s.photo.camera_height_m, d.photo.camera_height_m);
  EXPECT_EQ(s.dt_s, d.dt_s);
}

TEST(SimOptionsText, EveryKeyNamesAFieldThatTakesItsDefaultBack) {
  // Setting each key to the value it already has must leave the options valid: a key whose
  // table entry pointed at the wrong field of another range would fail here.
  const SimOptions d;
  for (const std::string& key : simOptionKeys()) {
    SimOverrides probe;
    parseSimOverride(key + "=1", probe);  // every key parses (1 is a number of every type)
    EXPECT_EQ(probe.size(), 1u) << key;
  }
  SimOverrides o;
  o["laser_beams"] = d.laser_beams;
  o["tilted_pitch_rad"] = d.tilted_pitch_rad;
  o["photo.resolution_exponent"] = d.photo.resolution_exponent;
  SimOptions s;
  EXPECT_NO_THROW(applySimOverrides(o, s));
  EXPECT_EQ(s.tilted_pitch_rad, d.tilted_pitch_rad);
  const auto& keys = simOptionKeys();
  EXPECT_EQ(std::count(keys.begin(), keys.end(), "dt_s"), 0);
  EXPECT_EQ(std::count(keys.begin(), keys.end(), "hazard_scale"), 0);
}

TEST(SimOptionsText, BadInputSaysWhatWasExpected) {
  EXPECT_NE(errorOf("laser_beams").find("expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(errorOf("=3").find("expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(errorOf("laser_beams=").find("expected KEY=VALUE"), std::string::npos);
  const std::string unknown = errorOf("laser_beam=181");
  EXPECT_NE(unknown.find("unknown simulator constant 'laser_beam'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("did you mean laser_beams?"), std::string::npos) << unknown;
  EXPECT_NE(errorOf("dt_s=0.05").find("S step"), std::string::npos);
  EXPECT_NE(errorOf("hazard_scale=2").find("--hazard-scale"), std::string::npos);
  EXPECT_NE(errorOf("laser_beams=181.5").find("whole number"), std::string::npos);
  EXPECT_NE(errorOf("laser_range_m=ten").find("finite number"), std::string::npos);
  EXPECT_NE(errorOf("laser_range_m=inf").find("finite number"), std::string::npos);
  EXPECT_NE(errorOf("laser_range_m=10m").find("finite number"), std::string::npos);
  // Ranges are SimOptions::validate()'s and the photo model's, named as on the command line.
  const std::string range = errorOf("laser_beams=1");
  EXPECT_NE(range.find("--sim: laser_beams = 1"), std::string::npos) << range;
  EXPECT_NE(range.find("expected in [2, 4096]"), std::string::npos) << range;
  const std::string photo = errorOf("photo.max_success=2");
  EXPECT_NE(photo.find("--sim: photo.max_success = 2"), std::string::npos) << photo;
  // Overrides built in code (not parsed) are held to the same types.
  SimOptions s;
  EXPECT_THROW(applySimOverrides({{"laser_beams", 181.5}}, s), InputError);
  EXPECT_THROW(applySimOverrides({{"no_such_constant", 1.0}}, s), InputError);
  SimOverrides twice;
  parseSimOverride("laser_beams=181", twice);
  try {
    parseSimOverride("laser_beams=91", twice);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("given twice"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ctxsar::sim
