#pragma once
/// @file
/// Internal (not installed): the nav2 map keys read from a YAML mapping, so that a priori maps
/// and worlds can embed them and still report errors at their own file:line.

#include <ctxsar/world/nav2_map.hpp>

#include "yaml_util.hpp"

namespace ctxsar::world::detail {

/// Reads the nav2 keys from `map` (a mapping in doc), as nav2's loadMapYaml does: image,
/// resolution, origin, negate, occupied_thresh and free_thresh are required, mode defaults to
/// trinary. Other keys are ignored here (callers reject them where their format is strict).
Nav2MapMetadata readNav2Keys(const YamlDoc& doc, const YAML::Node& map);

}  // namespace ctxsar::world::detail
