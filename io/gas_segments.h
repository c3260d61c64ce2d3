#pragma once
// Gas segments of a scan: every air-filled region inside the body of a useful size (a colon split by
// collapsed segments, a separate gas pocket), largest first, with its volume, length and a seed
// voxel deep inside it to start a centerline or a camera from. Plain C++ on the renderer's Volume.
#include <atomic>
#include <cstddef>
#include <functional>
#include <glm/vec3.hpp>
#include <optional>
#include <vector>

#include "io/lumen_centerline.h"
#include "renderer/volume.h"

namespace corridor {

struct GasSegmentOptions {
  double airBelowHu = -800;  // air = voxels below this, 6-connected (as the centerline's lumen)
  double minMl = 20;         // smaller regions are not listed
  double gasMeanBelowHu =
      -900;                  // a region whose mean is above this is not gas (lung parenchyma is about -850)
  bool centerlines = false;  // also a centerline per segment, end to end (findLumenCenterline)
  std::function<void(double fraction)> progress;  // 0..1, increasing, on the calling thread; may be empty
  const std::atomic<bool>* cancel = nullptr;      // polled; when it turns true, SearchCancelled is thrown
};

struct GasSegment {
  size_t voxels = 0;
  double volumeMl = 0;
  double meanHu = 0;
  // Length through the segment, mm: between its two mutually farthest points (along it), along a
  // path that keeps to its middle, on cells of about 2 mm (an unsmoothed, coarse centerline: a few
  // per cent longer than a smoothed one).
  double lengthMm = 0;
  // Extent along the region's principal axis (the eigenvector of its voxel positions' covariance
  // with the largest eigenvalue), voxel boxes included, mm: the straight span, shorter than lengthMm
  // for a winding segment.
  double extentMm = 0;
  glm::dvec3 principalAxis{0.0};  // unit vector, world frame
  glm::ivec3 seedVoxel{0};        // voxel indices of the region's deepest voxel (farthest from its wall)
  glm::dvec3 seedMm{0.0};         // the same voxel in world mm
  double seedWallMm = 0;          // its distance to the nearest voxel outside the region
  glm::ivec3 lo{0}, hi{0};        // inclusive voxel bounding box
  std::optional<Centerline> centerline;  // with options.centerlines
};

// Regions touching the volume's x or y faces are the air around the body and are left out (a scan's
// z ends may cut through a colon, so those faces do not count). Throws SearchCancelled when
// options.cancel turns true; std::invalid_argument for a negative or non-finite minMl.
std::vector<GasSegment> findGasSegments(const Volume& volume, const GasSegmentOptions& options = {});

}  // namespace corridor
