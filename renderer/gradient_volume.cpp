#include "renderer/gradient_volume.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace corridor {

void GradientVolume::build(const Volume& vol, int threads) {
  auto t0 = std::chrono::steady_clock::now();
  const glm::ivec3 d = vol.dims;
  // One pad byte: the ray kernels load each voxel's x, y, z as 4 bytes.
  dirs_.assign(vol.voxelCount() * 3 + 1, 0);
  const float invSpan[3] = {float(1.0 / vol.spacing.x), float(1.0 / vol.spacing.y), float(1.0 / vol.spacing.z)};
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, d.z), [&](const tbb::blocked_range<int>& r) {
      const ptrdiff_t sy = d.x, sz = ptrdiff_t(d.x) * d.y;
      for (int z = r.begin(); z != r.end(); ++z) {
        // One-sided at the border, central inside; in HU per mm so anisotropic voxels shade right.
        const ptrdiff_t zl = z > 0 ? -sz : 0, zh = z + 1 < d.z ? sz : 0;
        const float fz = invSpan[2] / float((z > 0) + (z + 1 < d.z) > 0 ? (z > 0) + (z + 1 < d.z) : 1);
        for (int y = 0; y < d.y; ++y) {
          const ptrdiff_t yl = y > 0 ? -sy : 0, yh = y + 1 < d.y ? sy : 0;
          const float fy = invSpan[1] / float((y > 0) + (y + 1 < d.y) > 0 ? (y > 0) + (y + 1 < d.y) : 1);
          const int16_t* row = vol.hu.data() + vol.index(0, y, z);
          int8_t* out = &dirs_[vol.index(0, y, z) * 3];
          for (int x = 0; x < d.x; ++x, out += 3) {
            const int16_t* p = row + x;
            const ptrdiff_t xl = x > 0 ? -1 : 0, xh = x + 1 < d.x ? 1 : 0;
            const float fx = invSpan[0] / float((x > 0) + (x + 1 < d.x) > 0 ? (x > 0) + (x + 1 < d.x) : 1);
            float g[3] = {float(int(p[xh]) - int(p[xl])) * fx, float(int(p[yh]) - int(p[yl])) * fy,
                          float(int(p[zh]) - int(p[zl])) * fz};
            float len2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
            if (len2 < 1e-6f) continue;  // flat: no direction, shading falls back to unlit-diffuse
            float scale = 127.f / std::sqrt(len2);
            for (int a = 0; a < 3; ++a) {
              float v = g[a] * scale;
              out[a] = int8_t(v >= 0.f ? int(v + 0.5f) : -int(-v + 0.5f));  // round half away from zero
            }
          }
        }
      }
    });
  });
  lastMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace corridor
