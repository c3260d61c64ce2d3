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

int64_t searchFirstNonSpace(const kernels::Grid& g, const Ray& ray, kernels::Loc& cell,
                            kernels::Counters& c) {
  if (!g.spaceSegmentsVanish) return 0;  // the exact kernel skips nothing then: neither does the search
  for (int64_t k = 0; k < ray.count;) {
    const float s = float(k) * ray.step;
    const float x = ray.ox + s * ray.dx, y = ray.oy + s * ray.dy, z = ray.oz + s * ray.dz;
    const kernels::Loc l = kernels::locate(g, x, y, z);
    if (g.codes[kernels::cellOf(g, l)] != 0) {
      cell = l;
      return k;  // its check is the integrating kernel's first
    }
    ++c.cellChecks;
    const uint8_t far = kernels::brickDistanceAt(g, l);
    // Leap to the exit of the brick grown by far-1 bricks, as integrateExact does.
    const float jump = far ? kernels::leapExit(ray, l, x, y, z, far - 1) * ray.invStep : 0.f;
    if (jump >= 1.f) {
      k += std::min<int64_t>(int64_t(jump), ray.count) + 1;
      ++c.leaps;
    } else {
      ++k;
    }
  }
  return ray.count;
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
