#pragma once
// Runs the parsed command line and turns every failure into one "corridor: error: <what>: <problem>"
// line and exit status 2: CLI11's own parse errors, the commands' exceptions, allocation failures.
#include <CLI/CLI.hpp>
#include <ostream>
#include <stdexcept>
#include <string>

namespace corridor::app {

// Thrown by a command whose failure is already on stderr (the viewer prints a load error while its
// window is open): the exit status is 2 and nothing more is printed.
struct ReportedFailure : std::runtime_error {
  ReportedFailure() : std::runtime_error("failure already reported") {}
};

// The text as one line: newlines and tabs become spaces, runs of spaces collapse, ends trimmed.
std::string oneLine(const std::string& text);

// app.parse(argc, argv) with the subcommands' callbacks; returns the process exit status (0, or 2
// after one error line on `err`). Help and --list-series output go to stdout as CLI11 prints them.
int runCommandLine(CLI::App& app, int argc, const char* const* argv, std::ostream& err);

}  // namespace corridor::app
