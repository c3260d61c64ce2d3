#include "app/cli_validators.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace corridor::app {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Parses all of `text` as a double; false for empty text, trailing characters or overflow.
bool parseDouble(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno != ERANGE;
}

}  // namespace

CLI::Validator finiteIn(double lo, double hi) {
  const std::string range = "[" + number(lo) + ", " + number(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        double v = 0;
        if (!parseDouble(text, v) || !std::isfinite(v) || v < lo || v > hi)
          return "value '" + text + "' is not a finite number in " + range;
        return {};
      },
      "FINITE in " + range);
}

CLI::Validator finiteCoordinate() {
  return finiteIn(-kMaxCoordinateMm, kMaxCoordinateMm);
}

CLI::Validator threadCount() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long v = std::strtol(text.c_str(), &end, 10);
        if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || v < 0 || v > kMaxThreads)
          return "value '" + text + "' is not a thread count in 0.." + std::to_string(kMaxThreads) +
                 " (0 = all hardware threads)";
        return {};
      },
      "INT in [0, " + std::to_string(kMaxThreads) + "]");
}

}  // namespace corridor::app
