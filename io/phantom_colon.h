#pragma once
// The built-in synthetic colon: a CT-like volume the size of the paper's (250x150x200 voxels) and
// its known centerline.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "renderer/volume.h"

namespace corridor {

struct ColonPhantomOptions {
  glm::ivec3 dims{250, 150, 200};  // the extent stays 175 x 105 x 200 mm; spacing = extent / dims
  uint64_t seed = 1;
  double noiseHu = 15.0;           // standard deviation of the CT-like noise
};

struct Polyp {
  glm::dvec3 centre;  // world mm
  double diameterMm;
};

struct ColonPhantom {
  Volume volume;
  std::vector<glm::dvec3> centerline;  // world mm, about 2 mm apart, rectum to caecum
  std::vector<double> lumenRadiusMm;   // nominal lumen radius at each centerline point (before folds)
  std::vector<Polyp> polyps;
};

// Deterministic for a given seed and dims, whatever the thread count. Throws std::invalid_argument
// for dims outside 8..1024 per axis or over 2^28 voxels.
ColonPhantom makeColonPhantom(const ColonPhantomOptions& options = {});

}  // namespace corridor
