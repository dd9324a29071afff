#pragma once
// The ctxsar command's subcommands. Each register function adds its subcommand to the app and
// sets `run` to the function main calls when that subcommand was chosen; the function returns
// the process exit code (0 success, 1 a check failed, 2 bad input or usage).

#include <CLI/CLI.hpp>

#include <functional>

namespace ctxsar::app {

using Runner = std::function<int()>;

void registerRulesCommands(CLI::App& app, Runner& run);
void registerStatsCommand(CLI::App& app, Runner& run);
void registerRunCommand(CLI::App& app, Runner& run);
void registerExperimentCommand(CLI::App& app, Runner& run);
void registerReplayCommand(CLI::App& app, Runner& run);

/// Exit codes shared by every command (DESIGN §5).
inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;
inline constexpr int kExitBadInput = 2;

}  // namespace ctxsar::app
