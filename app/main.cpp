// corridor: the command line. Errors print one line and exit with status 2.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "app/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"Corridor: interactive virtual colonoscopy by CPU ray casting with an acceleration corridor"};
  app.require_subcommand(1);
  corridor::app::addRenderCommand(app);
  corridor::app::addBenchCommand(app);
  corridor::app::addPhantomCommand(app);
  corridor::app::addCenterlineCommand(app);
  corridor::app::addSegmentsCommand(app);
#ifdef CORRIDOR_HAS_VIEWER
  corridor::app::addViewCommand(app);
  corridor::app::addScreenshotCommand(app);
  corridor::app::addCoverageCommand(app);
#endif
  corridor::app::addFlythroughCommand(app);
  corridor::app::addReportCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << "corridor: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
