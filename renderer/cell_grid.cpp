#include "renderer/cell_grid.h"

#include <algorithm>
#include <atomic>
#include <chrono>

#include <glm/common.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace corridor {

void CellGrid::classify(const Volume& volume, const TransferLut& lut, int threads) {
  auto t0 = std::chrono::steady_clock::now();
  const glm::ivec3 d = volume.dims;
  cellDims_ = glm::max(d - 1, glm::ivec3(1));
  blockDims_ = (cellDims_ + (kBlock - 1)) >> kBlockShift;
  codes_.assign(size_t(cellDims_.x) * size_t(cellDims_.y) * size_t(cellDims_.z), 0);
  leapable_.assign(size_t(blockDims_.x) * size_t(blockDims_.y) * size_t(blockDims_.z), 0);
  // Neighbour offsets; a one-voxel axis has a flat cell whose "upper" voxel is the same one.
  const size_t sx = d.x > 1 ? 1 : 0;
  const size_t sy = d.y > 1 ? size_t(d.x) : 0;
  const size_t sz = d.z > 1 ? size_t(d.x) * size_t(d.y) : 0;
  const int16_t* hu = volume.hu.data();
  std::atomic<size_t> spaceTotal{0};

  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, cellDims_.z), [&](const tbb::blocked_range<int>& r) {
      std::vector<int16_t> rowMin(size_t(d.x)), rowMax(size_t(d.x));
      size_t space = 0;
      for (int k = r.begin(); k != r.end(); ++k) {
        for (int j = 0; j < cellDims_.y; ++j) {
          // Min/max over the 4 voxels of each (y, z) column pair, then pairs along x.
          const int16_t* base = hu + volume.index(0, j, k);
          for (int i = 0; i < d.x; ++i) {
            int16_t a = base[i], b = base[i + sy], c = base[i + sz], e = base[i + sy + sz];
            rowMin[i] = std::min(std::min(a, b), std::min(c, e));
            rowMax[i] = std::max(std::max(a, b), std::max(c, e));
          }
          uint8_t* out = codes_.data() + cellIndex(0, j, k);
          for (int i = 0; i < cellDims_.x; ++i) {
            int lo = std::min(rowMin[i], rowMin[i + sx]);
            int hi = std::max(rowMax[i], rowMax[i + sx]);
            // Margin of 1 HU: the interpolated value's LUT neighbour may sit one entry beyond max.
            bool isSpace = lut.transparentOver(lo - 1, hi + 1);
            out[i] = isSpace ? 0 : 1;
            space += isSpace;
          }
        }
      }
      spaceTotal += space;
    });
    // Leapable blocks: all cells in the block plus a one-cell margin are space.
    tbb::parallel_for(tbb::blocked_range<int>(0, blockDims_.z), [&](const tbb::blocked_range<int>& r) {
      for (int bk = r.begin(); bk != r.end(); ++bk)
        for (int bj = 0; bj < blockDims_.y; ++bj)
          for (int bi = 0; bi < blockDims_.x; ++bi) {
            glm::ivec3 lo = glm::max(glm::ivec3(bi, bj, bk) * kBlock - 1, glm::ivec3(0));
            glm::ivec3 hi = glm::min(glm::ivec3(bi + 1, bj + 1, bk + 1) * kBlock + 1, cellDims_);
            bool empty = true;
            for (int k = lo.z; k < hi.z && empty; ++k)
              for (int j = lo.y; j < hi.y && empty; ++j) {
                const uint8_t* row = codes_.data() + cellIndex(0, j, k);
                for (int i = lo.x; i < hi.x; ++i)
                  if (row[i]) {
                    empty = false;
                    break;
                  }
              }
            leapable_[size_t(bi) + size_t(blockDims_.x) * (size_t(bj) + size_t(blockDims_.y) * size_t(bk))] =
                empty ? 1 : 0;
          }
    });
  });
  spaceCells_ = spaceTotal.load();
  lastMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace corridor
