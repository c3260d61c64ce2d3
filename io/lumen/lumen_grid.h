#pragma once
// One air region as a mask over its bounding box, with each voxel's exact Euclidean distance (mm,
// anisotropic spacing) to the nearest voxel outside the region: the centerline's cost field and the
// segment finder's "deepest point".
#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "io/lumen/air_regions.h"
#include "renderer/volume.h"

namespace corridor {

// The grid over a region's bounding box plus a one-voxel margin (never lumen); volume voxel
// (i,j,k) is local voxel (i,j,k) - lo.
struct LocalGrid {
  glm::ivec3 lo{0}, dims{0};
  glm::dvec3 spacing{1.0};
  std::vector<uint8_t> lumen;
  std::vector<float> wallMm;  // distance to the nearest non-lumen voxel centre, mm (0 outside)
  size_t size() const { return size_t(dims.x) * size_t(dims.y) * size_t(dims.z); }
  size_t index(int x, int y, int z) const {
    return size_t(x) + size_t(dims.x) * (size_t(y) + size_t(dims.y) * size_t(z));
  }
  size_t index(const glm::ivec3& p) const { return index(p.x, p.y, p.z); }
};

// Builds the region's grid and its distance transform (separable, in parallel).
LocalGrid localGrid(const Volume& volume, const AirRegions& regions, uint32_t region);

}  // namespace corridor
