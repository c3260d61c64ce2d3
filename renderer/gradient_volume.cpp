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
  dirs_.assign(vol.voxelCount() * 3, 0);
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, d.z), [&](const tbb::blocked_range<int>& r) {
      for (int z = r.begin(); z != r.end(); ++z)
        for (int y = 0; y < d.y; ++y)
          for (int x = 0; x < d.x; ++x) {
            // One-sided at the border, central inside; in HU per mm so anisotropic voxels shade right.
            auto diff = [&](int a) {
              glm::ivec3 lo(x, y, z), hi(x, y, z);
              lo[a] = std::max(lo[a] - 1, 0);
              hi[a] = std::min(hi[a] + 1, d[a] - 1);
              if (hi[a] == lo[a]) return 0.0;
              return (double(vol.at(hi.x, hi.y, hi.z)) - double(vol.at(lo.x, lo.y, lo.z))) /
                     (double(hi[a] - lo[a]) * vol.spacing[a]);
            };
            double g[3] = {diff(0), diff(1), diff(2)};
            double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
            int8_t* out = &dirs_[vol.index(x, y, z) * 3];
            if (len < 1e-3) continue;  // flat: no direction, shading falls back to unlit-diffuse
            for (int a = 0; a < 3; ++a) out[a] = int8_t(std::lround(127.0 * g[a] / len));
          }
    });
  });
  lastMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace corridor
