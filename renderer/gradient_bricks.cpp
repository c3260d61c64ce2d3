#include "renderer/gradient_bricks.h"

#include <sys/mman.h>

#include <algorithm>
#include <glm/common.hpp>
#include <new>
#include <thread>

#include "renderer/cell_grid.h"
#include "renderer/gradient_volume.h"

namespace corridor {

namespace {

constexpr int kStored = GradientBricks::kVoxelsPerAxis;
// Voxels per axis a brick's stored voxels and their neighbours up to 2 away span.
constexpr int kSpan = kStored + 4;
using Neighbourhood = int[kSpan][kSpan][kSpan];  // [z][y][x]

// The integer tap sums of shadingGradient() along axis A at every stored voxel, separably: the 5 taps
// along A, then [1 2 1] along the next axis, then along the one after (integer sums: the order does not
// change them). at[axis][i]: neighbourhood index of stored voxel i on that axis.
template <int A>
void tapSums(const Neighbourhood& raw, const int at[3][kStored], int sums[kStored][kStored][kStored]) {
  constexpr int B = (A + 1) % 3, C = (A + 2) % 3;
  // Raw value with u along A, v along B, w along C.
  auto value = [&raw](int u, int v, int w) {
    int coord[3];
    coord[A] = u, coord[B] = v, coord[C] = w;
    return raw[coord[2]][coord[1]][coord[0]];
  };
  int along[kSpan][kSpan][kStored], across[kSpan][kStored][kStored];  // [w][v][U], [w][V][U]
  for (int w = 0; w < kSpan; ++w)
    for (int v = 0; v < kSpan; ++v)
      for (int U = 0; U < kStored; ++U) {
        int s = 0;
        for (int t = 0; t < 5; ++t) s += kShadingGradientAlong[t] * value(at[A][U] + t - 2, v, w);
        along[w][v][U] = s;
      }
  for (int w = 0; w < kSpan; ++w)
    for (int V = 0; V < kStored; ++V)
      for (int U = 0; U < kStored; ++U) {
        int s = 0;
        for (int i = 0; i < 3; ++i) s += kShadingGradientAcross[i] * along[w][at[B][V] + i - 1][U];
        across[w][V][U] = s;
      }
  for (int W = 0; W < kStored; ++W)
    for (int V = 0; V < kStored; ++V)
      for (int U = 0; U < kStored; ++U) {
        int s = 0;
        for (int i = 0; i < 3; ++i) s += kShadingGradientAcross[i] * across[at[C][W] + i - 1][V][U];
        int xyz[3];
        xyz[A] = U, xyz[B] = V, xyz[C] = W;
        sums[xyz[2]][xyz[1]][xyz[0]] = s;
      }
}

// The brick's 5^3 shadingGradient()s from its 9^3 neighbourhood: equal to the per-voxel function (the
// same integer sums, the same storeShadingGradient) at a fraction of its reads.
void buildBrickGradients(const Volume& vol, const float invSpan[3], int bi, int bj, int bk, int8_t* out) {
  const glm::ivec3 d = vol.dims;
  const int brick = 1 << CellGrid::kBrickShift;
  const int base[3] = {bi * brick - 2, bj * brick - 2, bk * brick - 2}, size[3] = {d.x, d.y, d.z};
  // Voxels beyond the volume repeat its border, as shadingGradient reads them.
  Neighbourhood raw;
  for (int z = 0; z < kSpan; ++z)
    for (int y = 0; y < kSpan; ++y)
      for (int x = 0; x < kSpan; ++x)
        raw[z][y][x] = vol.at(std::clamp(base[0] + x, 0, d.x - 1), std::clamp(base[1] + y, 0, d.y - 1),
                              std::clamp(base[2] + z, 0, d.z - 1));
  // Voxels beyond the volume are never a corner of a cell, except on one-voxel axes, where the "upper"
  // corner is the voxel itself: clamping stores exactly that.
  int at[3][kStored];
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < kStored; ++i) at[a][i] = std::min(base[a] + 2 + i, size[a] - 1) - base[a];
  int sums[3][kStored][kStored][kStored];
  tapSums<0>(raw, at, sums[0]);
  tapSums<1>(raw, at, sums[1]);
  tapSums<2>(raw, at, sums[2]);
  for (int z = 0; z < kStored; ++z)
    for (int y = 0; y < kStored; ++y)
      for (int x = 0; x < kStored; ++x, out += 3) {
        const int sum[3] = {sums[0][z][y][x], sums[1][z][y][x], sums[2][z][y][x]};
        storeShadingGradient(sum, invSpan, out);
      }
}

}  // namespace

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
  const int bi = int(index % size_t(brickDims_.x));
  const int bj = int(index / size_t(brickDims_.x) % size_t(brickDims_.y));
  const int bk = int(index / (size_t(brickDims_.x) * size_t(brickDims_.y)));
  buildBrickGradients(*volume_, invSpan_, bi, bj, bk, out);
  state.store(slot + kFirstSlot, std::memory_order_release);
  return slot + kFirstSlot;
}

size_t GradientBricks::takeNewlyBuilt() const {
  const size_t now = nextSlot_.load();
  return now - reported_.exchange(now);
}

}  // namespace corridor
