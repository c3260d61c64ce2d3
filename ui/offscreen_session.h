#pragma once
// An OSMesa OpenGL 3.3 core context rendering into memory: the viewer's window frame without any X
// display (headless screenshots and tests).
#include <cstdint>
#include <vector>

#include "ui/gl_proc.h"

namespace corridor::ui {

class OffscreenContext {
 public:
  // Throws std::runtime_error when OSMesa cannot create a 3.3 core context.
  OffscreenContext(int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;
  static GlProcLookup procLookup();
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void* context_ = nullptr;  // OSMesaContext
  int width_, height_;
  std::vector<uint8_t> buffer_;
};

}  // namespace corridor::ui
