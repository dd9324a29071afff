#pragma once
/// @file
/// What a context cycle decides: for each parameter, its value and the rule that decided it.

#include <ctxsar/context/schema.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ctxsar::context {

/// One parameter's decision. Indices refer to the Schema the decisions were made with.
struct Decision {
  int param = -1;   ///< index in Schema::params()
  int value = -1;   ///< index in ParamSpec::domain
  int line = 0;     ///< line of the deciding rule in the rule file, 0 for the schema's default
  std::string bindings;  ///< the condition's variable bindings ("['T'=312.0]"), when asked for
  friend bool operator==(const Decision&, const Decision&) = default;
};

/// The per-frontier parameters decided for one frontier.
struct FrontierDecisions {
  int frontier_id = 0;
  std::vector<Decision> decisions;
  friend bool operator==(const FrontierDecisions&, const FrontierDecisions&) = default;
};

/// A whole cycle's decisions.
struct Decisions {
  std::shared_ptr<const Schema> schema;
  std::string rules_file;   ///< the rule file that decided, for "file:line"
  double time_s = 0.0;      ///< the snapshot's time
  std::vector<Decision> params;  ///< the per-cycle parameters, in schema order
  std::vector<FrontierDecisions> frontiers;

  /// The decision of a per-cycle parameter by name, or nullptr.
  const Decision* find(std::string_view param) const;
  /// The decided symbol of a per-cycle parameter; throws ctxsar::LogicError for an unknown name.
  const std::string& symbol(std::string_view param) const;
  /// Tc/d's number for the decided value, or empty for a categorical value.
  std::optional<double> numeric(std::string_view param) const;
  /// "file:line" of the deciding rule, or "default".
  std::string ruleOf(const Decision& d) const;
  /// The decision for one frontier's per-frontier parameter, or nullptr.
  const Decision* frontierDecision(int frontier_id, std::string_view param) const;
  /// Symbol and spec helpers.
  const ParamSpec& spec(const Decision& d) const { return schema->at(d.param); }
  const ParamValue& value(const Decision& d) const { return spec(d).domain.at(static_cast<std::size_t>(d.value)); }
};

/// The schema's defaults for every parameter (what a context-free robot runs with).
Decisions defaultDecisions(std::shared_ptr<const Schema> schema);

}  // namespace ctxsar::context
