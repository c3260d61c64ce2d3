#include "renderer/cell_grid.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <glm/common.hpp>
#include <limits>
#include <utility>

namespace corridor {

namespace {

// One row of cells from the per-column voxel minima and maxima (mn, mx; the cell's x partner at +sx):
// a cell is space when lo > runLo and hi < runHi for one of the four (see classify). Plain loops over
// restrict pointers, so the compiler vectorises them. Returns the number of space cells.
size_t classifyRowAgainstRuns(const int16_t* __restrict mn, const int16_t* __restrict mx, size_t sx,
                              int cells, const int runLo[4], const int runHi[4], uint8_t* __restrict out) {
  const int a0 = runLo[0], a1 = runLo[1], a2 = runLo[2], a3 = runLo[3];
  const int b0 = runHi[0], b1 = runHi[1], b2 = runHi[2], b3 = runHi[3];
  size_t space = 0;
  for (int i = 0; i < cells; ++i) {
    const int lo = std::min(mn[i], mn[i + sx]);
    const int hi = std::max(mx[i], mx[i + sx]);
    const int isSpace =
        ((lo > a0) & (hi < b0)) | ((lo > a1) & (hi < b1)) | ((lo > a2) & (hi < b2)) | ((lo > a3) & (hi < b3));
    out[i] = uint8_t(1 - isSpace);
    space += size_t(isSpace);
  }
  return space;
}

}  // namespace

void CellGrid::classify(const Volume& volume, const TransferLut& lut, int threads) {
  auto t0 = std::chrono::steady_clock::now();
  const glm::ivec3 d = volume.dims;
  cellDims_ = glm::max(d - 1, glm::ivec3(1));
  const int brick = 1 << kBrickShift;
  brickDims_ = (cellDims_ + (brick - 1)) >> kBrickShift;
  constexpr size_t kWordPad = 3;  // see codes()
  codes_.assign(size_t(cellDims_.x) * size_t(cellDims_.y) * size_t(cellDims_.z) + kWordPad, 0);
  brickDistance_.assign(size_t(brickDims_.x) * size_t(brickDims_.y) * size_t(brickDims_.z) + kWordPad, 0);
  // Neighbour offsets; a one-voxel axis has a flat cell whose "upper" voxel is the same one.
  const size_t sx = d.x > 1 ? 1 : 0;
  const size_t sy = d.y > 1 ? size_t(d.x) : 0;
  const size_t sz = d.z > 1 ? size_t(d.x) * size_t(d.y) : 0;
  const int16_t* hu = volume.hu.data();
  std::atomic<size_t> spaceTotal{0};

  // The LUT's space ranges [first, last] (TransferLut::spaceRanges): a cell with voxel range [lo, hi]
  // is space when one range holds it, that is lo > first - 1 and hi < last + 1. Transfer functions have
  // a handful of ranges; more fall back to TransferLut::spaceOver per cell.
  constexpr size_t kMaxRuns = 4;
  const std::vector<std::pair<int, int>>& ranges = lut.spaceRanges;
  int runLo[kMaxRuns], runHi[kMaxRuns];
  for (size_t r2 = 0; r2 < kMaxRuns; ++r2) {
    const bool used = r2 < ranges.size();
    runLo[r2] = used ? ranges[r2].first - 1 : 0;
    runHi[r2] = used ? ranges[r2].second + 1 : std::numeric_limits<int>::min();
  }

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
          if (ranges.size() <= kMaxRuns) {
            space += classifyRowAgainstRuns(rowMin.data(), rowMax.data(), sx, cellDims_.x, runLo, runHi, out);
            continue;
          }
          for (int i = 0; i < cellDims_.x; ++i) {
            int lo = std::min(rowMin[i], rowMin[i + sx]);
            int hi = std::max(rowMax[i], rowMax[i + sx]);
            bool isSpace = lut.spaceOver(lo, hi);
            out[i] = isSpace ? 0 : 1;
            space += isSpace;
          }
        }
      }
      spaceTotal += space;
    });
    // Occupied bricks (a non-space cell inside or within one cell): distance 0, else "far". Per layer
    // of bricks: each cell row is OR-ed over the layer's z window (cells 4bk-1 .. 4bk+4), each brick's
    // x window (4bi-1 .. 4bi+4) of that is one masked 8-byte load, and the row is OR-ed into the one or
    // two brick rows whose y window holds it.
    tbb::parallel_for(tbb::blocked_range<int>(0, brickDims_.z), [&](const tbb::blocked_range<int>& r) {
      const int cx = cellDims_.x;
      // Cell i at zRow[1 + i]; zeros before cell 0 and past the last cell stand for the volume's edge.
      std::vector<uint8_t> zRow(size_t(cx) + 16, 0);
      std::vector<uint8_t> layer(size_t(brickDims_.x) * size_t(brickDims_.y));
      constexpr uint64_t kSixBytes = (uint64_t(1) << 48) - 1;
      for (int bk = r.begin(); bk != r.end(); ++bk) {
        std::fill(layer.begin(), layer.end(), 0);
        const int k0 = std::max(bk * brick - 1, 0), k1 = std::min((bk + 1) * brick + 1, cellDims_.z);
        for (int j = 0; j < cellDims_.y; ++j) {
          uint8_t* z = zRow.data() + 1;
          const uint8_t* first = codes_.data() + cellIndex(0, j, k0);
          std::copy(first, first + cx, z);
          for (int k = k0 + 1; k < k1; ++k) {
            const uint8_t* row = codes_.data() + cellIndex(0, j, k);
            for (int i = 0; i < cx; ++i) z[i] |= row[i];
          }
          // Brick rows bj whose window 4bj-1 .. 4bj+4 holds row j.
          const int bjLo = j <= brick ? 0 : (j - 1) / brick;
          const int bjHi = std::min((j + 1) / brick, brickDims_.y - 1);
          for (int bi = 0; bi < brickDims_.x; ++bi) {
            uint64_t window;
            std::memcpy(&window, zRow.data() + size_t(bi) * brick, sizeof window);  // cells 4bi-1 .. 4bi+6
            const uint8_t any = (window & kSixBytes) != 0;
            for (int bj = bjLo; bj <= bjHi; ++bj)
              layer[size_t(bj) * size_t(brickDims_.x) + size_t(bi)] |= any;
          }
        }
        for (int bj = 0; bj < brickDims_.y; ++bj)
          for (int bi = 0; bi < brickDims_.x; ++bi)
            brickDistance_[brickIndex(bi, bj, bk)] =
                layer[size_t(bj) * size_t(brickDims_.x) + size_t(bi)] ? 0 : 255;
      }
    });
  });
  // Chebyshev distance by two chamfer passes with unit weights over the 26-neighbourhood, which is
  // exact for that metric. The brick grid is 1/64 of the cells, so this serial pass stays cheap.
  const glm::ivec3 bd = brickDims_;
  auto relax = [&](int dz0, int dz1, int step) {
    for (int k = step > 0 ? 0 : bd.z - 1; k >= 0 && k < bd.z; k += step)
      for (int j = step > 0 ? 0 : bd.y - 1; j >= 0 && j < bd.y; j += step)
        for (int i = step > 0 ? 0 : bd.x - 1; i >= 0 && i < bd.x; i += step) {
          uint8_t& dist = brickDistance_[brickIndex(i, j, k)];
          if (dist == 0) continue;
          int best = dist;
          // Neighbours already visited in this pass's raster order.
          for (int dz = dz0; dz <= dz1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                int order = (dz * 3 + dy) * 3 + dx;  // negative = earlier in the forward raster
                if (order * step >= 0) continue;
                int ni = i + dx, nj = j + dy, nk = k + dz;
                if (ni < 0 || nj < 0 || nk < 0 || ni >= bd.x || nj >= bd.y || nk >= bd.z) continue;
                best = std::min(best, brickDistance_[brickIndex(ni, nj, nk)] + 1);
              }
          dist = uint8_t(std::min(best, 255));
        }
  };
  relax(-1, 0, 1);  // forward: neighbours with smaller (z, y, x)
  relax(0, 1, -1);  // backward: neighbours with larger (z, y, x)
  spaceCells_ = spaceTotal.load();
  lastMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace corridor
