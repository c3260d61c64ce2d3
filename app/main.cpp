// corridor: the command line. Errors print one line and exit with status 2 (app/command_line.h).
#include <CLI/CLI.hpp>
#include <iostream>

#include "app/command_line.h"
#include "app/commands.h"
#include "app/version_line.h"

int main(int argc, char** argv) {
  CLI::App app{"Corridor: interactive virtual colonoscopy by CPU ray casting with an acceleration corridor"};
  app.require_subcommand(1);
  app.set_version_flag("--version", corridor::app::versionLine(),
                       "Print the version and the git commit it was built from");
  corridor::app::addRenderCommand(app);
  corridor::app::addBenchCommand(app);
  corridor::app::addPhantomCommand(app);
  corridor::app::addCenterlineCommand(app);
  corridor::app::addSegmentsCommand(app);
#ifdef CORRIDOR_HAS_VIEWER
  corridor::app::addViewCommand(app);
  corridor::app::addScreenshotCommand(app);
  corridor::app::addFlightQualityCommand(app);
#endif
  corridor::app::addCoverageCommand(app);
  corridor::app::addFlythroughCommand(app);
  corridor::app::addReportCommand(app);
  corridor::app::addInfoCommand(app);
  corridor::app::addFindingsCommand(app);
  corridor::app::addPairCommand(app);
  return corridor::app::runCommandLine(app, argc, argv, std::cerr);
}
