#pragma once
// Small text inputs (transfer functions, paths, event scripts): read whole, capped, and parsed with the
// file's name put in front of any error, so every parser reports "<file>: <problem>" the same way.
#include <cstddef>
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

}  // namespace corridor
