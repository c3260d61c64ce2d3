#pragma once
// Third-party libraries (VTK's output window, MetaIO, GDCM, OpenJPEG) write their diagnostics
// straight to stderr, after or instead of our one-line error. While a StderrCapture lives, file
// descriptor 2 goes to a temporary file; text() returns what was written, and the destructor puts
// stderr back. The loaders summarise that text in their own messages, never dump it.
// Process-wide: other threads' stderr output in that window is captured too (the loaders keep the
// window short: one reader call).
#include <string>

namespace corridor {

class StderrCapture {
 public:
  StderrCapture();
  ~StderrCapture();
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;
  // Everything written to stderr since construction (at most 64 KiB).
  std::string text() const;
  // The last non-empty line of text(), at most 160 characters; empty when nothing was written.
  std::string lastLine() const;

 private:
  int saved_ = -1;    // the original stderr
  int capture_ = -1;  // the temporary file
};

}  // namespace corridor
