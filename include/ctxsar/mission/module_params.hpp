#pragma once
/// @file
/// Tc/d of the mission: one cycle's decisions turned into each S module's typed parameters.

#include <ctxsar/context/decisions.hpp>
#include <ctxsar/robot/elevation_mapper.hpp>
#include <ctxsar/robot/frontier_explorer.hpp>
#include <ctxsar/robot/navigator.hpp>
#include <ctxsar/robot/occupancy_mapper.hpp>
#include <ctxsar/robot/scan_matcher.hpp>

namespace ctxsar::mission {

/// The victim manager's switches (Table 2, module "victim manager").
struct VictimManagerParams {
  bool multi_photo = false;             ///< several photos from different viewpoints
  bool take_snapshot = false;           ///< photograph from where the robot is, no approach
  bool increase_snap_distance = false;  ///< stand farther off (elevated victims)
  friend bool operator==(const VictimManagerParams&, const VictimManagerParams&) = default;
};

/// Every module's parameters for one context cycle.
struct ModuleParams {
  robot::NavigatorParams navigator;
  robot::OccupancyMapperParams mapper;
  robot::ScanMatcherParams scan_matcher;
  robot::ElevationMapperParams elevation;
  robot::FrontierExplorerParams explorer;
  VictimManagerParams victims;
  bool go_to_comm = false;  ///< drive to the nearest a priori comm point
};

/// Tc/d: the numbers come from Decisions::numeric (max_speed m/s, max_jog rad/s, the weights),
/// the switches from the symbols (finePlanner, true, on). Throws ctxsar::LogicError when a
/// parameter of Table 2 is missing from the schema or a numeric parameter has no number.
ModuleParams moduleParams(const context::Decisions& decisions);

}  // namespace ctxsar::mission
