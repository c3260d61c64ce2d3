#include "ui/offscreen_session.h"

#include <GL/osmesa.h>

#include <stdexcept>
#include <string>

namespace corridor::ui {

OffscreenContext::OffscreenContext(int width, int height)
    : width_(width), height_(height), buffer_(size_t(width) * size_t(height) * 4) {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!ctx) throw std::runtime_error("OSMesa cannot create an OpenGL 3.3 core context");
  context_ = ctx;
  if (!OSMesaMakeCurrent(ctx, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(ctx);
    throw std::runtime_error("OSMesa cannot make its context current");
  }
}

OffscreenContext::~OffscreenContext() {
  OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

GlProcLookup OffscreenContext::procLookup() {
  return [](const char* name) -> GlProc { return reinterpret_cast<GlProc>(OSMesaGetProcAddress(name)); };
}

}  // namespace corridor::ui
