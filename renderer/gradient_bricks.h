#pragma once
// Shading gradients built lazily, one brick at a time, by the ray that first needs them. A brick is
// the 4x4x4 cells of CellGrid's bricks; it stores the 5x5x5 voxels those cells' corners touch (the
// upper face is the next brick's lower face, stored twice), each as GradientVolume stores it, so a
// sample's eight corners lie in the brick of its cell. Only bricks that rays shade in are built: about
// the mucosa surface of a colon, not the body behind it. Thread-safe: render threads build
// concurrently, each brick exactly once.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <memory>

#include "renderer/volume.h"

namespace corridor {

class GradientBricks {
 public:
  static constexpr int kVoxelsPerAxis = 5;
  // 5^3 voxels x 3 bytes, padded so that reading a voxel's x, y, z as one 4-byte word stays inside.
  static constexpr size_t kBrickBytes = 384;
  // Byte offsets inside a brick of the +x, +y and +z neighbour voxels.
  static constexpr uint32_t kStepX = 3, kStepY = 3 * kVoxelsPerAxis,
                            kStepZ = 3 * kVoxelsPerAxis * kVoxelsPerAxis;
  // Brick states below this are not built yet (0 = empty, 1 = being built); a built brick's state is
  // its slot + kFirstSlot, and its data lies at pool() + slot * kBrickBytes.
  static constexpr uint32_t kFirstSlot = 2;

  GradientBricks();
  ~GradientBricks();
  GradientBricks(const GradientBricks&) = delete;
  GradientBricks& operator=(const GradientBricks&) = delete;

  // Forgets every brick and prepares for `volume` (which must outlive the bricks' use). Reserves
  // address space for all bricks; memory is committed only as bricks are built.
  void reset(const Volume* volume);
  bool empty() const { return volume_ == nullptr; }

  // Built data of brick (bi, bj, bk) in cell-brick units, building it first if needed.
  const int8_t* brick(int bi, int bj, int bk) const {
    const size_t index = brickIndex(bi, bj, bk);
    uint32_t s = states_[index].load(std::memory_order_acquire);
    if (s < kFirstSlot) s = build(index);
    return pool_ + size_t(s - kFirstSlot) * kBrickBytes;
  }
  // Builds brick `index` if needed and returns its state (slot + kFirstSlot).
  uint32_t ensure(size_t index) const {
    uint32_t s = states_[index].load(std::memory_order_acquire);
    return s < kFirstSlot ? build(index) : s;
  }
  size_t brickIndex(int bi, int bj, int bk) const {
    return size_t(bi) + size_t(brickDims_.x) * (size_t(bj) + size_t(brickDims_.y) * size_t(bk));
  }
  glm::ivec3 brickDims() const { return brickDims_; }
  size_t brickCount() const { return brickCount_; }
  // For the ray packets: per-brick states (read as 32-bit words) and the data pool.
  const uint32_t* states() const { return reinterpret_cast<const uint32_t*>(states_.get()); }
  const int8_t* pool() const { return pool_; }
  // Bricks built since reset, and since the last call to takeBuiltCount (statistics).
  size_t builtCount() const { return nextSlot_.load(); }
  size_t takeNewlyBuilt() const;

 private:
  uint32_t build(size_t index) const;

  const Volume* volume_ = nullptr;
  glm::ivec3 brickDims_{0};
  size_t brickCount_ = 0;
  float invSpan_[3] = {1, 1, 1};
  std::unique_ptr<std::atomic<uint32_t>[]> states_;
  int8_t* pool_ = nullptr;  // reserved with mmap, committed on first touch
  size_t poolBytes_ = 0;
  mutable std::atomic<uint32_t> nextSlot_{0};
  mutable std::atomic<size_t> reported_{0};
};

}  // namespace corridor
