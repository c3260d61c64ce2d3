#pragma once
// The built-in synthetic colon: a CT-like volume with its known centerline, in one of two layouts:
//  - classic (no spacing given): the paper's 250x150x200 voxels over a 175 x 105 x 200 mm box, a body
//    that nearly fills it;
//  - CT geometry (spacing given): a scanner's field of view, dims * spacing (512x512x430 at
//    0.65x0.65x1.0 mm is 333 x 333 x 430 mm), with an abdomen inside it: skin, subcutaneous fat,
//    the muscle wall, visceral fat, spine, psoas and back muscles, liver, the table, air around the
//    body touching the volume's x/y sides, and the colon winding through the abdomen.
// Both hold a second, separate gas segment (a gas-filled bowel loop, a capsule) unless turned off.
#include <cstdint>
#include <glm/vec3.hpp>
#include <optional>
#include <vector>

#include "renderer/volume.h"

namespace corridor {

struct ColonPhantomOptions {
  glm::ivec3 dims{250, 150, 200};
  // None: the classic layout, extent 175 x 105 x 200 mm, spacing = extent / dims.
  // Set: the CT-geometry layout, spacing in mm per voxel; the field of view must be at least
  // 250 x 200 x 250 mm (the abdomen does not fit in less).
  std::optional<glm::dvec3> spacingMm;
  uint64_t seed = 1;
  double noiseHu = 15.0;  // standard deviation of the CT-like noise
  bool gasPocket = true;  // the second gas segment; off: the classic layout is the one before it existed
};

struct Polyp {
  glm::dvec3 centre;  // world mm
  double diameterMm;
};

// A gas-filled capsule not connected to the colon: the points within radiusMm of the segment a-b.
struct GasPocket {
  glm::dvec3 a{0.0}, b{0.0};  // world mm, the ends of its axis
  double radiusMm = 0;
  double volumeMl() const;  // analytic capsule volume (the air below about -800 HU matches it)
  double lengthMm() const;  // end to end along the axis: |b - a| + 2 radius
};

struct ColonPhantom {
  Volume volume;
  std::vector<glm::dvec3> centerline;  // world mm, about 2 mm apart, rectum to caecum
  std::vector<double> lumenRadiusMm;   // nominal lumen radius at each centerline point (before folds)
  std::vector<Polyp> polyps;
  std::optional<GasPocket> gasPocket;  // the second gas segment, when options.gasPocket
  bool ctGeometry = false;
};

// Deterministic for a given seed, dims and spacing, whatever the thread count. Throws
// std::invalid_argument for dims outside 8..1024 per axis or over 2^28 voxels, and for a CT-geometry
// spacing that is not positive or gives a field of view too small for the abdomen.
ColonPhantom makeColonPhantom(const ColonPhantomOptions& options = {});

}  // namespace corridor
