#pragma once
/// @file
/// S module options set by name from text: `ctxsar run --robot KEY=VALUE` and the experiment's
/// `--robot` (docs/navigation.md, "Robot options"). They configure the robot, the same for every
/// rule set, as `--sim` configures the simulator. A key is a module and a field of its options
/// struct: `navigator.stall_recovery` (NavigatorOptions::stall_recovery).

#include <ctxsar/robot/navigator.hpp>

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace ctxsar::robot {

/// Overrides of S module options: key → value, each key once; a switch is 0 or 1.
using RobotOverrides = std::map<std::string, double>;

/// The keys parseRobotOverride() accepts, in declaration order.
const std::vector<std::string>& robotOptionKeys();

/// Parses "KEY=VALUE" into `into`. Throws ctxsar::InputError saying what was expected for a
/// missing '=', an unknown key (with the closest known one), a value that is not a number of
/// the field's type (0 or 1 for a switch), or a key given twice. Ranges are checked by
/// applyRobotOverrides().
void parseRobotOverride(std::string_view text, RobotOverrides& into);

/// Sets each overridden field of `navigator`, then validates it. Throws ctxsar::InputError naming
/// the key and the accepted range.
void applyRobotOverrides(const RobotOverrides& overrides, NavigatorOptions& navigator);

}  // namespace ctxsar::robot
