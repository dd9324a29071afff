// The ctxsar command: parses arguments, hands over to a subcommand, maps errors to exit codes.

#include "build_info.hpp"
#include "commands.hpp"

#include <ctxsar/core/error.hpp>

#include <clocale>
#include <iostream>

int main(int argc, char** argv) {
  std::setlocale(LC_ALL, "C");
  CLI::App app{"ctxsar: a context layer for robots (embedded SWI-Prolog rules set module parameters)", "ctxsar"};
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
