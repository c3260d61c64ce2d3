#include "io/stderr_capture.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace corridor {

StderrCapture::StderrCapture() {
  std::cerr.flush();
  std::fflush(stderr);
  char name[] = "/tmp/corridor-stderr-XXXXXX";
  capture_ = ::mkstemp(name);
  if (capture_ < 0) return;  // nothing captured: output goes where it always went
  ::unlink(name);
  saved_ = ::dup(2);
  if (saved_ < 0 || ::dup2(capture_, 2) < 0) {
    if (saved_ >= 0) ::close(saved_);
    ::close(capture_);
    saved_ = capture_ = -1;
  }
}

StderrCapture::~StderrCapture() {
  if (saved_ < 0) return;
  std::cerr.flush();
  std::fflush(stderr);
  ::dup2(saved_, 2);
  ::close(saved_);
  ::close(capture_);
}

std::string StderrCapture::text() const {
  if (capture_ < 0) return {};
  std::cerr.flush();
  std::fflush(stderr);
  std::string out(65536, '\0');
  const ssize_t got = ::pread(capture_, out.data(), out.size(), 0);
  out.resize(got > 0 ? size_t(got) : 0);
  return out;
}

std::string StderrCapture::lastLine() const {
  std::string all = text();
  while (!all.empty() && (all.back() == '\n' || all.back() == ' ' || all.back() == '\r')) all.pop_back();
  const size_t cut = all.rfind('\n');
  std::string line = cut == std::string::npos ? all : all.substr(cut + 1);
  for (char& c : line)
    if (c == '\t' || c == '\r') c = ' ';
  return line.substr(0, 160);
}

}  // namespace corridor
