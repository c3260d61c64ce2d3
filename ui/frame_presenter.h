#pragma once
// Draws one window frame with OpenGL 3.3 core: the renderer's image uploaded to a texture and blitted
// by a full-screen triangle (shaders/blit.vert, blit.frag), letterboxed to keep its aspect ratio; then,
// while a progressive still renders, its finished tiles over it (a second texture whose alpha is 0
// where no tile has finished); then the ImGui panel on top. Used unchanged by the GLFW window and by
// OSMesa. Full-resolution frames are sampled GL_NEAREST; a reduced flight frame may ask for GL_LINEAR.
#include <cstdint>
#include <vector>

#include "renderer/image.h"
#include "ui/gl_loader.h"
#include "ui/overlay_texture.h"
#include "ui/render_worker.h"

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

  struct Screen {
    const Image* image = nullptr;  // null: nothing rendered yet, the window is cleared
    uint64_t serial = 0;           // the image is uploaded again only when this changes
    bool smooth = false;           // GL_LINEAR upsampling (reduced flight frames); else GL_NEAREST
    // The progressive frame's tiles that are new since the last draw (uploaded into the tile sheet
    // texture, which is cleared when tiles->frameId changes); may be null.
    const TileUpdate* tiles = nullptr;
    bool showTiles = false;  // draw the tile sheet over the image
    // Where the image (and tiles) are letterboxed: window pixels, top-left origin; an empty rect is
    // the whole framebuffer. The reading layout gives the 3-D view part of the window.
    ViewportRect area{};
    // The panel's images (overlay_texture.h), uploaded when their serial changes; may be null.
    const std::vector<OverlayTexture>* overlays = nullptr;
    // Draw the panel (ImGui's output) from a cached texture, redrawn into it only when panelSerial
    // changes, instead of drawing it into every frame: half the CPU of a 1024x1024 present in llvmpipe
    // while flying. The composite equals the direct drawing up to 8-bit rounding. False: drawn directly.
    bool cachePanel = false;
    uint64_t panelSerial = 0;
  };
  // withPanel draws ImGui's last ImGui::Render() output.
  void draw(const Screen& screen, int framebufferW, int framebufferH, bool withPanel);
  // The framebuffer as RGBA rows top-down (glReadPixels is bottom-up), alpha forced to 255 because
  // ImGui's blending leaves it below 1.
  void readPixels(int width, int height, std::vector<uint8_t>& rgba) const;

 private:
  void blit(unsigned texture, bool keepAlpha, int imageW, int imageH, int framebufferW, int framebufferH,
            const ViewportRect& area);
  void useOverlayTextures(const std::vector<OverlayTexture>& overlays);
  void uploadTiles(const TileUpdate& tiles);
  // Draws ImGui's output into the panel texture (transparent elsewhere) when serial is new.
  void renderPanelTexture(uint64_t serial, int framebufferW, int framebufferH);

  unsigned program_ = 0, texture_ = 0, sheetTexture_ = 0, vertexArray_ = 0;
  int samplerLocation_ = -1, keepAlphaLocation_ = -1, glRowsLocation_ = -1;
  unsigned panelTexture_ = 0, panelFramebuffer_ = 0;
  int panelW_ = 0, panelH_ = 0;
  uint64_t panelSerial_ = ~uint64_t(0);
  uint64_t uploadedSerial_ = ~uint64_t(0);
  int uploadedW_ = 0, uploadedH_ = 0;  // texture_'s storage: replaced in place while the size stays
  uint64_t sheetFrameId_ = 0;
  int sheetW_ = 0, sheetH_ = 0;
  struct OverlaySlot {
    void* marker;
    unsigned texture;
    uint64_t serial;
  };
  std::vector<OverlaySlot> overlaySlots_;
};

}  // namespace corridor::ui
