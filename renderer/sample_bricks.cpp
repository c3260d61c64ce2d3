#include "renderer/sample_bricks.h"

#include <sys/mman.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <glm/common.hpp>
#include <new>

namespace corridor {

SampleBricks::SampleBricks() = default;

SampleBricks::~SampleBricks() {
  reset();
}

void SampleBricks::reset() {
  if (data_) munmap(data_, mappedBytes_);
  data_ = nullptr;
  mappedBytes_ = 0;
  brickDims_ = glm::ivec3(0);
}

void SampleBricks::build(const Volume& volume, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  reset();
  const glm::ivec3 d = volume.dims;
  const glm::ivec3 cellDims = glm::max(d - 1, glm::ivec3(1));
  brickDims_ = (cellDims + kCellMask) >> kCellShift;
  mappedBytes_ = std::max<size_t>(bytes(), 1);
  void* p = mmap(nullptr, mappedBytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) {
    mappedBytes_ = 0;
    brickDims_ = glm::ivec3(0);
    throw std::bad_alloc();
  }
  // 2 MB pages where the kernel gives them: a brick row of a 512-voxel axis spans 93 KB, so a frame's
  // rays touch far more 4 KB pages than the TLB holds. Only a hint; the layout does not depend on it.
  madvise(p, mappedBytes_, MADV_HUGEPAGE);
  data_ = static_cast<int16_t*>(p);

  const int16_t* hu = volume.hu.data();
  const size_t rowStride = size_t(d.x), sliceStride = size_t(d.x) * size_t(d.y);
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    // One task per row of bricks along x: it reads 9 voxel rows per brick row in order and writes
    // its bricks' 729 samples each.
    tbb::parallel_for(
        tbb::blocked_range2d<int>(0, brickDims_.z, 0, brickDims_.y), [&](const tbb::blocked_range2d<int>& r) {
          for (int bk = r.rows().begin(); bk != r.rows().end(); ++bk)
            for (int bj = r.cols().begin(); bj != r.cols().end(); ++bj)
              for (int z = 0; z < kVoxelsPerAxis; ++z)
                for (int y = 0; y < kVoxelsPerAxis; ++y) {
                  const int vz = std::min(bk * kCellsPerAxis + z, d.z - 1);
                  const int vy = std::min(bj * kCellsPerAxis + y, d.y - 1);
                  const int16_t* row = hu + size_t(vy) * rowStride + size_t(vz) * sliceStride;
                  int16_t* out = data_ + indexOf(0, bj * kCellsPerAxis, bk * kCellsPerAxis, 0, y, z);
                  for (int bi = 0; bi < brickDims_.x; ++bi, out += kBrickSamples) {
                    const int x0 = bi * kCellsPerAxis;
                    if (x0 + kCellsPerAxis < d.x) {
                      std::memcpy(out, row + x0, kVoxelsPerAxis * sizeof(int16_t));
                    } else {
                      for (int x = 0; x < kVoxelsPerAxis; ++x) out[x] = row[std::min(x0 + x, d.x - 1)];
                    }
                  }
                }
        });
  });
  lastMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace corridor
