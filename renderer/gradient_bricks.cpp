#include "renderer/gradient_bricks.h"

#include <sys/mman.h>

#include <algorithm>
#include <glm/common.hpp>
#include <new>
#include <thread>

#include "renderer/cell_grid.h"
#include "renderer/gradient_volume.h"

namespace corridor {

GradientBricks::GradientBricks() = default;

GradientBricks::~GradientBricks() {
  reset(nullptr);
}

void GradientBricks::reset(const Volume* volume) {
  if (pool_) munmap(pool_, poolBytes_);
  pool_ = nullptr;
  poolBytes_ = 0;
  states_.reset();
  nextSlot_ = 0;
  reported_ = 0;
  volume_ = volume;
  brickCount_ = 0;
  brickDims_ = glm::ivec3(0);
  if (!volume) return;
  const glm::ivec3 cellDims = glm::max(volume->dims - 1, glm::ivec3(1));
  brickDims_ = (cellDims + ((1 << CellGrid::kBrickShift) - 1)) >> CellGrid::kBrickShift;
  brickCount_ = size_t(brickDims_.x) * size_t(brickDims_.y) * size_t(brickDims_.z);
  for (int a = 0; a < 3; ++a) invSpan_[a] = float(1.0 / volume->spacing[a]);
  states_ = std::make_unique<std::atomic<uint32_t>[]>(brickCount_);  // value-initialised: all empty
  // Address space for every brick; the kernel commits (zeroed) pages only when a brick is written.
  poolBytes_ = brickCount_ * kBrickBytes;
  void* p =
      mmap(nullptr, poolBytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  pool_ = static_cast<int8_t*>(p);
}

uint32_t GradientBricks::build(size_t index) const {
  std::atomic<uint32_t>& state = states_[index];
  uint32_t expected = 0;
  if (!state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
    // Built, or being built by another thread: wait for its slot.
    while ((expected = state.load(std::memory_order_acquire)) < kFirstSlot) std::this_thread::yield();
    return expected;
  }
  const uint32_t slot = nextSlot_.fetch_add(1, std::memory_order_relaxed);
  int8_t* out = pool_ + size_t(slot) * kBrickBytes;
  const glm::ivec3 d = volume_->dims;
  const int bi = int(index % size_t(brickDims_.x));
  const int bj = int(index / size_t(brickDims_.x) % size_t(brickDims_.y));
  const int bk = int(index / (size_t(brickDims_.x) * size_t(brickDims_.y)));
  const int brick = 1 << CellGrid::kBrickShift;
  for (int z = 0; z < kVoxelsPerAxis; ++z)
    for (int y = 0; y < kVoxelsPerAxis; ++y)
      for (int x = 0; x < kVoxelsPerAxis; ++x, out += 3) {
        // Voxels beyond the volume are never a corner of a cell, except on one-voxel axes, where the
        // "upper" corner is the voxel itself: clamping stores exactly that.
        const int vx = std::min(bi * brick + x, d.x - 1), vy = std::min(bj * brick + y, d.y - 1);
        const int vz = std::min(bk * brick + z, d.z - 1);
        shadingGradient(*volume_, invSpan_, vx, vy, vz, out);
      }
  state.store(slot + kFirstSlot, std::memory_order_release);
  return slot + kFirstSlot;
}

size_t GradientBricks::takeNewlyBuilt() const {
  const size_t now = nextSlot_.load();
  return now - reported_.exchange(now);
}

}  // namespace corridor
