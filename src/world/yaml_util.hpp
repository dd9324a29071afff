#pragma once
/// @file
/// Internal (not installed): reading YAML with errors that name file:line. Shared by the world
/// layer and the simulator's world loader; keeps yaml-cpp out of every public header.

#include <yaml-cpp/yaml.h>

#include <array>
#include <ctxsar/core/error.hpp>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

namespace ctxsar::world::detail {

/// 1-based line of a node, or 0 when the node has no position (undefined or built in memory).
int lineOf(const YAML::Node& node);

/// A YAML document being read: the file (for messages) and its root node.
struct YamlDoc {
  std::filesystem::path file;
  YAML::Node root;

  /// Throws InputError with file:line naming what is wrong at `node`.
  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const;
};

/// Loads a YAML file. Throws InputError on a missing file or a syntax error (with its line).
YamlDoc loadYamlFile(const std::filesystem::path& file);

/// `node` must be a mapping; `what` names it in the message ("the map file", "walls").
void requireMap(const YamlDoc& doc, const YAML::Node& node, const std::string& what);
/// Rejects every key of `map` not in `allowed`, naming the key, its line and the allowed keys.
void rejectUnknownKeys(const YamlDoc& doc, const YAML::Node& map,
                       std::initializer_list<const char*> allowed, const std::string& what);
/// map[key], or throws "missing key 'key'" at the map's line.
YAML::Node requireKey(const YamlDoc& doc, const YAML::Node& map, const char* key);

double asDouble(const YamlDoc& doc, const YAML::Node& node, const std::string& what);
/// A finite number.
double asFinite(const YamlDoc& doc, const YAML::Node& node, const std::string& what);
int asInt(const YamlDoc& doc, const YAML::Node& node, const std::string& what);
bool asBool(const YamlDoc& doc, const YAML::Node& node, const std::string& what);
std::string asString(const YamlDoc& doc, const YAML::Node& node, const std::string& what);
/// A sequence of exactly `n` finite numbers; `shape` names them for the message ("[x_m, y_m]").
std::vector<double> asFiniteVector(const YamlDoc& doc, const YAML::Node& node, std::size_t n,
                                   const std::string& what, const std::string& shape);

/// A number as a person would write it (19.75, 0.05, 1e+06), for messages.
std::string formatNumber(double v);

/// A path given in the YAML, resolved against the YAML file's folder when relative.
std::filesystem::path resolvePath(const YamlDoc& doc, const std::string& path);

}  // namespace ctxsar::world::detail
