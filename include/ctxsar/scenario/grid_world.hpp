#pragma once
/// @file
/// Turns a scenario's inline grid (GridSpec) into a world folder the mission loads like any
/// other: world.yaml with walls, roughness and holes layers, victims and stations, and the a
/// priori map (apriori.yaml: all-unknown occupancy, the mobility and victims layers, the
/// stations as comm points). Legend of the rows (docs/scenarios.md):
///
///   `#` wall   `.` floor   `r` rough floor (roughness 0.5)   `R` rubble (roughness 1)
///   `H` hole   `V` victim on the floor   `E` elevated victim (z = 1.2 m)
///   `C` communication station (range comm_range_m; also an a priori comm point)
///
/// and of the a priori layers: `e` easy, `m` medium, `h` hard, `?` unknown.

#include <ctxsar/scenario/scenario.hpp>

#include <filesystem>
#include <string_view>

namespace ctxsar::scenario {

/// Characters allowed in GridSpec::rows and in the a priori layers.
inline constexpr std::string_view kGridRowChars = "#.rRHVEC";
inline constexpr std::string_view kGridZoneChars = "emh?";
/// Height above the ground of an `E` victim (m): above victimElevation's 0.5 m of context.pl.
inline constexpr double kElevatedVictimZ_m = 1.2;
/// The walls' cells are at most this fine (m): a cell of the grid is split into square pixels.
inline constexpr double kGridWallsResolutionM = 0.1;

/// Writes the world into `dir` (created; files overwritten). The grid must be valid (as
/// Scenario::load leaves it): throws ctxsar::LogicError otherwise, ctxsar::InputError when a
/// file cannot be written.
void writeGridWorld(const GridSpec& grid, const sim::Pose2& start,
                    const std::filesystem::path& dir);

}  // namespace ctxsar::scenario
