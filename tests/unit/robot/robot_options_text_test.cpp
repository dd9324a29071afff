// `--robot KEY=VALUE`: S module options set by name (robot/robot_options_text.hpp).

#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/robot_options_text.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace ctxsar::robot {
namespace {

std::string errorOf(const std::string& text) {
  RobotOverrides o;
  try {
    parseRobotOverride(text, o);
    NavigatorOptions n;
    applyRobotOverrides(o, n);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotOptionsText, SetsSwitchesNumbersAndWholeNumbers) {
  RobotOverrides o;
  parseRobotOverride("navigator.stall_recovery=0", o);
  parseRobotOverride("navigator.backup_distance_m=0.5", o);
  parseRobotOverride("navigator.recovery_after_failures=5", o);
  NavigatorOptions n;
  ASSERT_TRUE(n.stall_recovery);  // on by default: every rule set drives the same robot
  applyRobotOverrides(o, n);
  EXPECT_FALSE(n.stall_recovery);
  EXPECT_EQ(n.backup_distance_m, 0.5);
  EXPECT_EQ(n.recovery_after_failures, 5);
  const NavigatorOptions d;
  EXPECT_EQ(n.spin_rad, d.spin_rad);  // the others keep their documented values
  EXPECT_EQ(robotOptionKeys().front(), "navigator.replan_retry_period_s");
}

TEST(RobotOptionsText, BadInputSaysWhatWasExpected) {
  EXPECT_NE(errorOf("navigator.stall_recovery").find("expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(errorOf("navigator.stall_recovry=0").find("(did you mean navigator.stall_recovery?)"),
            std::string::npos);
  EXPECT_NE(errorOf("navigator.stall_recovery=yes").find("is a switch: 0 (off) or 1 (on)"),
            std::string::npos);
  EXPECT_NE(errorOf("navigator.recovery_after_failures=2.5").find("is a whole number"),
            std::string::npos);
  EXPECT_NE(errorOf("navigator.backup_speed_mps=fast").find("expected a finite number"),
            std::string::npos);
  EXPECT_NE(errorOf("navigator.backup_speed_mps=0")
                .find("--robot: navigator.backup_speed_mps must be positive"),
            std::string::npos);
  RobotOverrides o;
  parseRobotOverride("navigator.spin_rad=3", o);
  EXPECT_THROW(parseRobotOverride("navigator.spin_rad=4", o), InputError);  // given twice
}

}  // namespace
}  // namespace ctxsar::robot
