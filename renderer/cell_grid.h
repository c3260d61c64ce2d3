#pragma once
// The paper's pre-processing step: every cell (the 2x2x2 voxels with lower corner (i,j,k)) gets a
// one-byte code, space (transparent for every value its voxels span) or non-space.
#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "renderer/transfer_function.h"
#include "renderer/volume.h"

namespace corridor {

class CellGrid {
 public:
  // Bricks of 4x4x4 cells carry a leaping distance (see brickDistance).
  static constexpr int kBrickShift = 2;
  static constexpr int kBrickCells = 1 << kBrickShift;  // cells per brick edge
  static constexpr int kBrickMask = kBrickCells - 1;    // cell index within its brick

  // Conservative: a cell is space only when one of the LUT's space ranges holds [min, max] of its eight
  // voxels (TransferLut::spaceOver), so no segment between samples interpolated inside it, or in it and
  // a space cell sharing a voxel, can have non-zero opacity. Runs on all threads.
  void classify(const Volume& volume, const TransferLut& lut, int threads);

  glm::ivec3 cellDims() const { return cellDims_; }
  bool isSpace(int i, int j, int k) const { return codes_[cellIndex(i, j, k)] == 0; }
  // Three zero bytes follow the last code and the last brick distance: the ray packets read each as a
  // 32-bit word.
  const uint8_t* codes() const { return codes_.data(); }
  size_t cellIndex(int i, int j, int k) const {
    return size_t(i) + size_t(cellDims_.x) * (size_t(j) + size_t(cellDims_.y) * size_t(k));
  }

  // A brick is occupied when a non-space cell lies in it or within one cell of it. brickDistance is
  // the Chebyshev distance in bricks to the nearest occupied brick (0 = occupied, capped at 255):
  // with distance d >= 1, every cell within 4(d-1)+1 cells of the brick's box is space, so a ray may
  // leap to the exit of the box grown by d-1 bricks, even after rounding.
  glm::ivec3 brickDims() const { return brickDims_; }
  uint8_t brickDistance(int bi, int bj, int bk) const { return brickDistance_[brickIndex(bi, bj, bk)]; }
  const uint8_t* brickDistances() const { return brickDistance_.data(); }
  size_t brickIndex(int bi, int bj, int bk) const {
    return size_t(bi) + size_t(brickDims_.x) * (size_t(bj) + size_t(brickDims_.y) * size_t(bk));
  }

  size_t spaceCells() const { return spaceCells_; }
  size_t cellCount() const { return size_t(cellDims_.x) * size_t(cellDims_.y) * size_t(cellDims_.z); }
  double lastClassifyMs() const { return lastMs_; }

 private:
  glm::ivec3 cellDims_{0};  // max(dims - 1, 1) per axis: a 1-voxel axis still has one (flat) cell
  glm::ivec3 brickDims_{0};
  std::vector<uint8_t> codes_;          // 0 = space, 1 = non-space
  std::vector<uint8_t> brickDistance_;  // see brickDistance
  size_t spaceCells_ = 0;
  double lastMs_ = 0;
};

}  // namespace corridor
