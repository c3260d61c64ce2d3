#pragma once
// Small text inputs (transfer functions, paths, event scripts, sessions): read whole, capped, and parsed
// with the file's name put in front of any error, so every parser reports "<file>: <problem>" the same
// way; the line-oriented ones walk their lines with forEachContentLine.
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>

namespace corridor {

// Regular files only: a directory, FIFO or device is refused by name without blocking (checked on the
// opened descriptor, opened non-blocking). Throws std::runtime_error "<path>: cannot open <what> (why)",
// "<path>: <what> is a directory" / "is not a regular file ..." or "<path>: <what> over N MiB".
std::string readTextFile(const std::string& path, const std::string& what,
                         size_t maxBytes = size_t(16) << 20);

template <class Parse>
auto parseTextFile(const std::string& path, const std::string& what, Parse&& parse) {
  std::string text = readTextFile(path, what);
  try {
    return parse(text);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

// The one line walker of the line-oriented formats: '#' starts a comment that runs to the end of the
// line; for every line with a field left once the comment is cut, calls onLine(fields, lineNo), with
// `fields` reading the cut line from its start and lineNo counting every line from 1 (so errors can
// name the line as the reader's editor does). Blank and comment-only lines are skipped.
template <class OnLine>
void forEachContentLine(const std::string& text, OnLine&& onLine) {
  std::istringstream lines(text);
  std::string line;
  int lineNo = 0;
  while (std::getline(lines, line)) {
    ++lineNo;
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r\n\v\f") == std::string::npos) continue;
    std::istringstream fields(line);
    onLine(fields, lineNo);
  }
}

}  // namespace corridor
