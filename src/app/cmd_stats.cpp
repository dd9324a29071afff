// `ctxsar stats A.txt B.txt [--json]`: the paper's statistics (Lilliefors, Grubbs, Welch) on two
// samples, one number per line. docs/statistics.md explains the output.

#include "commands.hpp"

#include <ctxsar/experiment/sample_file.hpp>
#include <ctxsar/experiment/stats.hpp>
#include <ctxsar/experiment/stats_json.hpp>

#include <ctxsar/core/error.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace ctxsar::app {
namespace {

struct StatsArgs {
  std::string a;
  std::string b;
  bool json = false;
  std::size_t monte_carlo_samples = 100000;
  std::uint64_t seed = experiment::kLillieforsSeed;
};

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void row(std::ostream& out, const std::string& label, const std::string& a, const std::string& b) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-34s %18s %18s\n", label.c_str(), a.c_str(), b.c_str());
  out << buf;
}

void printTable(std::ostream& out, const StatsArgs& args, const experiment::TwoSampleReport& r) {
  const auto& a = r.a;
  const auto& b = r.b;
  out << "A: " << args.a << "\nB: " << args.b << "\n\n";
  row(out, "", "A", "B");
  row(out, "n", std::to_string(a.stats.n), std::to_string(b.stats.n));
  row(out, "mean", fixed(a.stats.mean, 4), fixed(b.stats.mean, 4));
  row(out, "mean absolute deviation", fixed(a.stats.mad, 4), fixed(b.stats.mad, 4));
  row(out, "standard deviation (n-1)", fixed(a.stats.sd, 4), fixed(b.stats.sd, 4));
  row(out, "Lilliefors D", fixed(a.lilliefors.d, 4), fixed(b.lilliefors.d, 4));
  if (a.lilliefors.samples > 0) {
    row(out, "Lilliefors p (Monte Carlo)", fixed(a.lilliefors.p_monte_carlo, 4),
        fixed(b.lilliefors.p_monte_carlo, 4));
    row(out, "Lilliefors p (capped to 0.5)", fixed(a.lilliefors.p_capped, 4),
        fixed(b.lilliefors.p_capped, 4));
  }
  row(out, "Lilliefors p (Dallal-Wilkinson)", fixed(a.lilliefors.p_dallal_wilkinson, 4),
      fixed(b.lilliefors.p_dallal_wilkinson, 4));
  row(out, "Grubbs candidate (1-based index)", std::to_string(a.grubbs.index),
      std::to_string(b.grubbs.index));
  row(out, "Grubbs candidate value", fixed(a.grubbs.value, 4), fixed(b.grubbs.value, 4));
  row(out, "Grubbs G", fixed(a.grubbs.g, 4), fixed(b.grubbs.g, 4));
  row(out, "Grubbs U", fixed(a.grubbs.u, 4), fixed(b.grubbs.u, 4));
  row(out, "Grubbs p (one-sided)", fixed(a.grubbs.p, 4), fixed(b.grubbs.p, 4));
  out << "\n";
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-34s %10s %10s %10s\n", "Welch t-test, A vs B", "t", "df", "p");
  out << buf;
  std::snprintf(buf, sizeof buf, "%-34s %10.4f %10.4f %10.4f\n", "full samples", r.welch.t,
                r.welch.df, r.welch.p);
  out << buf;
  const std::string trimmed = "without A[" + std::to_string(a.grubbs.index) + "] and B[" +
                              std::to_string(b.grubbs.index) + "]";
  std::snprintf(buf, sizeof buf, "%-34s %10.4f %10.4f %10.4f\n", trimmed.c_str(), r.welch_trimmed.t,
                r.welch_trimmed.df, r.welch_trimmed.p);
  out << buf;
  if (a.lilliefors.samples > 0) {
    out << "\nLilliefors Monte Carlo: " << a.lilliefors.samples
        << " simulated normal samples of each size, std::mt19937_64 seed " << a.lilliefors.seed
        << "\n";
  }
}

int runStats(const StatsArgs& args) {
  const std::vector<double> a = experiment::readSampleFile(args.a);
  const std::vector<double> b = experiment::readSampleFile(args.b);
  for (const auto& [values, file] : {std::pair{&a, &args.a}, std::pair{&b, &args.b}}) {
    if (experiment::describe(*values).sd == 0.0) {
      throw InputError(*file, 0,
                       "all values are equal: Lilliefors, Grubbs and Welch need a spread");
    }
  }
  const experiment::TwoSampleReport report = experiment::compareSamples(
      a, b, {.monte_carlo_samples = args.monte_carlo_samples, .seed = args.seed});
  if (args.json) {
    std::cout << experiment::toJson(report).dump(2) << "\n";
  } else {
    printTable(std::cout, args, report);
  }
  return kExitOk;
}

}  // namespace

void registerStatsCommand(CLI::App& app, Runner& run) {
  // CLI11 would wrap "-1" around to 2^64 - 1 for an unsigned option.
  const CLI::Validator kNonNegative(
      [](const std::string& s) {
        return s.find('-') == std::string::npos ? std::string()
                                                : "expected a non-negative integer, got " + s;
      },
      "NONNEGATIVE");
  auto args = std::make_shared<StatsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "stats",
      "Lilliefors, Grubbs and Welch on two samples, as Calisi et al. 2009 (docs/statistics.md)");
  cmd->footer(
      "Each file holds one number per line; blank lines and lines starting with '#' are ignored.\n"
      "Exit codes: 0 success, 2 bad input or usage (the message names file:line).");
  cmd->add_option("A", args->a, "first sample file (the paper: context-based)")->required();
  cmd->add_option("B", args->b, "second sample file (the paper: context-free)")->required();
  cmd->add_flag("--json", args->json, "print one JSON document instead of a table");
  cmd->add_option("--lilliefors-samples", args->monte_carlo_samples,
                  "simulated normal samples behind the Monte Carlo Lilliefors p (0: none)")
      ->check(kNonNegative)
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of the Lilliefors Monte Carlo generator")
      ->check(kNonNegative)
      ->capture_default_str();
  cmd->callback([&run, args] { run = [args] { return runStats(*args); }; });
}

}  // namespace ctxsar::app
