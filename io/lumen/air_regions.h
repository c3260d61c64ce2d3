#pragma once
// Every 6-connected region of voxels below a HU threshold (air, gas), labelled at once from runs:
// each image row is cut into runs of air voxels, runs that touch in the rows above (y-1) and below
// (z-1) are joined by union-find. Work and memory grow with the number of runs, not of voxels, so a
// 512x512x430 scan with 60 M voxels of air around the body labels in a fraction of a second.
// Plain C++ on the renderer's Volume.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <glm/vec3.hpp>
#include <vector>

#include "renderer/volume.h"

namespace corridor {

// Thrown by the labelling, the centerline search and the gas-segment search when their cancel flag is set.
struct SearchCancelled : std::exception {
  const char* what() const noexcept override { return "search cancelled"; }
};

struct AirRun {
  int32_t x0 = 0, x1 = 0;  // voxels x0 .. x1 - 1 of row (y, z)
  int32_t y = 0, z = 0;
  uint32_t region = 0;  // index into AirRegions::regions
};

struct AirRegion {
  size_t voxels = 0;
  double meanHu = 0;
  glm::ivec3 lo{0}, hi{0};    // inclusive voxel bounding box
  bool touchesSides = false;  // reaches an x or y face of the volume (the air around a body does)
  // Moments of the voxel indices (sums of i, and of i_a * i_b), for the principal axes.
  glm::dvec3 sum{0.0};
  double sumXX = 0, sumYY = 0, sumZZ = 0, sumXY = 0, sumXZ = 0, sumYZ = 0;
};

struct AirRegions {
  glm::ivec3 dims{0};
  std::vector<AirRun> runs;  // sorted by z, then y, then x
  std::vector<size_t>
      rowStart;  // runs of row (y, z) are runs[rowStart[r] .. rowStart[r + 1]), r = y + dims.y z
  std::vector<AirRegion> regions;
  // Run indices grouped by region: region r's runs are runsByRegion[regionRunStart[r] ..
  // regionRunStart[r + 1]), in storage order.
  std::vector<uint32_t> runsByRegion;
  std::vector<size_t> regionRunStart;

  template <typename F>
  void forEachRun(uint32_t region, F&& f) const {
    for (size_t i = regionRunStart[region]; i < regionRunStart[region + 1]; ++i) f(runs[runsByRegion[i]]);
  }

  // The region holding voxel p, or -1 when p is not below the threshold.
  int64_t regionAt(const glm::ivec3& p) const;
  // Linear volume indices (Volume::index) of the region's voxels, in storage order.
  std::vector<uint32_t> voxelsOf(uint32_t region) const;
};

// Labels every region of voxels below `belowHu`. `cancel` (may be null) is polled; when it turns
// true, SearchCancelled is thrown. Deterministic whatever the thread count.
AirRegions labelAirRegions(const Volume& volume, int16_t belowHu, const std::atomic<bool>* cancel = nullptr);

}  // namespace corridor
