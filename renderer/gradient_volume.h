#pragma once
// Per-voxel gradients for shading, stored as int8 x 3 (1.5x the int16 volume's bytes). Built once per
// volume, and only when a frame shades.
//
// Each voxel holds the gradient of the volume blurred by [1 2 1]/4 on every axis (central differences
// of the blur, in HU per mm), with its length compressed to 127 |g| / (|g| + kShadingGradientKneeHuPerMm)
// and its direction kept. So interpolating the eight corners of a sample weights each by its gradient
// strength: a wall's strong edges dominate the noise-level gradients beside them (which, normalised to
// full length as before, turned the shading of a noisy wall into a texture the step resolves), and the
// blur takes most of the voxel noise out of the direction. Both cut the shading's step error
// (docs/sampling.md).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "renderer/volume.h"

namespace corridor {

// Gradient length (HU per mm) stored as half the int8 range: a colon wall's 500-1000 HU/mm keep most of
// the range, CT noise's few HU/mm after the blur a few units.
inline constexpr float kShadingGradientKneeHuPerMm = 300.f;

// The taps per axis, integer: along it, the [1 2 1] blur then the central difference, [-1 -2 0 2 1] (over
// 8, the central difference's 1/2 included); across it, [1 2 1] by [1 2 1] (over 16).
inline constexpr int kShadingGradientAlong[5] = {-1, -2, 0, 2, 1}, kShadingGradientAcross[3] = {1, 2, 1};

// The stored form of a gradient from its integer tap sums per axis (in HU, before the 1/128 and the
// spacing): direction kept, length compressed, rounded half away from zero; (0, 0, 0) where flat.
inline void storeShadingGradient(const int sum[3], const float invSpan[3], int8_t out[3]) {
  float g[3];
  for (int a = 0; a < 3; ++a) g[a] = float(sum[a]) * (invSpan[a] / 128.f);
  const float len2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
  if (len2 < 1e-6f) {  // flat: no direction, shading falls back to unlit-diffuse
    out[0] = out[1] = out[2] = 0;
    return;
  }
  const float len = std::sqrt(len2);
  const float scale = 127.f / (len + kShadingGradientKneeHuPerMm);
  for (int a = 0; a < 3; ++a) {
    const float v = g[a] * scale;
    out[a] = int8_t(v >= 0.f ? int(v + 0.5f) : -int(-v + 0.5f));
  }
}

// Shading gradient of voxel (x, y, z) as described above; neighbours beyond the volume repeat its
// border voxels (an axis of one voxel gets a zero component). invSpan holds 1 / spacing per axis as
// float. Rounded half away from zero; (0, 0, 0) where the blurred volume is flat. GradientVolume and
// GradientBricks both store exactly this.
inline void shadingGradient(const Volume& vol, const float invSpan[3], int x, int y, int z, int8_t out[3]) {
  const glm::ivec3 d = vol.dims;
  // Offsets of the voxels -2..2 along each axis, clamped to the volume.
  ptrdiff_t off[3][5];
  const int at[3] = {x, y, z}, n[3] = {d.x, d.y, d.z};
  const ptrdiff_t stride[3] = {1, d.x, ptrdiff_t(d.x) * d.y};
  for (int a = 0; a < 3; ++a)
    for (int t = -2; t <= 2; ++t)
      off[a][t + 2] = ptrdiff_t(std::clamp(at[a] + t, 0, n[a] - 1) - at[a]) * stride[a];
  const int16_t* p = vol.hu.data() + vol.index(x, y, z);
  int sum[3];
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    sum[a] = 0;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        const int16_t* q = p + off[b][i + 1] + off[c][j + 1];
        int line = 0;
        for (int t = 0; t < 5; ++t) line += kShadingGradientAlong[t] * int(q[off[a][t]]);
        sum[a] += kShadingGradientAcross[i] * kShadingGradientAcross[j] * line;
      }
  }
  storeShadingGradient(sum, invSpan, out);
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
