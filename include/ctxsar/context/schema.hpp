#pragma once
/// @file
/// The parameters the context layer decides (prolog/lib/schema.pl) and the Tc/d table that maps
/// their symbols to numbers (prolog/lib/tcd.pl), as the C++ side holds them.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ctxsar::context {

/// When a parameter is decided: once per cycle, or per frontier with frontier(F) bound.
enum class ParamScope { Cycle, Frontier };

/// One value of a parameter's domain, with its Tc/d number when it has one.
struct ParamValue {
  std::string symbol;              ///< as written in rules, e.g. "highSpeed"
  std::optional<double> numeric;   ///< Tc/d's number, or empty for a categorical value
  std::string unit;                ///< e.g. "m/s"; empty for categorical values
};

struct ParamSpec {
  std::string name;     ///< e.g. "max_speed"
  std::string module;   ///< the S module that takes it, e.g. "navigator"
  std::vector<ParamValue> domain;
  int default_index = 0;  ///< index into domain
  ParamScope scope = ParamScope::Cycle;

  /// Index of a symbol in the domain, or -1.
  int indexOf(std::string_view symbol) const;
};

/// Immutable after construction; thread-safe to read.
class Schema {
 public:
  explicit Schema(std::vector<ParamSpec> params);
  const std::vector<ParamSpec>& params() const { return params_; }
  /// Index of a parameter by name, or -1.
  int indexOf(std::string_view name) const;
  const ParamSpec& at(int index) const { return params_.at(static_cast<std::size_t>(index)); }
  /// Indices of the per-cycle parameters, and of the per-frontier ones, in schema order.
  const std::vector<int>& cycleParams() const { return cycle_; }
  const std::vector<int>& frontierParams() const { return frontier_; }

 private:
  std::vector<ParamSpec> params_;
  std::vector<int> cycle_;
  std::vector<int> frontier_;
};

}  // namespace ctxsar::context
