#include "io/axis_aligned_grid.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <sstream>
#include <stdexcept>

#include "io/volume_header.h"

namespace corridor {

void checkVolumeGeometry(const glm::ivec3& dims, const glm::dvec3& spacing, const glm::dvec3& origin) {
  Volume vol;  // geometry only
  vol.dims = dims;
  vol.spacing = spacing;
  vol.origin = origin;
  std::ostringstream why;
  for (int a = 0; a < 3; ++a) {
    if (!(vol.spacing[a] >= kMinSpacingMm && vol.spacing[a] <= kMaxSpacingMm)) {
      why << "spacing " << vol.spacing[a] << " mm along axis " << a << " is out of range (" << kMinSpacingMm
          << " to " << kMaxSpacingMm << " mm)";
      throw std::runtime_error(why.str());
    }
    if (!(std::fabs(vol.origin[a]) <= kMaxOriginMm)) {
      why << "origin " << vol.origin[a] << " mm is not finite or absurd (at most " << kMaxOriginMm
          << " mm from 0)";
      throw std::runtime_error(why.str());
    }
  }
  const double smallest = std::min({vol.spacing.x, vol.spacing.y, vol.spacing.z});
  const double longestRayMm = glm::length(glm::dvec3(vol.dims - 1) * vol.spacing);
  const double samples = longestRayMm / (0.5 * smallest);
  if (samples > kMaxRaySamples) {
    why << "spacing " << vol.spacing.x << " x " << vol.spacing.y << " x " << vol.spacing.z << " mm over "
        << vol.dims.x << "x" << vol.dims.y << "x" << vol.dims.z << " voxels: a ray across it would take "
        << samples << " samples at half the smallest spacing (at most " << kMaxRaySamples
        << "); extreme anisotropy, resample the scan first";
    throw std::runtime_error(why.str());
  }
}

Volume volumeFromGrid(std::vector<int16_t> samples, const glm::ivec3& dims, const glm::dmat3& axes,
                      const glm::dvec3& origin) {
  int worldOf[3];  // world axis each index axis runs along
  bool reversed[3];
  bool taken[3] = {false, false, false};
  for (int a = 0; a < 3; ++a) {
    const glm::dvec3 c = axes[a];
    int w = 0;
    for (int k = 1; k < 3; ++k)
      if (std::fabs(c[k]) > std::fabs(c[w])) w = k;
    double len = std::sqrt(c.x * c.x + c.y * c.y + c.z * c.z);
    for (int k = 0; k < 3; ++k)
      if (k != w && std::fabs(c[k]) > 1e-3 * len) {
        std::ostringstream why;
        why << "oblique orientation (index axis " << a << " runs along (" << c.x / len << ", " << c.y / len
            << ", " << c.z / len
            << ")); only grids aligned with the world axes are supported, resample it first";
        throw std::runtime_error(why.str());
      }
    if (taken[w])
      throw std::runtime_error("degenerate orientation (two index axes along the same world axis)");
    taken[w] = true;
    worldOf[a] = w;
    reversed[a] = c[w] < 0;
  }
  Volume vol;
  glm::dvec3 first = origin;  // world position of the sample that becomes voxel (0,0,0)
  for (int a = 0; a < 3; ++a) {
    const int w = worldOf[a];
    vol.dims[w] = dims[a];
    vol.spacing[w] = std::fabs(axes[a][w]);
    if (reversed[a]) first += axes[a] * double(dims[a] - 1);
  }
  vol.origin = first;
  checkVolumeGeometry(vol.dims, vol.spacing, vol.origin);
  bool identity =
      worldOf[0] == 0 && worldOf[1] == 1 && worldOf[2] == 2 && !reversed[0] && !reversed[1] && !reversed[2];
  if (identity) {
    vol.hu = std::move(samples);
    return vol;
  }
  vol.hu.resize(samples.size());
  // Output stride of each input index axis, signed, and the output index of input (0,0,0).
  const size_t outStride[3] = {1, size_t(vol.dims.x), size_t(vol.dims.x) * size_t(vol.dims.y)};
  int64_t step[3];
  int64_t base = 0;
  for (int a = 0; a < 3; ++a) {
    step[a] = int64_t(outStride[worldOf[a]]) * (reversed[a] ? -1 : 1);
    if (reversed[a]) base += int64_t(outStride[worldOf[a]]) * (dims[a] - 1);
  }
  size_t in = 0;
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j) {
      int64_t out = base + step[2] * k + step[1] * j;
      for (int i = 0; i < dims.x; ++i, ++in, out += step[0]) vol.hu[size_t(out)] = samples[in];
    }
  return vol;
}

}  // namespace corridor
