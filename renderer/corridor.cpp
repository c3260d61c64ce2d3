#include "renderer/corridor.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace corridor {

using kernels::Ray;

void DistanceBuffer::reset(const PixelRect& tile) {
  tile_ = tile;
  entries_.assign(size_t(tile.x1 - tile.x0) * size_t(tile.y1 - tile.y0), DistanceEntry{});
}

DistanceEntry DistanceBuffer::take(int px, int py) {
  DistanceEntry& e = entries_[index(px, py)];
  const DistanceEntry was = e;
  e.kind = DistanceEntry::kDone;
  return was;
}

bool DistanceBuffer::fillIfUnknown(int px, int py, const DistanceEntry& e) {
  DistanceEntry& slot = entries_[index(px, py)];
  if (slot.kind != DistanceEntry::kUnknown) return false;
  slot = e;
  return true;
}

CorridorFrame::CorridorFrame(const CameraFrame& cameraFrame, const Volume& volume, const glm::dvec3& lo,
                             const glm::dvec3& hi, const CorridorSettings& corridorSettings)
    : frame(cameraFrame),
      volumeOrigin(volume.origin),
      spacing(volume.spacing),
      boxLo(lo),
      boxHi(hi),
      settings(corridorSettings),
      guardMm(float(corridorSettings.guardVoxels *
                    std::cbrt(volume.spacing.x * volume.spacing.y * volume.spacing.z))),
      blockRadius(std::clamp(corridorSettings.blockCells, 1, 7) / 2),
      projector(cameraFrame, volume.origin, volume.spacing) {
  if (frame.projection == Projection::Parallel) tmpl.build(frame, spacing * double(2 * blockRadius + 1));
}

void projectedBlockBox(const CorridorFrame& cf, int cx, int cy, int cz, float lo[3], float hi[3]) {
  const int cell[3] = {cx, cy, cz};
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(float(cell[a] - cf.blockRadius), float(cf.boxLo[a]));
    hi[a] = std::min(float(cell[a] + cf.blockRadius + 1), float(cf.boxHi[a]));
  }
}

void projectCell(const CorridorFrame& cf, const Ray& ray, const glm::ivec3& cell, DistanceBuffer& buffer,
                 FrameStats& stats) {
  const glm::ivec3 blockLo = cell - cf.blockRadius;  // may reach outside the grid: the slab test clips
  ConvexOutline outline;
  if (cf.frame.projection == Projection::Parallel) {
    // The paper's template: project one vertex, place the template there.
    glm::dvec2 p0;
    cf.frame.project(cf.volumeOrigin + glm::dvec3(blockLo) * cf.spacing, p0);
    outline = cf.tmpl.placedAt(p0);
  } else {
    if (!cf.projector.projectBlock(blockLo, 2 * cf.blockRadius + 1, outline)) return;
  }
  ++stats.cellsProjected;
  DistanceEntry fill;
  if (cf.settings.start == CorridorStart::ReuseDistance) {
    // The first ray's own entry distance into the cell, reused unchanged by the whole footprint.
    float lo[3], hi[3];
    projectedBlockBox(cf, cell.x, cell.y, cell.z, lo, hi);
    float t = 0;
    if (!kernels::entryInto(ray, lo, hi, t)) t = 0;
    fill.kind = DistanceEntry::kReuse;
    fill.startMm = float(ray.tEnter + double(std::max(t, 0.f)) - double(cf.guardMm));
  } else {
    fill.kind = DistanceEntry::kOwnEntry;
    fill.cx = int16_t(cell.x), fill.cy = int16_t(cell.y), fill.cz = int16_t(cell.z);
  }
  // Parallel: exact pixel-centre coverage. Perspective: a hair wider, so rounding never drops a pixel
  // whose ray enters the cell. Edge re-check shrinks the outline so edge pixels cast their own ray.
  const double grow =
      (cf.frame.projection == Projection::Perspective ? 1e-6 : 0.0) - double(cf.settings.edgeRecheckPx);
  rasterizeOutline(outline, buffer.tile(), grow, [&](int qx, int qy) {
    if (buffer.fillIfUnknown(qx, qy, fill)) ++stats.footprintPixels;
  });
}

StartDecision corridorStart(const CorridorFrame& cf, const Ray& ray, const DistanceEntry& entry) {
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

bool previousFrameSawSpace(const HintCheck& hc, int px, int py, double startMm) {
  glm::dvec3 o, d;
  hc.frame.ray(px + 0.5, py + 0.5, o, d);
  const CameraFrame& prev = hc.previous;
  for (double f : {1.0, 0.85, 0.7, 0.55, 0.4, 0.25, 0.1}) {
    const glm::dvec3 x = o + (f * startMm) * d;
    glm::dvec2 q;
    if (!prev.project(x, q) || !(q.x >= 0 && q.x < prev.width && q.y >= 0 && q.y < prev.height)) return false;
    const float seen = hc.previousEntry[size_t(q.y) * size_t(prev.width) + size_t(q.x)];
    const glm::dvec3 fromEye = x - prev.eye;
    if (!(std::sqrt(glm::dot(fromEye, fromEye)) < double(seen))) return false;
  }
  return true;
}

std::optional<double> verifiedHintStart(const HintCheck& hc, const Ray& ray, int px, int py, float hintMm,
                                        kernels::Counters& c) {
  const double guard = hc.guardMm;
  double startMm = double(hintMm) - guard;
  if (!previousFrameSawSpace(hc, px, py, startMm)) return std::nullopt;
  const kernels::Grid& g = hc.grid;
  for (int back = 0; back < 4; ++back, startMm -= guard) {
    if (startMm - ray.tEnter <= 0) return startMm;  // starts at the volume entry: nothing is skipped
    int blocked = 0;  // the first check (in half guards before the start) that found a non-space cell
    for (int j = 2; j <= 16 && !blocked; ++j) {
      const double at = startMm - 0.5 * j * guard - ray.tEnter;
      const int64_t k =
          std::clamp<int64_t>(int64_t(std::floor(std::max(at, 0.0) * hc.invStep)), 0, ray.count - 1);
      const float s = float(k) * ray.step;
      const kernels::Loc l =
          kernels::locate(g, ray.ox + s * ray.dx, ray.oy + s * ray.dy, ray.oz + s * ray.dz);
      ++c.cellChecks;
      if (g.codes[kernels::cellOf(g, l)] != 0) blocked = j;
      if (at <= 0) break;  // reached the volume entry
    }
    if (!blocked) return startMm;
    if (blocked > 2) return std::nullopt;  // something lies further in front: not the wall the hint saw
  }
  return std::nullopt;
}

}  // namespace corridor
