#pragma once
// Output of one render: RGBA8 rows top-down, and the first-hit depth per pixel.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace corridor {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4, row 0 at the top, alpha always 255
  // Distance in mm along each pixel's ray from the eye (perspective) or the image plane (parallel)
  // to its first sample with non-zero opacity; +infinity where the ray meets nothing.
  std::vector<float> depth;

  void resize(int w, int h) {
    width = w;
    height = h;
    rgba.assign(size_t(w) * size_t(h) * 4, 0);
    depth.assign(size_t(w) * size_t(h), std::numeric_limits<float>::infinity());
  }
  size_t pixelCount() const { return size_t(width) * size_t(height); }
};

}  // namespace corridor
