#pragma once
// Where to put the camera in a scan before its centerline is known, so the first image can appear
// seconds after reading: the centre (deepest point) of the largest gas region inside the body, looking
// along its longest free line of sight. Computed on a coarse grid (about 2 mm), in tens of ms on a
// 512x512x430 scan.
#include <glm/vec3.hpp>

#include "renderer/volume.h"

namespace corridor {

struct ScanStart {
  bool found = false;        // false: no gas region inside the body; position is the volume's centre
  glm::dvec3 position{0.0};  // world mm
  glm::dvec3 forward{0, 1, 0}, up{0, 0, 1};
  bool touchesTop = false;  // the region reaches the superior face (largest z): an airway leaving the chest
  double regionMl = 0;      // the region's volume
  double depthMm = 0;       // distance from position to the region's wall (coarse)
};

// Gas: voxels below airBelowHu, 6-connected; a region counts when it does not reach the x or y faces
// of the volume (the air around the body does) and its mean is below -900 HU.
ScanStart findScanStart(const Volume& volume, double airBelowHu = -800);

}  // namespace corridor
