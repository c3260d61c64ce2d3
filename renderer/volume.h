#pragma once
// A scalar CT volume in Hounsfield units, the renderer's only input data type.
#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

namespace corridor {

// Voxel (i,j,k) lies at world mm = origin + (i,j,k) * spacing (no rotation: io/ resamples or
// reorients into this frame). Samples are stored x fastest, then y, then z.
struct Volume {
  glm::ivec3 dims{0};
  glm::dvec3 spacing{1.0};  // mm per voxel step along x, y, z; all > 0
  glm::dvec3 origin{0.0};   // world mm of voxel (0,0,0)
  std::vector<int16_t> hu;  // dims.x * dims.y * dims.z samples

  size_t voxelCount() const { return size_t(dims.x) * size_t(dims.y) * size_t(dims.z); }
  size_t index(int x, int y, int z) const {
    return size_t(x) + size_t(dims.x) * (size_t(y) + size_t(dims.y) * size_t(z));
  }
  int16_t at(int x, int y, int z) const { return hu[index(x, y, z)]; }
  glm::dvec3 worldOf(const glm::dvec3& voxel) const { return origin + voxel * spacing; }
  glm::dvec3 voxelOf(const glm::dvec3& world) const { return (world - origin) / spacing; }
  glm::dvec3 worldMin() const { return origin; }
  glm::dvec3 worldMax() const { return origin + glm::dvec3(dims - 1) * spacing; }
  // Throws std::invalid_argument when dims, spacing or the sample count are inconsistent.
  void validate() const;
};

}  // namespace corridor
