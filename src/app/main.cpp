// The ctxsar command: parses arguments, hands over to a subcommand, maps errors to exit codes.

#include "build_info.hpp"
#include "commands.hpp"

#include <ctxsar/core/error.hpp>
#include <ctxsar/core/parent_pid.hpp>

#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <clocale>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>

namespace {

/// A mission started by an experiment (CTXSAR_PARENT_PID set) dies with the experiment: killed
/// outright, the experiment leaves no child writing into a folder its resume will run again.
void dieWithTheExperiment() {
  const char* parent = std::getenv(ctxsar::kParentPidVariable);
  if (parent == nullptr) return;
  const long expected = std::strtol(parent, nullptr, 10);
  unsetenv(ctxsar::kParentPidVariable);
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  // The experiment may have died before the prctl. (A wrapper between the two, such as
  // `time ctxsar`, is this process's parent instead, and the experiment still lives.)
  if (expected > 0 && getppid() != expected && kill(static_cast<pid_t>(expected), 0) != 0 &&
      errno == ESRCH)
    std::raise(SIGKILL);
}

}  // namespace

int main(int argc, char** argv) {
  std::setlocale(LC_ALL, "C");
  dieWithTheExperiment();
  CLI::App app{
      "ctxsar: a context layer for robots (embedded SWI-Prolog rules set module parameters)",
      "ctxsar"};
  app.require_subcommand(1);
  const auto build = ctxsar::app::buildInfo();
  app.set_version_flag("--version", "ctxsar " + build.version + " (commit " + build.commit +
                                        (build.tree_modified ? ", modified tree" : "") + "; " +
                                        build.build_type + ", " + build.compiler + ")");

  ctxsar::app::Runner run;
  ctxsar::app::registerRulesCommands(app, run);
  ctxsar::app::registerStatsCommand(app, run);
  ctxsar::app::registerRunCommand(app, run);
  ctxsar::app::registerExperimentCommand(app, run);
  ctxsar::app::registerReplayCommand(app, run);
  ctxsar::app::registerScenarioCommand(app, run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // prints help, exit 0
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message and the usage hint on stderr
    return ctxsar::app::kExitBadInput;
  }
  if (!run) {
    std::cerr << app.help();
    return ctxsar::app::kExitBadInput;
  }
  try {
    return run();
  } catch (const ctxsar::InputError& e) {
    std::cerr << "ctxsar: " << e.what() << "\n";
    return ctxsar::app::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "ctxsar: error: " << e.what() << "\n";
    return ctxsar::app::kExitBadInput;
  }
}
