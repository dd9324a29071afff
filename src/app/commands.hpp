#pragma once
// The ctxsar command's subcommands. Each register function adds its subcommand to the app and
// sets `run` to the function main calls when that subcommand was chosen; the function returns
// the process exit code (0 success, 1 a check failed, 2 bad input or usage).

#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <string>

namespace ctxsar::app {

using Runner = std::function<int()>;

void registerRulesCommands(CLI::App& app, Runner& run);
void registerStatsCommand(CLI::App& app, Runner& run);
void registerRunCommand(CLI::App& app, Runner& run);
void registerExperimentCommand(CLI::App& app, Runner& run);
void registerReplayCommand(CLI::App& app, Runner& run);
void registerScenarioCommand(CLI::App& app, Runner& run);

/// A shipped file or folder (a default world, a rule set): `rel` as given when it exists
/// relative to the working directory, else in the source tree the binary was built from.
std::filesystem::path shippedPath(const std::string& rel);

/// Exit codes shared by every command (DESIGN §5).
inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;
inline constexpr int kExitBadInput = 2;

}  // namespace ctxsar::app
