#include <ctxsar/experiment/stats_json.hpp>

#include <cmath>

namespace ctxsar::experiment {
namespace {

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json sampleJson(const SampleReport& s) {
  return {{"n", s.stats.n},
          {"mean", s.stats.mean},
          {"mad", s.stats.mad},
          {"sd", s.stats.sd},
          {"lilliefors_p", number(s.lilliefors.p_monte_carlo)},
          {"lilliefors",
           {{"D", s.lilliefors.d},
            {"p_monte_carlo", number(s.lilliefors.p_monte_carlo)},
            {"p_capped", number(s.lilliefors.p_capped)},
            {"p_dallal_wilkinson", s.lilliefors.p_dallal_wilkinson},
            {"samples", s.lilliefors.samples},
            {"seed", s.lilliefors.seed}}},
          {"grubbs",
           {{"index", s.grubbs.index},
            {"value", s.grubbs.value},
            {"G", s.grubbs.g},
            {"U", s.grubbs.u},
            {"t", number(s.grubbs.t)},
            {"p", s.grubbs.p}}}};
}

nlohmann::json welchJson(const WelchResult& w) { return {{"t", w.t}, {"df", w.df}, {"p", w.p}}; }

}  // namespace

nlohmann::json toJson(const TwoSampleReport& report) {
  return {{"a", sampleJson(report.a)},
          {"b", sampleJson(report.b)},
          {"welch", welchJson(report.welch)},
          {"welch_trimmed", welchJson(report.welch_trimmed)}};
}

}  // namespace ctxsar::experiment
