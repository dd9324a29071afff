// One table over several experiments: the sensitivity study (docs/experiments.md).

#include <ctxsar/experiment/condition_table.hpp>

#include <ctxsar/core/error.hpp>
#include <ctxsar/experiment/stats.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace ctxsar::experiment {
namespace {

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string pText(double p) {
  if (!std::isfinite(p)) return "n/a";
  return p < 0.001 ? "< 0.001" : fixed(p, p < 0.1 ? 3 : 2);
}

std::string clockText(double s) {
  if (!std::isfinite(s)) return "n/a";
  const long t = std::lround(s);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

double meanOf(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double madOf(const std::vector<double>& v) {
  const double m = meanOf(v);
  if (v.empty()) return m;
  double s = 0;
  for (double x : v) s += std::abs(x - m);
  return s / static_cast<double>(v.size());
}

template <typename F>
std::vector<double> column(const std::vector<RunRecord>& runs, F f) {
  std::vector<double> v;
  for (const RunRecord& r : runs) v.push_back(f(r));
  return v;
}

}  // namespace

ConditionRow conditionRow(const std::string& condition, const ExperimentData& d) {
  ConditionRow row;
  row.condition = condition;
  row.settings = d.settings;
  const std::vector<int> checkpoints = commonCheckpoints(d);
  const auto [label, a] = headlineSample(d.context, checkpoints);
  const std::vector<double> b = headlineSample(d.context_free, checkpoints).second;
  row.sample = label;
  row.n_context = a.size();
  row.n_free = b.size();
  row.context_mean_m2 = meanOf(a);
  row.context_mad_m2 = madOf(a);
  row.free_mean_m2 = meanOf(b);
  row.free_mad_m2 = madOf(b);
  row.difference_pct = 100.0 * (row.context_mean_m2 - row.free_mean_m2) / row.free_mean_m2;
  row.welch_p = std::nan("");
  try {
    row.welch_p = welch(a, b).p;
  } catch (const InputError&) {
    // too few runs or no spread: reported as n/a
  }
  for (const RunRecord& r : d.context) row.stalled_context += r.stalled ? 1 : 0;
  for (const RunRecord& r : d.context_free) row.stalled_free += r.stalled ? 1 : 0;
  const auto victims = [](const RunRecord& r) { return double(r.victims_photographed); };
  const auto ttl = [](const RunRecord& r) { return r.time_to_live_s; };
  row.victims_context = meanOf(column(d.context, victims));
  row.victims_free = meanOf(column(d.context_free, victims));
  row.ttl_context_s = meanOf(column(d.context, ttl));
  row.ttl_free_s = meanOf(column(d.context_free, ttl));
  row.failed = d.failed.size();
  return row;
}

std::string conditionTableMarkdown(const std::vector<ConditionRow>& rows) {
  std::ostringstream out;
  out << "| condition | world | hazard scale | runs | area C (m²) | area NC (m²) | C − NC | "
         "Welch p | unsolvable stalls C / NC | victims C / NC | time to live C / NC |\n"
         "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const ConditionRow& r : rows) {
    out << "| " << r.condition << " | `" << r.settings.world << "` | " << r.settings.hazard_scale
        << " | " << r.n_context << " + " << r.n_free;
    if (r.failed) out << " (" << r.failed << " failed)";
    out << " | " << fixed(r.context_mean_m2, 0) << " ± " << fixed(r.context_mad_m2, 0) << " | "
        << fixed(r.free_mean_m2, 0) << " ± " << fixed(r.free_mad_m2, 0) << " | "
        << (r.difference_pct >= 0 ? "+" : "") << fixed(r.difference_pct, 1) << " % | "
        << pText(r.welch_p) << " | " << r.stalled_context << " / " << r.stalled_free << " | "
        << fixed(r.victims_context, 1) << " / " << fixed(r.victims_free, 1) << " | "
        << clockText(r.ttl_context_s) << " / " << clockText(r.ttl_free_s) << " |\n";
  }
  if (!rows.empty()) {
    out << "\nAreas at "
        << (rows.front().sample == "final" ? "the end of the missions" : rows.front().sample + " s")
        << ", mean ± mean absolute deviation; Welch's t-test two-sided on the full samples; time "
           "to live m:ss.\n";
  }
  return out.str();
}

std::string conditionTableCsv(const std::vector<ConditionRow>& rows) {
  std::ostringstream out;
  out << "condition,world,hazard_scale,sample,n_context,n_free,context_mean_m2,context_mad_m2,"
         "free_mean_m2,free_mad_m2,difference_pct,welch_p,stalled_context,stalled_free,"
         "victims_context,victims_free,ttl_context_s,ttl_free_s,failed\n";
  for (const ConditionRow& r : rows) {
    out << r.condition << "," << r.settings.world << "," << r.settings.hazard_scale << ","
        << r.sample << "," << r.n_context << "," << r.n_free << "," << fixed(r.context_mean_m2, 2)
        << "," << fixed(r.context_mad_m2, 2) << "," << fixed(r.free_mean_m2, 2) << ","
        << fixed(r.free_mad_m2, 2) << "," << fixed(r.difference_pct, 2) << ","
        << fixed(r.welch_p, 4) << "," << r.stalled_context << "," << r.stalled_free << ","
        << fixed(r.victims_context, 2) << "," << fixed(r.victims_free, 2) << ","
        << fixed(r.ttl_context_s, 1) << "," << fixed(r.ttl_free_s, 1) << "," << r.failed << "\n";
  }
  return out.str();
}

}  // namespace ctxsar::experiment
