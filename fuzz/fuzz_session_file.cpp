// sessionFromJson on arbitrary text: it may throw std::runtime_error (a malformed, mistyped, out-of-range
// or over-limit session), it must not crash, leak, hit UB or run past the time and memory limits, and a
// session it accepts must survive sessionToJson/sessionFromJson unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "ui/reading/session_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  corridor::reading::ReadingSession session;
  try {
    session = corridor::reading::sessionFromJson(text);
  } catch (const std::runtime_error&) {
    return 0;
  }
  if (!(corridor::reading::sessionFromJson(corridor::reading::sessionToJson(session)) == session))
    std::abort();
  return 0;
}
