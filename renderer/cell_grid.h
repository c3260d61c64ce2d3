#pragma once
// The paper's pre-processing step: every cell (the 2x2x2 voxels with lower corner (i,j,k)) gets a
// one-byte code, space (transparent for every value its voxels span) or non-space.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "renderer/transfer_function.h"
#include "renderer/volume.h"

namespace corridor {

class CellGrid {
 public:
  static constexpr int kBlockShift = 3;  // blocks of 8x8x8 cells for leaping across empty regions
  static constexpr int kBlock = 1 << kBlockShift;

  // Conservative: a cell is space only when the LUT is transparent over [min-1, max+1] of its eight
  // voxels, so no sample interpolated inside it can have non-zero opacity. Runs on all threads.
  void classify(const Volume& volume, const TransferLut& lut, int threads);

  glm::ivec3 cellDims() const { return cellDims_; }
  glm::ivec3 blockDims() const { return blockDims_; }
  bool isSpace(int i, int j, int k) const { return codes_[cellIndex(i, j, k)] == 0; }
  const uint8_t* codes() const { return codes_.data(); }
  // A block is "leapable" when all its cells and a one-cell margin around it are space: a ray segment
  // inside the block box then passes only space cells even after rounding.
  bool blockLeapable(int bi, int bj, int bk) const {
    return leapable_[size_t(bi) + size_t(blockDims_.x) * (size_t(bj) + size_t(blockDims_.y) * size_t(bk))] != 0;
  }
  const uint8_t* leapable() const { return leapable_.data(); }
  size_t cellIndex(int i, int j, int k) const {
    return size_t(i) + size_t(cellDims_.x) * (size_t(j) + size_t(cellDims_.y) * size_t(k));
  }

  size_t spaceCells() const { return spaceCells_; }
  size_t cellCount() const { return codes_.size(); }
  double lastClassifyMs() const { return lastMs_; }
  size_t memoryBytes() const { return codes_.capacity() + leapable_.capacity(); }

 private:
  glm::ivec3 cellDims_{0};   // max(dims - 1, 1) per axis: a 1-voxel axis still has one (flat) cell
  glm::ivec3 blockDims_{0};
  std::vector<uint8_t> codes_;     // 0 = space, 1 = non-space
  std::vector<uint8_t> leapable_;  // per block, see blockLeapable
  size_t spaceCells_ = 0;
  double lastMs_ = 0;
};

}  // namespace corridor
