#include "app/command_line.h"

#include <cctype>
#include <iostream>
#include <new>

namespace corridor::app {

std::string oneLine(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool space = std::isspace(static_cast<unsigned char>(c)) != 0;
    if (space && (out.empty() || out.back() == ' ')) continue;
    out.push_back(space ? ' ' : c);
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

int runCommandLine(CLI::App& app, int argc, const char* const* argv, std::ostream& err) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --list-series: not errors
    err << "corridor: error: " << oneLine(e.what()) << " (see corridor --help)\n";
    return 2;
  } catch (const ReportedFailure&) {
    return 2;
  } catch (const std::bad_alloc&) {
    err << "corridor: error: out of memory: an input asks for more memory than this machine has\n";
    return 2;
  } catch (const std::exception& e) {
    err << "corridor: error: " << oneLine(e.what()) << "\n";
    return 2;
  }
  return 0;
}

}  // namespace corridor::app
