#pragma once
// Private to the renderer (and its tests): the acceleration corridor of the paper
// (../shared/reference/), under the paper's names.
//  - The distance buffer: one entry per image-plane pixel of a tile, "not yet calculated" until a
//    projection footprint fills it.
//  - Cell projection: a ray that searched reaches its first non-space cell; that cell (or the block of
//    cells around it) is projected onto the image plane and the still-unknown entries under its
//    footprint are filled.
//  - The start rule: where a pixel's ray starts from its entry (the first ray's distance reused, or the
//    pixel's own entry into the projected cell, a guard earlier), or that it must search.
//  - Frame-to-frame reuse: a start hint from the previous preview frame, used only once verified.
// Units: distances along a ray are mm from the eye (perspective) or the image plane (parallel), as
// kernels::Ray::tEnter; cells and boxes are in voxel coordinates; pixels are image coordinates.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/vec3.hpp>
#include <optional>
#include <vector>

#include "renderer/camera.h"
#include "renderer/footprint.h"
#include "renderer/frame_stats.h"
#include "renderer/ray_kernels.h"
#include "renderer/render_settings.h"
#include "renderer/volume.h"

namespace corridor {

// One distance-buffer entry. A footprint records which cell a pixel's ray is expected to reach first;
// with CorridorStart::OwnEntry the pixel's own entry distance into that cell is found when it is
// rendered, from its already set-up ray, so filling a footprint costs one store per pixel.
struct DistanceEntry {
  enum Kind : int8_t {
    kUnknown,   // not yet calculated: the pixel's ray searches for its own first non-space cell
    kDone,      // rendered: no footprint changes it any more
    kOwnEntry,  // start at the ray's own entry into the projected cell (cx, cy, cz), minus the guard
    kReuse,     // start at startMm, the searching ray's distance to the cell minus the guard
  };
  Kind kind = kUnknown;
  int16_t cx = 0, cy = 0, cz = 0;  // kOwnEntry: the projected cell (CellGrid dims stay below 2^15)
  float startMm = 0;               // kReuse: mm along the ray
};

// The distance buffer of one image tile. The paper keeps one for the whole image; Corridor keeps one
// per tile, since tiles are what threads take, so preview is the same image for any thread count.
// A footprint fills only entries that are still unknown: the first footprint over a pixel decides its
// start, and a rendered pixel (kDone) is never changed.
class DistanceBuffer {
 public:
  // Every entry of `tile` becomes kUnknown.
  void reset(const PixelRect& tile);
  const PixelRect& tile() const { return tile_; }
  // (px, py) in image pixels, inside the tile.
  const DistanceEntry& at(int px, int py) const { return entries_[index(px, py)]; }
  // The pixel's entry as it was, leaving kDone behind: the pixel is rendered now. Inline, as the
  // other accessors: they run once per pixel.
  DistanceEntry take(int px, int py) {
    DistanceEntry& e = entries_[index(px, py)];
    const DistanceEntry was = e;
    e.kind = DistanceEntry::kDone;
    return was;
  }
  void markDone(int px, int py) { entries_[index(px, py)].kind = DistanceEntry::kDone; }
  // Stores `e` if the pixel's entry is still unknown; true if it did.
  bool fillIfUnknown(int px, int py, const DistanceEntry& e) {
    DistanceEntry& slot = entries_[index(px, py)];
    if (slot.kind != DistanceEntry::kUnknown) return false;
    slot = e;
    return true;
  }

 private:
  size_t index(int px, int py) const {
    return size_t(py - tile_.y0) * size_t(tile_.x1 - tile_.x0) + size_t(px - tile_.x0);
  }
  PixelRect tile_;
  std::vector<DistanceEntry> entries_;
};

// What the corridor reads in one frame: the camera, the clip box and the corridor settings, with the
// guard in mm for this volume and the projection machinery for the frame's projection.
struct CorridorFrame {
  CorridorFrame(const CameraFrame& frame, const Volume& volume, const glm::dvec3& boxLo,
                const glm::dvec3& boxHi, const CorridorSettings& settings);

  const CameraFrame& frame;
  glm::dvec3 volumeOrigin, spacing;  // world mm of voxel (0,0,0), mm per voxel
  glm::dvec3 boxLo, boxHi;           // voxel-space box the rays are clipped to
  CorridorSettings settings;
  float guardMm;            // settings.guardVoxels times the voxel size (cube root of the voxel volume)
  int blockRadius;          // cells the projected block extends on each side of the projected cell
  FootprintTemplate tmpl;   // parallel projection: the one footprint template of this view
  CellProjector projector;  // perspective
};

// Voxel-space box of the projected block around cell (cx, cy, cz) (the cell itself for blockCells = 1),
// limited to the clip box. Its bounds are whole or half voxels, exact in float.
inline void projectedBlockBox(const CorridorFrame& cf, int cx, int cy, int cz, float lo[3], float hi[3]) {
  const int cell[3] = {cx, cy, cz};
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(float(cell[a] - cf.blockRadius), float(cf.boxLo[a]));
    hi[a] = std::min(float(cell[a] + cf.blockRadius + 1), float(cf.boxHi[a]));
  }
}

// Cell projection: `ray` (of a pixel in the buffer's tile) searched and reached its first non-space
// cell `cell`. Projects the block around it and fills the still-unknown entries under the footprint,
// clipped to the tile. Perspective footprints are widened by 1e-6 px so rounding never drops a pixel
// whose ray enters the block, and shrunk by edgeRecheckPx. Counts cellsProjected and footprintPixels.
// A block with a corner at or behind the eye is not projected.
void projectCell(const CorridorFrame& cf, const kernels::Ray& ray, const glm::ivec3& cell,
                 DistanceBuffer& buffer, FrameStats& stats);

// The searching ray's walk (the paper: "cells along the ray are traversed while no non-space cell has
// been encountered"): from sample 0, the index of the first sample in a non-space cell, whose cell goes
// to `cell`, or ray.count if there is none. It visits the samples kernels::integrateExact visits before
// that one (the same cell checks and brick leaps, counted in c), so integrating the ray from the
// returned index's front sample (integrationStart) with a skipping kernel gives integrateExact's pixel,
// depth and samples from sample 0 (and one cell check more). Returns 0 when space segments do not vanish
// (Grid::spaceSegmentsVanish false), since the exact kernel then skips nothing.
int64_t searchFirstNonSpace(const kernels::Grid& g, const kernels::Ray& ray, kernels::Loc& cell,
                            kernels::Counters& c);

// Where a searched ray is integrated from: the pre-integrated segment that ends at the first non-space
// sample k starts at sample k - 1, so integration starts there (0 and ray.count stay).
inline int64_t integrationStart(const kernels::Ray& ray, int64_t firstNonSpace) {
  return firstNonSpace > 0 && firstNonSpace < ray.count ? firstNonSpace - 1 : firstNonSpace;
}

// The start rule's answer for one pixel: search (cast to its own first non-space cell, projecting it),
// or integrate from sample k0 in [0, ray.count].
struct StartDecision {
  bool search = true;
  int64_t k0 = 0;
};

// The start rule for a pixel whose distance-buffer entry was `entry`:
//  - kUnknown (or kDone): search;
//  - kReuse: the last sample at or before entry.startMm (the guard is already in startMm);
//  - kOwnEntry: the last sample at or before the ray's own entry into the projected block minus the
//    guard; a ray that misses the block (the outline is a hair wide) searches.
// A start before the volume entry clamps to sample 0.
// Inline: it runs once per pixel.
inline StartDecision corridorStart(const CorridorFrame& cf, const kernels::Ray& ray,
                                   const DistanceEntry& entry) {
  StartDecision d;
  if (entry.kind == DistanceEntry::kReuse) {
    d.search = false;
    d.k0 = int64_t(std::floor((double(entry.startMm) - ray.tEnter) / double(ray.step)));
  } else if (entry.kind == DistanceEntry::kOwnEntry) {
    float lo[3], hi[3], t = 0;
    projectedBlockBox(cf, entry.cx, entry.cy, entry.cz, lo, hi);
    if (!kernels::entryInto(ray, lo, hi, t)) return d;  // the outline was a hair wide for this ray
    d.search = false;
    d.k0 = int64_t(std::floor((t - cf.guardMm) * ray.invStep));
  } else {
    return d;
  }
  d.k0 = std::clamp<int64_t>(d.k0, 0, ray.count);  // a guard or reused start before the volume entry
  return d;
}

// Frame-to-frame reuse (CorridorSettings::reuseHints): the previous preview frame and its first
// non-space samples per pixel (mm from its eye, +inf where none), with the grid the checks look at.
struct HintCheck {
  const CameraFrame& frame;     // this frame
  const CameraFrame& previous;  // the frame the hints come from
  const float* previousEntry;   // previous.width * previous.height distances
  const kernels::Grid& grid;
  double guardMm;
  double invStep;  // 1 / step, per mm
};

// A hinted start is used only where the previous frame's rays saw space: seven points from 10 % to
// 100 % of the way from the eye to startMm along pixel (px, py)'s ray must lie inside the previous view
// and in front of the first non-space sample of the previous pixel they project into. That rejects
// hints for what has just come into view (at the image edges) or out from behind a fold.
bool previousFrameSawSpace(const HintCheck& hc, int px, int py, double startMm);

// Where a pixel with reuse hint `hintMm` starts (mm along its ray): a guard before the hint, provided
// the previous frame saw space there (previousFrameSawSpace) and the cells every half guard from 1 to 8
// guards before the start are space, so the ray starts at most a guard behind its own first non-space
// sample unless a wall thinner than half a guard lies between those checks. Where only the cell one
// guard before the start is non-space (the wall came closer), the start steps back a guard, at most 4
// times. Nothing: no verified start, the corridor decides. Counts its cell checks in c.
std::optional<double> verifiedHintStart(const HintCheck& hc, const kernels::Ray& ray, int px, int py,
                                        float hintMm, kernels::Counters& c);

}  // namespace corridor
