#pragma once
// Per-voxel gradient directions for shading: central differences in world mm, normalised and stored
// as int8 x 3 (1.5x the int16 volume's bytes). Built once per volume, and only when a frame shades.
#include <cmath>
#include <cstdint>
#include <vector>

#include "renderer/volume.h"

namespace corridor {

// Direction of voxel (x, y, z): central differences (one-sided at the border) in HU per mm, scaled to
// length 127 and rounded half away from zero; (0, 0, 0) where the volume is flat. invSpan holds
// 1 / spacing per axis as float. GradientVolume and GradientBricks both store exactly this.
inline void centralDifferenceDirection(const Volume& vol, const float invSpan[3], int x, int y, int z,
                                       int8_t out[3]) {
  const glm::ivec3 d = vol.dims;
  const int16_t* p = vol.hu.data() + vol.index(x, y, z);
  const ptrdiff_t sy = d.x, sz = ptrdiff_t(d.x) * d.y;
  const ptrdiff_t xl = x > 0 ? -1 : 0, xh = x + 1 < d.x ? 1 : 0;
  const ptrdiff_t yl = y > 0 ? -sy : 0, yh = y + 1 < d.y ? sy : 0;
  const ptrdiff_t zl = z > 0 ? -sz : 0, zh = z + 1 < d.z ? sz : 0;
  auto factor = [](float inv, int low, int high) {
    const int n = low + high;
    return inv / float(n > 0 ? n : 1);
  };
  const float fx = factor(invSpan[0], x > 0, x + 1 < d.x), fy = factor(invSpan[1], y > 0, y + 1 < d.y);
  const float fz = factor(invSpan[2], z > 0, z + 1 < d.z);
  const float g[3] = {float(int(p[xh]) - int(p[xl])) * fx, float(int(p[yh]) - int(p[yl])) * fy,
                      float(int(p[zh]) - int(p[zl])) * fz};
  const float len2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
  if (len2 < 1e-6f) {  // flat: no direction, shading falls back to unlit-diffuse
    out[0] = out[1] = out[2] = 0;
    return;
  }
  const float scale = 127.f / std::sqrt(len2);
  for (int a = 0; a < 3; ++a) {
    const float v = g[a] * scale;
    out[a] = int8_t(v >= 0.f ? int(v + 0.5f) : -int(-v + 0.5f));  // round half away from zero
  }
}

// The eager form: every voxel, built in parallel. The renderer shades from GradientBricks, built
// lazily; this is their reference (tested equal).
class GradientVolume {
 public:
  void build(const Volume& volume, int threads);
  bool empty() const { return dirs_.empty(); }
  const int8_t* data() const { return dirs_.data(); }  // x, y, z per voxel, volume order
  double lastBuildMs() const { return lastMs_; }

 private:
  std::vector<int8_t> dirs_;
  double lastMs_ = 0;
};

}  // namespace corridor
