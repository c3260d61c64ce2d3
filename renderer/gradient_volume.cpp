#include "renderer/gradient_volume.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace corridor {

void GradientVolume::build(const Volume& vol, int threads) {
  auto t0 = std::chrono::steady_clock::now();
  const glm::ivec3 d = vol.dims;
  // One pad byte: the ray kernels load each voxel's x, y, z as 4 bytes.
  dirs_.assign(vol.voxelCount() * 3 + 1, 0);
  const float invSpan[3] = {float(1.0 / vol.spacing.x), float(1.0 / vol.spacing.y),
                            float(1.0 / vol.spacing.z)};
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, d.z), [&](const tbb::blocked_range<int>& r) {
      for (int z = r.begin(); z != r.end(); ++z)
        for (int y = 0; y < d.y; ++y) {
          int8_t* out = &dirs_[vol.index(0, y, z) * 3];
          for (int x = 0; x < d.x; ++x, out += 3) shadingGradient(vol, invSpan, x, y, z, out);
        }
    });
  });
  lastMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace corridor
