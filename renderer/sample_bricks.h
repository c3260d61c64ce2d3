#pragma once
// The HU samples of a Volume re-laid in bricks for the kernels (private to the renderer). A brick
// holds the 8x8x8 cells of one block of the cell grid, that is the 9x9x9 voxels their corners touch:
// the upper face is the next brick's lower face, stored twice (the one-voxel apron), so the eight
// corners of any sample's cell lie in the brick of that cell at the fixed offsets 1 (x), 9 (y) and
// 81 (z). Voxels past the volume's last one are clamped to it, which on a one-voxel axis gives the
// "upper" corner the voxel itself, as the linear layout's zero neighbour offset does. Bricks are
// stored x fastest, then y, then z, each as 729 consecutive int16 (x fastest inside the brick).
//
// A ray that crosses a brick reads 1458 bytes that lie together, where the x-fastest array puts each
// z step 2 * nx * ny bytes (half a megabyte for a 512x512 slice) further on.
#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>

#include "renderer/volume.h"

namespace corridor {

class SampleBricks {
 public:
  static constexpr int kCellShift = 3;
  static constexpr int kCellsPerAxis = 1 << kCellShift;  // cells per brick edge
  static constexpr int kCellMask = kCellsPerAxis - 1;    // cell index within its brick
  static constexpr int kVoxelsPerAxis = kCellsPerAxis + 1;
  static constexpr size_t kBrickSamples = size_t(kVoxelsPerAxis) * kVoxelsPerAxis * kVoxelsPerAxis;
  // Sample offsets inside a brick of a voxel's +x, +y and +z neighbours.
  static constexpr size_t kStepX = 1, kStepY = kVoxelsPerAxis,
                          kStepZ = size_t(kVoxelsPerAxis) * kVoxelsPerAxis;

  SampleBricks();
  ~SampleBricks();
  SampleBricks(const SampleBricks&) = delete;
  SampleBricks& operator=(const SampleBricks&) = delete;

  // Re-lays `volume`'s samples (the volume may go away afterwards); threads <= 0: all hardware threads.
  void build(const Volume& volume, int threads);
  void reset();  // frees the bricks
  bool empty() const { return data_ == nullptr; }

  // Brick grid, in bricks: ceil(cells / 8) per axis, cells = max(dims - 1, 1) as CellGrid counts them.
  glm::ivec3 brickDims() const { return brickDims_; }
  size_t brickCount() const { return size_t(brickDims_.x) * size_t(brickDims_.y) * size_t(brickDims_.z); }
  size_t bytes() const { return brickCount() * kBrickSamples * sizeof(int16_t); }
  const int16_t* data() const { return data_; }
  // Index into data() of voxel (cx, cy, cz) + (ox, oy, oz) read as a corner of cell (cx, cy, cz):
  // the offsets ox, oy, oz are 0 or 1 and the voxel is the one the cell's brick stores there.
  size_t indexOf(int cx, int cy, int cz, int ox = 0, int oy = 0, int oz = 0) const {
    const size_t brick =
        size_t(cx >> kCellShift) +
        size_t(brickDims_.x) * (size_t(cy >> kCellShift) + size_t(brickDims_.y) * size_t(cz >> kCellShift));
    return brick * kBrickSamples + size_t((cx & kCellMask) + ox) * kStepX +
           size_t((cy & kCellMask) + oy) * kStepY + size_t((cz & kCellMask) + oz) * kStepZ;
  }
  double lastBuildMs() const { return lastMs_; }

 private:
  glm::ivec3 brickDims_{0};
  int16_t* data_ = nullptr;  // mmap'd (transparent huge pages asked for)
  size_t mappedBytes_ = 0;
  double lastMs_ = 0;
};

}  // namespace corridor
