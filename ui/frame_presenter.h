#pragma once
// Draws one window frame with OpenGL 3.3 core: the renderer's image uploaded to a GL_NEAREST texture
// and blitted by a full-screen triangle (shaders/blit.vert, blit.frag), letterboxed to keep its
// aspect ratio, then the ImGui panel on top. Used unchanged by the GLFW window and by OSMesa.
#include <cstdint>
#include <vector>

#include "renderer/image.h"
#include "ui/gl_loader.h"
#include "ui/overlay_texture.h"

namespace corridor::ui {

struct ViewportRect {
  int x = 0, y = 0, width = 0, height = 0;  // GL convention: x, y from the bottom-left
};
// The largest rectangle with the image's aspect ratio centred in the framebuffer.
ViewportRect fitKeepingAspect(int imageW, int imageH, int framebufferW, int framebufferH);

class FramePresenter {
 public:
  // Needs a current OpenGL 3.3 core context; loads GL through lookup and initialises the ImGui GL
  // backend (an ImGui context must exist). Throws std::runtime_error with a one-line reason.
  explicit FramePresenter(GlProcLookup lookup);
  ~FramePresenter();
  FramePresenter(const FramePresenter&) = delete;
  FramePresenter& operator=(const FramePresenter&) = delete;

  // image may be null (nothing rendered yet: the window is cleared); it is uploaded again only when
  // imageSerial changes. withPanel draws ImGui's last ImGui::Render() output.
  // area: where the image is letterboxed (window pixels, top-left origin; null = the whole
  // framebuffer); overlays: the panel's images (overlay_texture.h), uploaded when their serial changes.
  void draw(const Image* image, uint64_t imageSerial, int framebufferW, int framebufferH, bool withPanel,
            const ViewportRect* area = nullptr, const std::vector<OverlayTexture>* overlays = nullptr);
  // The framebuffer as RGBA rows top-down (glReadPixels is bottom-up), alpha forced to 255 because
  // ImGui's blending leaves it below 1.
  void readPixels(int width, int height, std::vector<uint8_t>& rgba) const;

 private:
  void useOverlayTextures(const std::vector<OverlayTexture>& overlays);
  unsigned program_ = 0, texture_ = 0, vertexArray_ = 0;
  int samplerLocation_ = -1;
  uint64_t uploadedSerial_ = ~uint64_t(0);
  struct OverlaySlot {
    void* marker;
    unsigned texture;
    uint64_t serial;
  };
  std::vector<OverlaySlot> overlaySlots_;
};

}  // namespace corridor::ui
