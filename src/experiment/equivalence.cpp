// Equivalence of two revisions' experiments: TOST on the pooled area, each system's interval.

#include <ctxsar/experiment/equivalence.hpp>
#include <ctxsar/experiment/paired.hpp>

#include <ctxsar/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace ctxsar::experiment {
namespace {

using nlohmann::json;

std::string percent(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.1f %%", 100.0 * x);
  return buf;
}
std::string number(double x, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

void requireSame(const ExperimentSettings& a, const ExperimentSettings& b) {
  const auto differ = [](const std::string& what) {
    throw InputError("", 0,
                     "the two experiments differ in " + what +
                         ": an equivalence needs the same settings and seeds for both revisions");
  };
  if (a.world != b.world || a.pairs_per_world != b.pairs_per_world) differ("world");
  if (a.rules_context != b.rules_context || a.rules_free != b.rules_free) differ("rules");
  if (a.duration_s != b.duration_s) differ("duration");
  if (a.hazard_scale != b.hazard_scale) differ("hazard scale");
  if (a.sim_overrides != b.sim_overrides) differ("simulator constants (--sim)");
  if (a.robot_overrides != b.robot_overrides) differ("robot options (--robot)");
  if (a.seeds != b.seeds) differ("seeds");
}

/// The values of `runs` at checkpoint t (0: the final area), or the time to live.
std::vector<double> areas(const std::vector<RunRecord>& runs, int t) {
  std::vector<double> v;
  for (const RunRecord& r : runs) v.push_back(t > 0 ? r.explored_m2.at(t) : r.explored_final_m2);
  return v;
}
std::vector<double> lives(const std::vector<RunRecord>& runs) {
  std::vector<double> v;
  for (const RunRecord& r : runs) v.push_back(r.time_to_live_s);
  return v;
}

json testJson(const EquivalenceTest& t) {
  return {{"n_base", t.n_reference},
          {"n_new", t.n_candidate},
          {"mean_base", t.mean_reference},
          {"mean_new", t.mean_candidate},
          {"diff", t.diff},
          {"ci90_low", t.ci_low},
          {"ci90_high", t.ci_high},
          {"df", t.df},
          {"margin", t.margin},
          {"p", t.p},
          {"equivalent", t.equivalent}};
}

}  // namespace

EquivalenceVerdict compareRevisions(const ExperimentData& base, const ExperimentData& candidate,
                                    const EquivalenceOptions& o) {
  if (!(o.margin > 0.0) || !(o.system_margin > 0.0))
    throw InputError("", 0, "the equivalence margins must be positive");
  requireSame(base.settings, candidate.settings);
  for (const ExperimentData* d : {&base, &candidate}) {
    const bool failed = std::any_of(d->failed.begin(), d->failed.end(), [](const FailedRun& f) {
      return f.system == kContext || f.system == kContextFree;
    });
    if (failed || d->context.size() != d->settings.seeds.size() ||
        d->context_free.size() != d->settings.seeds.size())
      throw InputError("", 0,
                       "an experiment has unfinished or failed runs: finish it (resume) first");
  }
  const std::vector<int> cb = commonCheckpoints(base), cc = commonCheckpoints(candidate);
  const int t = cb.empty() || cc.empty() ? 0 : std::min(cb.back(), cc.back());
  const std::string measure = t > 0 ? "explored_m2." + std::to_string(t) : "explored_final_m2";

  std::vector<double> pooled_base = areas(base.context, t),
                      pooled_new = areas(candidate.context, t);
  for (double v : areas(base.context_free, t)) pooled_base.push_back(v);
  for (double v : areas(candidate.context_free, t)) pooled_new.push_back(v);
  double mean_base = 0.0;
  for (double v : pooled_base) mean_base += v / pooled_base.size();
  const EquivalenceTest primary =
      equivalenceTost(pooled_new, pooled_base, o.margin * std::fabs(mean_base));

  EquivalenceVerdict v;
  v.json["measure"] = measure;
  v.json["margin_fraction"] = o.margin;
  v.json["system_margin_fraction"] = o.system_margin;
  v.json["seeds"] = base.settings.seeds;
  v.json["primary"] = testJson(primary);
  bool systems_ok = true;
  std::ostringstream md;
  md << "# Equivalence of two revisions\n\n";
  md << "Both revisions ran both systems on the same " << base.settings.seeds.size()
     << " seeds. Primary measure: the mean **" << measure << "** over all " << pooled_base.size()
     << " missions of a revision, tested by two one-sided tests (Welch) "
     << "for equivalence within ±" << number(100.0 * o.margin, 0) << " % of the base mean; "
     << "each system's 90 % interval of the difference must also lie within ±"
     << number(100.0 * o.system_margin, 0) << " % of its base mean. The verdict holds for these "
     << "seeds: it is not re-rolled.\n\n";
  md << "| | base mean | new mean | new − base (90 % CI) | relative | criterion | |\n"
        "|---|---:|---:|---|---:|---|---|\n";
  const auto row = [&](const std::string& label, const EquivalenceTest& e, double base_mean,
                       const std::string& criterion, bool ok) {
    md << "| " << label << " | " << number(e.mean_reference, 1) << " | "
       << number(e.mean_candidate, 1) << " | " << number(e.diff, 1) << " (" << number(e.ci_low, 1)
       << ", " << number(e.ci_high, 1) << ") | "
       << (base_mean != 0.0 ? percent(e.diff / base_mean) : std::string("n/a")) << " | "
       << criterion << " | " << (ok ? "pass" : "**fail**") << " |\n";
  };
  row("area, every mission (primary)", primary, mean_base,
      "TOST p < 0.05 (p = " + number(primary.p, 4) + ")", primary.equivalent);
  for (const auto& [name, b, c] :
       {std::tuple{kContext, &base.context, &candidate.context},
        std::tuple{kContextFree, &base.context_free, &candidate.context_free}}) {
    double mb = 0.0;
    for (double x : areas(*b, t)) mb += x / b->size();
    const double margin = o.system_margin * std::fabs(mb);
    const EquivalenceTest area = equivalenceTost(areas(*c, t), areas(*b, t), margin);
    const bool ok = area.ci_low > -margin && area.ci_high < margin;
    systems_ok = systems_ok && ok;
    json sj;
    sj["area"] = testJson(area);
    sj["area_within_system_margin"] = ok;
    row(std::string("area, ") + name, area, mb,
        "90 % CI within ±" + number(100.0 * o.system_margin, 0) + " %", ok);
    double tb = 0.0;
    for (double x : lives(*b)) tb += x / b->size();
    try {
      const EquivalenceTest ttl = equivalenceTost(lives(*c), lives(*b), o.margin * std::fabs(tb));
      sj["time_to_live"] = testJson(ttl);
      row(std::string("time to live, ") + name, ttl, tb, "(reported)", true);
    } catch (const InputError& e) {  // every mission of both survived: no spread
      sj["time_to_live"] = nullptr;
      sj["time_to_live_note"] = e.what();
      md << "| time to live, " << name << " | | | " << e.what() << " | | (reported) | |\n";
    }
    v.json["systems"][name] = sj;
  }
  v.equivalent = primary.equivalent && systems_ok;
  v.json["equivalent"] = v.equivalent;
  md << "\n**Verdict: " << (v.equivalent ? "equivalent" : "not shown equivalent") << "**";
  if (!v.equivalent) {
    md << " ("
       << (primary.equivalent ? "a system's interval leaves its margin"
                              : "the pooled 90 % interval is not inside the margin")
       << ")";
  }
  md << ".\n";
  v.markdown = md.str();
  return v;
}

}  // namespace ctxsar::experiment
