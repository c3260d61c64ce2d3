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

#include "io/lumen/lumen_centerline.h"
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

  // The same region of the same scan (regions do not overlap, so voxel count and box identify it).
  bool sameRegionAs(const GasSegment& o) const { return voxels == o.voxels && lo == o.lo && hi == o.hi; }
};

// What a click on one voxel seeds (the viewer's "seed a segment" on a slice).
struct SeededSegment {
  enum class Outcome {
    Segment,        // `segment` holds the gas region of the voxel
    OutsideVolume,  // the voxel index is outside the volume
    NotAir,         // the voxel is tissue (or fluid): at or above options.airBelowHu
    OutsideBody,    // the voxel is in the air around the body (its region reaches an x or y face)
  };
  Outcome outcome = Outcome::OutsideVolume;
  double hu = 0;  // at the voxel, when it is inside the volume
  std::optional<GasSegment> segment;
};

// Regions touching the volume's x or y faces are the air around the body and are left out (a scan's
// z ends may cut through a colon, so those faces do not count). Throws SearchCancelled when
// options.cancel turns true; std::invalid_argument for a negative or non-finite minMl.
std::vector<GasSegment> findGasSegments(const Volume& volume, const GasSegmentOptions& options = {});

// The gas region (6-connected voxels below options.airBelowHu) holding `voxel`, described as
// findGasSegments describes its segments but whatever its size or mean HU (the reader chose it),
// with its centerline when options.centerlines is set. minMl and gasMeanBelowHu are not used.
// Throws SearchCancelled when options.cancel turns true; std::runtime_error when the centerline fails.
SeededSegment gasSegmentAt(const Volume& volume, const glm::ivec3& voxel,
                           const GasSegmentOptions& options = {});

// The segment's centerline end to end (findLumenCenterline from its seed, options.airBelowHu and
// options.cancel), as findGasSegments computes it with options.centerlines.
Centerline segmentCenterline(const Volume& volume, const GasSegment& segment,
                             const GasSegmentOptions& options = {});

}  // namespace corridor
