#pragma once
/// @file
/// SimOptions fields set by name from text: `ctxsar run --sim KEY=VALUE` and the experiment's
/// `--sim` (docs/simulation.md, "Changing a constant"). A key is the field's name in SimOptions
/// and in docs/simulation.md's tables (`laser_beams`, `laser_range_m`), or `photo.` and a
/// PhotoModelOptions field (`photo.max_success`).

#include <ctxsar/sim/simulator.hpp>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace ctxsar::sim {

/// Overrides of SimOptions fields: key → value, each key once, in the key's own unit.
using SimOverrides = std::map<std::string, double>;

/// The keys setSimOption() accepts, in SimOptions' declaration order. Left out: `dt_s` (the
/// mission's S step, `MissionOptions::s_step_s`), `hazard_scale` (`--hazard-scale`) and the
/// one boolean, `comm_requires_line_of_sight`.
const std::vector<std::string>& simOptionKeys();

/// The value of the field `key` in `options` (an integer field as a double). Throws
/// ctxsar::InputError for an unknown key.
double simOptionValue(const SimOptions& options, std::string_view key);

/// Parses "KEY=VALUE" into `into` (VALUE a finite number; an integer for an integer field).
/// Throws ctxsar::InputError saying what was expected for a missing '=', an unknown key (with
/// the closest known one), a value that is not a number of the field's type, or a key given
/// twice. Ranges are checked by applySimOverrides().
void parseSimOverride(std::string_view text, SimOverrides& into);

/// Sets each overridden field of `options`, then checks every field's range (SimOptions::
/// validate(), PhotoModel's). Throws ctxsar::InputError naming the key and the accepted range.
void applySimOverrides(const SimOverrides& overrides, SimOptions& options);

}  // namespace ctxsar::sim
