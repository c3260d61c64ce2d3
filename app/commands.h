#pragma once
// Each subcommand registers itself on the top-level CLI; its callback does the work.
#include <CLI/CLI.hpp>

namespace corridor::app {

void addRenderCommand(CLI::App& app);
void addBenchCommand(CLI::App& app);
void addPhantomCommand(CLI::App& app);
void addCenterlineCommand(CLI::App& app);
void addSegmentsCommand(CLI::App& app);
void addViewCommand(CLI::App& app);
void addScreenshotCommand(CLI::App& app);
void addFlythroughCommand(CLI::App& app);
void addReportCommand(CLI::App& app);
void addCoverageCommand(CLI::App& app);
void addInfoCommand(CLI::App& app);
void addPairCommand(CLI::App& app);           // supine and prone scans in correspondence
void addFlightQualityCommand(CLI::App& app);  // viewer builds: needs ui/flight_quality
void addFindingsCommand(CLI::App& app);       // the findings report of a reading session

}  // namespace corridor::app
