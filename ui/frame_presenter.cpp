#include "ui/frame_presenter.h"

#include <imgui.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "imgui_impl_opengl3.h"
#include "shaders/embedded_shaders.h"

namespace corridor::ui {

ViewportRect fitKeepingAspect(int imageW, int imageH, int framebufferW, int framebufferH) {
  ViewportRect r;
  if (imageW <= 0 || imageH <= 0 || framebufferW <= 0 || framebufferH <= 0) return r;
  double scale = std::min(double(framebufferW) / imageW, double(framebufferH) / imageH);
  r.width = std::max(1, int(imageW * scale + 0.5));
  r.height = std::max(1, int(imageH * scale + 0.5));
  r.x = (framebufferW - r.width) / 2;
  r.y = (framebufferH - r.height) / 2;
  return r;
}

namespace {

GLuint compile(GLenum type, const char* source, const char* name) {
  GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw std::runtime_error(std::string(name) + " does not compile: " + log);
  }
  return shader;
}

}  // namespace

FramePresenter::FramePresenter(GlProcLookup lookup) {
  std::string error;
  if (!loadGlFunctions(lookup, error)) throw std::runtime_error(error);
  GLuint vs = compile(GL_VERTEX_SHADER, shaders::kBlitVert, "shaders/blit.vert");
  GLuint fs = compile(GL_FRAGMENT_SHADER, shaders::kBlitFrag, "shaders/blit.frag");
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("blit shaders do not link");
  samplerLocation_ = glGetUniformLocation(program_, "frame");
  keepAlphaLocation_ = glGetUniformLocation(program_, "keepAlpha");
  glRowsLocation_ = glGetUniformLocation(program_, "glRows");
  glGenVertexArrays(1, &vertexArray_);
  for (unsigned* t : {&texture_, &sheetTexture_}) {
    glGenTextures(1, t);
    glBindTexture(GL_TEXTURE_2D, *t);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) throw std::runtime_error("ImGui OpenGL3 backend failed");
  // Builds the font atlas now: ImGui::NewFrame (in ViewerApp::frame) requires it to exist.
  ImGui_ImplOpenGL3_NewFrame();
}

FramePresenter::~FramePresenter() {
  ImGui_ImplOpenGL3_Shutdown();
  glDeleteTextures(1, &texture_);
  glDeleteTextures(1, &sheetTexture_);
  if (panelTexture_) glDeleteTextures(1, &panelTexture_);
  if (panelFramebuffer_) glExtra.deleteFramebuffers(1, &panelFramebuffer_);
  for (const OverlaySlot& s : overlaySlots_) glDeleteTextures(1, &s.texture);
  glDeleteVertexArrays(1, &vertexArray_);
  glDeleteProgram(program_);
}

void FramePresenter::blit(unsigned texture, bool keepAlpha, int imageW, int imageH, int framebufferW,
                          int framebufferH, const ViewportRect& area) {
  ViewportRect r = fitKeepingAspect(imageW, imageH, framebufferW, framebufferH);
  if (area.width > 0 && area.height > 0) {
    r = fitKeepingAspect(imageW, imageH, area.width, area.height);
    r.x += area.x;
    r.y += framebufferH - area.y - area.height;  // top-left origin to GL's bottom-left
  }
  glViewport(r.x, r.y, r.width, r.height);
  glDisable(GL_SCISSOR_TEST);
  if (keepAlpha) {
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ZERO);
  } else {
    glDisable(GL_BLEND);
  }
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture);
  glUseProgram(program_);
  glUniform1i(samplerLocation_, 0);
  glUniform1i(keepAlphaLocation_, keepAlpha ? 1 : 0);
  glUniform1i(glRowsLocation_, 0);
  glBindVertexArray(vertexArray_);
  glExtra.drawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glDisable(GL_BLEND);
  glViewport(0, 0, framebufferW, framebufferH);
}

void FramePresenter::renderPanelTexture(uint64_t serial, int framebufferW, int framebufferH) {
  if (!panelFramebuffer_) {
    glExtra.genFramebuffers(1, &panelFramebuffer_);
    glGenTextures(1, &panelTexture_);
    glBindTexture(GL_TEXTURE_2D, panelTexture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  glExtra.bindFramebuffer(GL_FRAMEBUFFER, panelFramebuffer_);
  if (panelW_ != framebufferW || panelH_ != framebufferH) {
    glBindTexture(GL_TEXTURE_2D, panelTexture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, framebufferW, framebufferH, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 nullptr);
    glExtra.framebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, panelTexture_, 0);
    if (glExtra.checkFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      glExtra.bindFramebuffer(GL_FRAMEBUFFER, 0);
      throw std::runtime_error("the panel's framebuffer object is incomplete");
    }
    panelW_ = framebufferW;
    panelH_ = framebufferH;
    serial = ~serial;  // new storage: draw whatever the serial says
  }
  if (serial != panelSerial_) {
    // ImGui blends colour with (alpha, 1 - alpha) and alpha with (1, 1 - alpha): over a transparent
    // texture that leaves the premultiplied colour and the coverage, which compositePanel puts over
    // the frame.
    glViewport(0, 0, framebufferW, framebufferH);
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    panelSerial_ = serial;
  }
  glExtra.bindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, framebufferW, framebufferH);
}

void FramePresenter::uploadTiles(const TileUpdate& tiles) {
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, sheetTexture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  if (tiles.frameId != sheetFrameId_) {
    // A new progressive frame: every texel transparent until its tile arrives.
    std::vector<uint8_t> clear(size_t(tiles.width) * size_t(tiles.height) * 4, 0);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, tiles.width, tiles.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 clear.data());
    sheetFrameId_ = tiles.frameId;
    sheetW_ = tiles.width;
    sheetH_ = tiles.height;
  }
  for (const TileUpdate::Tile& tile : tiles.tiles)
    glExtra.texSubImage2D(GL_TEXTURE_2D, 0, tile.rect.x0, tile.rect.y0, tile.rect.x1 - tile.rect.x0,
                          tile.rect.y1 - tile.rect.y0, GL_RGBA, GL_UNSIGNED_BYTE, tile.rgba.data());
}

void FramePresenter::draw(const Screen& screen, int framebufferW, int framebufferH, bool withPanel) {
  glViewport(0, 0, framebufferW, framebufferH);
  glClearColor(0.05f, 0.05f, 0.06f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  const Image* image = screen.image;
  if (image && image->width > 0 && image->height > 0) {
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, texture_);
    if (screen.serial != uploadedSerial_) {
      // Row 0 of the image (its top) becomes texture row v = 0; blit.vert flips v accordingly.
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
      if (image->width == uploadedW_ && image->height == uploadedH_) {
        glExtra.texSubImage2D(GL_TEXTURE_2D, 0, 0, 0, image->width, image->height, GL_RGBA, GL_UNSIGNED_BYTE,
                              image->rgba.data());
      } else {
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image->width, image->height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                     image->rgba.data());
        uploadedW_ = image->width;
        uploadedH_ = image->height;
      }
      uploadedSerial_ = screen.serial;
    }
    GLint filter = screen.smooth ? GL_LINEAR : GL_NEAREST;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
    blit(texture_, false, image->width, image->height, framebufferW, framebufferH, screen.area);
  }
  if (screen.tiles && screen.tiles->frameId != 0 &&
      (screen.tiles->frameId != sheetFrameId_ || !screen.tiles->tiles.empty()))
    uploadTiles(*screen.tiles);
  if (screen.showTiles && sheetFrameId_ != 0 && sheetW_ > 0 && sheetH_ > 0)
    blit(sheetTexture_, true, sheetW_, sheetH_, framebufferW, framebufferH, screen.area);
  if (withPanel) {
    if (screen.overlays && !screen.overlays->empty()) useOverlayTextures(*screen.overlays);
    if (!screen.cachePanel) {
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    } else {
      renderPanelTexture(screen.panelSerial, framebufferW, framebufferH);
      glViewport(0, 0, framebufferW, framebufferH);
      glDisable(GL_SCISSOR_TEST);
      glEnable(GL_BLEND);
      glBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      glActiveTexture(GL_TEXTURE0);
      glBindTexture(GL_TEXTURE_2D, panelTexture_);
      glUseProgram(program_);
      glUniform1i(samplerLocation_, 0);
      glUniform1i(keepAlphaLocation_, 1);
      glUniform1i(glRowsLocation_, 1);
      glBindVertexArray(vertexArray_);
      glExtra.drawArrays(GL_TRIANGLES, 0, 3);
      glBindVertexArray(0);
      glDisable(GL_BLEND);
    }
  }
}

void FramePresenter::useOverlayTextures(const std::vector<OverlayTexture>& overlays) {
  for (const OverlayTexture& o : overlays) {
    if (!o.image || o.image->width <= 0) continue;
    auto slot = std::find_if(overlaySlots_.begin(), overlaySlots_.end(),
                             [&](const OverlaySlot& s) { return s.marker == o.marker; });
    if (slot == overlaySlots_.end()) {
      OverlaySlot s{o.marker, 0, ~uint64_t(0)};
      glGenTextures(1, &s.texture);
      glBindTexture(GL_TEXTURE_2D, s.texture);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      overlaySlots_.push_back(s);
      slot = overlaySlots_.end() - 1;
    }
    if (slot->serial != o.serial) {
      glBindTexture(GL_TEXTURE_2D, slot->texture);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, o.image->width, o.image->height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                   o.image->rgba.data());
      slot->serial = o.serial;
    }
  }
  // ImGui's commands name the markers; give them this context's textures.
  ImDrawData* data = ImGui::GetDrawData();
  if (!data) return;
  for (int l = 0; l < data->CmdListsCount; ++l)
    for (ImDrawCmd& cmd : data->CmdLists[l]->CmdBuffer)
      for (const OverlaySlot& s : overlaySlots_)
        if (cmd.TextureId == s.marker) cmd.TextureId = reinterpret_cast<ImTextureID>(uintptr_t(s.texture));
}

void FramePresenter::readPixels(int width, int height, std::vector<uint8_t>& rgba) const {
  std::vector<uint8_t> bottomUp(size_t(width) * size_t(height) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glExtra.finish();
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
  rgba.resize(bottomUp.size());
  size_t row = size_t(width) * 4;
  for (int y = 0; y < height; ++y)
    std::copy_n(bottomUp.data() + size_t(height - 1 - y) * row, row, rgba.data() + size_t(y) * row);
  for (size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 255;
}

}  // namespace corridor::ui
