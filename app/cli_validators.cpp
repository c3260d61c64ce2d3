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

// Splits `text` at every 'x'; each field must satisfy `ok`. False when the count differs or a field fails.
template <class FieldOk>
bool fieldsAre(const std::string& text, size_t parts, FieldOk ok) {
  size_t count = 0, pos = 0;
  for (;;) {
    const size_t x = text.find('x', pos);
    const std::string field = text.substr(pos, x == std::string::npos ? std::string::npos : x - pos);
    if (!ok(field) || ++count > parts) return false;
    if (x == std::string::npos) break;
    pos = x + 1;
  }
  return count == parts;
}

std::string sizeName(size_t parts) {
  return parts == 2 ? "WxH" : parts == 3 ? "WxHxD" : std::to_string(parts) + " fields";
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

CLI::Validator sizeFields(size_t parts, int maxEach) {
  const std::string rule =
      std::to_string(parts) + " whole numbers in 1.." + std::to_string(maxEach) + " joined by 'x'";
  return CLI::Validator(
      [parts, maxEach, rule](std::string& text) -> std::string {
        auto whole = [maxEach](const std::string& field) {
          if (field.empty() || field.size() > 9 || field.find_first_not_of("0123456789") != std::string::npos)
            return false;
          const long v = std::stol(field);
          return v >= 1 && v <= maxEach;
        };
        if (!fieldsAre(text, parts, whole))
          return "value '" + text + "' is not " + sizeName(parts) + ": " + rule;
        return {};
      },
      sizeName(parts) + " (" + rule + ")");
}

CLI::Validator spacingFields(size_t parts, double maxEach) {
  const std::string rule =
      std::to_string(parts) + " numbers in (0, " + number(maxEach) + "] mm joined by 'x'";
  const std::string shape = parts == 3 ? "SXxSYxSZ" : std::to_string(parts) + " fields";
  return CLI::Validator(
      [parts, maxEach, rule, shape](std::string& text) -> std::string {
        auto positive = [maxEach](const std::string& field) {
          double v = 0;
          return parseDouble(field, v) && std::isfinite(v) && v > 0 && v <= maxEach;
        };
        if (!fieldsAre(text, parts, positive)) return "value '" + text + "' is not " + shape + ": " + rule;
        return {};
      },
      shape + " (" + rule + ")");
}

}  // namespace corridor::app
