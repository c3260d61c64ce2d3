// The command-line parser with every option and validator of the non-viewer commands, on
// arbitrary argument lists (the input split at NUL bytes). Commands do not run (parsing stops
// with CLI::Success once it is complete): what is fuzzed is CLI11 with our validators and the one-line error
// path, which must never crash and must answer 0 or 2.
#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "app/command_line.h"
#include "app/commands.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> args{"corridor"};
  std::string current;
  for (size_t i = 0; i < size && args.size() < 64; ++i) {
    if (data[i] == 0) {
      args.push_back(current);
      current.clear();
    } else {
      current.push_back(char(data[i]));
    }
  }
  if (!current.empty()) args.push_back(current);
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());

  CLI::App app{"corridor"};
  app.require_subcommand(1);
  corridor::app::addRenderCommand(app);
  corridor::app::addBenchCommand(app);
  corridor::app::addPhantomCommand(app);
  corridor::app::addCenterlineCommand(app);
  corridor::app::addFlythroughCommand(app);
  corridor::app::addReportCommand(app);
  // Runs after every option is converted, validated and the requirements checked, before any
  // subcommand's callback: the commands themselves do not run.
  app.parse_complete_callback([] { throw CLI::Success(); });
  std::ostringstream err;
  std::streambuf* out = std::cout.rdbuf(nullptr);  // --help text is not of interest
  const int status = corridor::app::runCommandLine(app, int(argv.size()), argv.data(), err);
  std::cout.rdbuf(out);
  if (status != 0 && status != 2) std::abort();
  const std::string message = err.str();
  // An error is exactly one line starting with the prefix.
  if (status == 2 && (message.rfind("corridor: error: ", 0) != 0 || message.find('\n') != message.size() - 1))
    std::abort();
  return 0;
}
