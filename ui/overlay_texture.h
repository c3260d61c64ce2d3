#pragma once
// An image the ImGui panel draws (ImGui::Image) that the frame presenter uploads: ImGui's draw
// commands carry `marker` as their texture id, and the presenter, which owns every GL object of its
// context, swaps in its own texture for it. So UI code makes no GL call and holds no GL name.
#include <cstdint>
#include <memory>

#include "renderer/image.h"

namespace corridor::ui {

struct OverlayTexture {
  void* marker = nullptr;              // the ImTextureID the UI passed to ImGui::Image
  std::shared_ptr<const Image> image;  // RGBA rows top-down
  uint64_t serial = 0;                 // changes whenever image's pixels change
};

// Markers far above any GL texture name, one per slot.
inline void* overlayMarker(int slot) {
  return reinterpret_cast<void*>(uintptr_t(0x7ead0000u) + uintptr_t(slot));
}

}  // namespace corridor::ui
