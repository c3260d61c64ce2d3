#pragma once
// Bringing a scanner grid (index axes with arbitrary world directions) into the renderer's frame,
// where world mm = origin + index * spacing with positive spacing and no rotation.
#include <cstdint>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "renderer/volume.h"

namespace corridor {

// `samples` are stored index axis 0 fastest; column a of `axes` is the world step (mm) of index
// axis a; `origin` is the world position of sample (0,0,0). Axes that are permuted or reversed
// world axes are handled exactly by reordering the samples (no interpolation). Throws
// std::runtime_error when an axis is oblique (more than 0.1% off a world axis): resampling would
// blur the data and change its extent, so such files are refused with that reason.
// The limits of io/volume_header.h for every format: spacing in [kMinSpacingMm, kMaxSpacingMm],
// origin within kMaxOriginMm, and at most kMaxRaySamples samples for a ray across the volume at half
// the smallest spacing. Throws std::runtime_error with the reason. Loaders call it before
// allocating; volumeFromGrid calls it again on the grid it builds.
void checkVolumeGeometry(const glm::ivec3& dims, const glm::dvec3& spacing, const glm::dvec3& origin);

Volume volumeFromGrid(std::vector<int16_t> samples, const glm::ivec3& dims, const glm::dmat3& axes,
                      const glm::dvec3& origin);

}  // namespace corridor
