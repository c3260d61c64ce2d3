#include "io/lumen/gas_segments.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>
#include <queue>
#include <stdexcept>
#include <utility>

#include "io/lumen/air_regions.h"
#include "io/lumen/lumen_grid.h"

namespace corridor {
namespace {

// Unit eigenvector of the largest eigenvalue of a symmetric positive semi-definite 3x3 matrix
// (columns c), by power iteration from the axis with the largest diagonal entry.
glm::dvec3 principalDirection(const glm::dvec3 c[3]) {
  int start = 0;
  for (int a = 1; a < 3; ++a)
    if (c[a][a] > c[start][start]) start = a;
  glm::dvec3 v(0.0);
  v[start] = 1.0;
  for (int i = 0; i < 100; ++i) {
    const glm::dvec3 next = c[0] * v.x + c[1] * v.y + c[2] * v.z;
    const double n = glm::length(next);
    if (!(n > 0)) break;
    v = next / n;
  }
  return v;
}

// The segment's length in mm: on cells of about kLengthCellMm (a cell is inside when any of its
// voxels is, with the largest wall distance of its voxels), the two mutually farthest cells A and B
// (by path length), then the path from A to B that keeps away from the wall (step cost length /
// (d^2 + 0.25), as the centerline's), measured along its 26-neighbour steps, plus one cell (the path
// joins cell centres).
constexpr double kLengthCellMm = 2.0;

double centredLengthMm(const LocalGrid& g) {
  const glm::ivec3 f = glm::max(glm::ivec3(1), glm::ivec3(glm::floor(glm::dvec3(kLengthCellMm) / g.spacing)));
  const glm::dvec3 cell = glm::dvec3(f) * g.spacing;
  const glm::ivec3 dims = (g.dims + f - 1) / f + 2;  // one cell of margin all round
  auto index = [&](const glm::ivec3& c) {
    return size_t(c.x) + size_t(dims.x) * (size_t(c.y) + size_t(dims.y) * size_t(c.z));
  };
  std::vector<float> wall(size_t(dims.x) * size_t(dims.y) * size_t(dims.z), -1.f);  // < 0: outside
  size_t any = 0;
  for (int z = 0; z < g.dims.z; ++z)
    for (int y = 0; y < g.dims.y; ++y)
      for (int x = 0; x < g.dims.x; ++x) {
        const size_t i = g.index(x, y, z);
        if (!g.lumen[i]) continue;
        any = index(glm::ivec3(x, y, z) / f + 1);
        wall[any] = std::max(wall[any], g.wallMm[i]);
      }
  struct Step {
    ptrdiff_t offset;
    double mm;
  };
  std::vector<Step> steps;
  for (int z = -1; z <= 1; ++z)
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x)
        if (x || y || z)
          steps.push_back({ptrdiff_t(x) + ptrdiff_t(dims.x) * (ptrdiff_t(y) + ptrdiff_t(dims.y) * z),
                           glm::length(glm::dvec3(x, y, z) * cell)});
  std::vector<double> cost;
  std::vector<size_t> parent;
  auto weight = [&](size_t i, bool centred) {
    return centred ? 1.0 / (double(wall[i]) * wall[i] + 0.25) : 1.0;
  };
  // Dijkstra from `start`; returns the last node settled (the farthest).
  auto search = [&](size_t start, bool centred) {
    cost.assign(wall.size(), std::numeric_limits<double>::infinity());
    parent.assign(wall.size(), SIZE_MAX);
    using Item = std::pair<double, size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    cost[start] = 0;
    queue.push({0.0, start});
    size_t last = start;
    while (!queue.empty()) {
      auto [c, v] = queue.top();
      queue.pop();
      if (c > cost[v]) continue;
      last = v;
      for (const Step& s : steps) {
        const size_t u = size_t(ptrdiff_t(v) + s.offset);
        if (wall[u] < 0) continue;
        const double next = c + s.mm * 0.5 * (weight(v, centred) + weight(u, centred));
        if (next < cost[u]) cost[u] = next, parent[u] = v, queue.push({next, u});
      }
    }
    return last;
  };
  const size_t a = search(any, false);
  const size_t b = search(a, false);
  search(a, true);
  // Measured in chords over every kChordCells-th cell, so the staircase of 26-neighbour steps does not
  // count while bends (a colon's are 15 mm or more in radius) still do.
  constexpr int kChordCells = 4;
  std::vector<glm::dvec3> path;
  for (size_t v = b;; v = parent[v]) {
    const size_t sx = size_t(dims.x), sxy = sx * size_t(dims.y);
    path.push_back(glm::dvec3(double(v % sx), double(v / sx % size_t(dims.y)), double(v / sxy)) * cell);
    if (parent[v] == SIZE_MAX) break;
  }
  double length = 0;
  size_t at = 0;
  while (at + 1 < path.size()) {
    const size_t next = std::min(at + kChordCells, path.size() - 1);
    length += glm::length(path[next] - path[at]);
    at = next;
  }
  return length + (cell.x + cell.y + cell.z) / 3.0;
}

// Volume, moments, principal axis, extent, length and seed of region `id`.
GasSegment describeRegion(const Volume& vol, const AirRegions& regions, uint32_t id) {
  const AirRegion& r = regions.regions[id];
  const double voxelMl = vol.spacing.x * vol.spacing.y * vol.spacing.z / 1000.0;
  GasSegment s;
  s.voxels = r.voxels;
  s.volumeMl = double(r.voxels) * voxelMl;
  s.meanHu = r.meanHu;
  s.lo = r.lo;
  s.hi = r.hi;
  // Covariance of the voxel positions in mm, from the region's moments.
  const double n = double(r.voxels);
  const glm::dvec3 mean = r.sum / n, sp = vol.spacing;
  const double xx = r.sumXX / n - mean.x * mean.x, yy = r.sumYY / n - mean.y * mean.y;
  const double zz = r.sumZZ / n - mean.z * mean.z, xy = r.sumXY / n - mean.x * mean.y;
  const double xz = r.sumXZ / n - mean.x * mean.z, yz = r.sumYZ / n - mean.y * mean.z;
  const glm::dvec3 cov[3] = {glm::dvec3(xx * sp.x * sp.x, xy * sp.x * sp.y, xz * sp.x * sp.z),
                             glm::dvec3(xy * sp.x * sp.y, yy * sp.y * sp.y, yz * sp.y * sp.z),
                             glm::dvec3(xz * sp.x * sp.z, yz * sp.y * sp.z, zz * sp.z * sp.z)};
  s.principalAxis = principalDirection(cov);
  // Extent along it: each run's end voxels bound its projection; plus one voxel box's shadow.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  regions.forEachRun(id, [&](const AirRun& run) {
    for (int x : {run.x0, run.x1 - 1}) {
      const double t = glm::dot(vol.worldOf(glm::dvec3(x, run.y, run.z)), s.principalAxis);
      lo = std::min(lo, t), hi = std::max(hi, t);
    }
  });
  s.extentMm = hi - lo + glm::dot(glm::abs(s.principalAxis), sp);
  // The deepest voxel: the maximum of the region's distance transform.
  const LocalGrid g = localGrid(vol, regions, id);
  s.lengthMm = centredLengthMm(g);
  const size_t deepest = size_t(std::max_element(g.wallMm.begin(), g.wallMm.end()) - g.wallMm.begin());
  const size_t gx = size_t(g.dims.x), gy = size_t(g.dims.y);
  s.seedVoxel = g.lo + glm::ivec3(int(deepest % gx), int(deepest / gx % gy), int(deepest / (gx * gy)));
  s.seedMm = vol.worldOf(glm::dvec3(s.seedVoxel));
  s.seedWallMm = g.wallMm[deepest];
  return s;
}

int16_t airThreshold(const GasSegmentOptions& options) {
  return int16_t(std::clamp(options.airBelowHu, -32768.0, 32767.0));
}

}  // namespace

Centerline segmentCenterline(const Volume& vol, const GasSegment& segment, const GasSegmentOptions& options) {
  CenterlineOptions c;
  c.airBelowHu = options.airBelowHu;
  c.seedMm = segment.seedMm;
  c.endToEnd = true;
  c.cancel = options.cancel;
  return findLumenCenterline(vol, c);
}

std::vector<GasSegment> findGasSegments(const Volume& vol, const GasSegmentOptions& options) {
  if (!(options.minMl >= 0) || !std::isfinite(options.minMl))
    throw std::invalid_argument("minimum segment volume must be a finite number of ml >= 0");
  auto progress = [&](double f) {
    if (options.cancel && options.cancel->load(std::memory_order_relaxed)) throw SearchCancelled{};
    if (options.progress) options.progress(f);
  };
  progress(0.0);
  const AirRegions regions = labelAirRegions(vol, airThreshold(options), options.cancel);
  progress(0.4);
  const double voxelMl = vol.spacing.x * vol.spacing.y * vol.spacing.z / 1000.0;
  std::vector<uint32_t> chosen;
  for (size_t i = 0; i < regions.regions.size(); ++i) {
    const AirRegion& r = regions.regions[i];
    if (r.touchesSides || double(r.voxels) * voxelMl <= options.minMl || r.meanHu >= options.gasMeanBelowHu)
      continue;
    chosen.push_back(uint32_t(i));
  }
  std::stable_sort(chosen.begin(), chosen.end(), [&](uint32_t a, uint32_t b) {
    return regions.regions[a].voxels > regions.regions[b].voxels;
  });

  std::vector<GasSegment> out;
  for (size_t k = 0; k < chosen.size(); ++k) {
    out.push_back(describeRegion(vol, regions, chosen[k]));
    progress(0.4 + 0.2 * double(k + 1) / double(chosen.size()));
  }
  if (options.centerlines) {
    for (size_t k = 0; k < out.size(); ++k) {
      out[k].centerline = segmentCenterline(vol, out[k], options);
      progress(0.6 + 0.4 * double(k + 1) / double(out.size()));
    }
  }
  progress(1.0);
  return out;
}

SeededSegment gasSegmentAt(const Volume& vol, const glm::ivec3& voxel, const GasSegmentOptions& options) {
  SeededSegment out;
  if (glm::any(glm::lessThan(voxel, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(voxel, vol.dims)))
    return out;
  out.hu = vol.at(voxel.x, voxel.y, voxel.z);
  out.outcome = SeededSegment::Outcome::NotAir;
  if (!(out.hu < options.airBelowHu)) return out;
  const AirRegions regions = labelAirRegions(vol, airThreshold(options), options.cancel);
  const int64_t id = regions.regionAt(voxel);
  if (id < 0) return out;  // below the HU threshold but not below its int16 rounding
  if (regions.regions[size_t(id)].touchesSides) {
    out.outcome = SeededSegment::Outcome::OutsideBody;
    return out;
  }
  out.outcome = SeededSegment::Outcome::Segment;
  out.segment = describeRegion(vol, regions, uint32_t(id));
  if (options.centerlines) out.segment->centerline = segmentCenterline(vol, *out.segment, options);
  return out;
}

}  // namespace corridor
