#include <ctxsar/context/decisions.hpp>
#include <ctxsar/context/schema.hpp>
#include <ctxsar/core/error.hpp>

namespace ctxsar::context {

int ParamSpec::indexOf(std::string_view symbol) const {
  for (std::size_t i = 0; i < domain.size(); ++i)
    if (domain[i].symbol == symbol) return static_cast<int>(i);
  return -1;
}

Schema::Schema(std::vector<ParamSpec> params) : params_(std::move(params)) {
  for (std::size_t i = 0; i < params_.size(); ++i) {
    const auto& p = params_[i];
    if (p.domain.empty() || p.default_index < 0 || p.default_index >= static_cast<int>(p.domain.size()))
      throw LogicError("schema: parameter " + p.name + " has no valid default");
    (p.scope == ParamScope::Cycle ? cycle_ : frontier_).push_back(static_cast<int>(i));
  }
}

int Schema::indexOf(std::string_view name) const {
  for (std::size_t i = 0; i < params_.size(); ++i)
    if (params_[i].name == name) return static_cast<int>(i);
  return -1;
}

const Decision* Decisions::find(std::string_view param) const {
  for (const auto& d : params)
    if (schema->at(d.param).name == param) return &d;
  return nullptr;
}

const std::string& Decisions::symbol(std::string_view param) const {
  const Decision* d = find(param);
  if (!d) throw LogicError("no decision for parameter '" + std::string(param) + "'");
  return value(*d).symbol;
}

std::optional<double> Decisions::numeric(std::string_view param) const {
  const Decision* d = find(param);
  if (!d) throw LogicError("no decision for parameter '" + std::string(param) + "'");
  return value(*d).numeric;
}

std::string Decisions::ruleOf(const Decision& d) const {
  if (d.line <= 0) return "default";
  return rules_file + ":" + std::to_string(d.line);
}

const Decision* Decisions::frontierDecision(int frontier_id, std::string_view param) const {
  for (const auto& f : frontiers) {
    if (f.frontier_id != frontier_id) continue;
    for (const auto& d : f.decisions)
      if (schema->at(d.param).name == param) return &d;
  }
  return nullptr;
}

Decisions defaultDecisions(std::shared_ptr<const Schema> schema) {
  Decisions out;
  for (int i : schema->cycleParams()) out.params.push_back({i, schema->at(i).default_index, 0, {}});
  out.schema = std::move(schema);
  return out;
}

}  // namespace ctxsar::context
