#include "io/scene/scan_start.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <vector>

namespace corridor {

namespace {

// The coarse grid: every step-th voxel along each axis, step chosen so the grid has about 2M samples.
struct CoarseGrid {
  glm::ivec3 step{1}, dims{0};
  std::vector<int16_t> hu;
  size_t index(int x, int y, int z) const {
    return size_t(x) + size_t(dims.x) * (size_t(y) + size_t(dims.y) * size_t(z));
  }
};

CoarseGrid coarsen(const Volume& v) {
  CoarseGrid g;
  int s = 1;
  while (double(v.voxelCount()) / (double(s) * s * s) > 2.0e6) ++s;
  g.step = glm::ivec3(s);
  g.dims = glm::max(glm::ivec3(1), (v.dims + s - 1) / s);
  g.hu.resize(size_t(g.dims.x) * size_t(g.dims.y) * size_t(g.dims.z));
  for (int z = 0; z < g.dims.z; ++z)
    for (int y = 0; y < g.dims.y; ++y)
      for (int x = 0; x < g.dims.x; ++x)
        g.hu[g.index(x, y, z)] =
            v.at(std::min(v.dims.x - 1, x * s), std::min(v.dims.y - 1, y * s), std::min(v.dims.z - 1, z * s));
  return g;
}

constexpr std::array<glm::ivec3, 6> kFaces = {glm::ivec3(1, 0, 0), glm::ivec3(-1, 0, 0),
                                              glm::ivec3(0, 1, 0), glm::ivec3(0, -1, 0),
                                              glm::ivec3(0, 0, 1), glm::ivec3(0, 0, -1)};

}  // namespace

ScanStart findScanStart(const Volume& volume, double airBelowHu) {
  ScanStart out;
  out.position = 0.5 * (volume.worldMin() + volume.worldMax());
  if (volume.voxelCount() == 0) return out;
  CoarseGrid g = coarsen(volume);
  const glm::ivec3 d = g.dims;
  auto inside = [&](const glm::ivec3& p) {
    return glm::all(glm::greaterThanEqual(p, glm::ivec3(0))) && glm::all(glm::lessThan(p, d));
  };
  auto coords = [&](size_t i) {
    return glm::ivec3(int(i % size_t(d.x)), int((i / size_t(d.x)) % size_t(d.y)),
                      int(i / (size_t(d.x) * size_t(d.y))));
  };

  // Label the gas regions; keep the largest that qualifies.
  std::vector<int32_t> label(g.hu.size(), -1);
  std::vector<uint32_t> stack, best;
  bool bestTouchesTop = false;
  int32_t next = 0;
  for (size_t i = 0; i < g.hu.size(); ++i) {
    if (label[i] >= 0 || g.hu[i] >= airBelowHu) continue;
    std::vector<uint32_t> region;
    bool touchesSides = false, touchesTop = false;
    double sum = 0;
    label[i] = next;
    stack.assign(1, uint32_t(i));
    while (!stack.empty()) {
      uint32_t c = stack.back();
      stack.pop_back();
      region.push_back(c);
      sum += g.hu[c];
      glm::ivec3 p = coords(c);
      if (p.x == 0 || p.y == 0 || p.x == d.x - 1 || p.y == d.y - 1) touchesSides = true;
      if (p.z == d.z - 1) touchesTop = true;
      for (const glm::ivec3& f : kFaces) {
        glm::ivec3 q = p + f;
        if (!inside(q)) continue;
        size_t j = g.index(q.x, q.y, q.z);
        if (label[j] >= 0 || g.hu[j] >= airBelowHu) continue;
        label[j] = next;
        stack.push_back(uint32_t(j));
      }
    }
    ++next;
    if (touchesSides || region.size() < 8 || sum / double(region.size()) >= -900.0) continue;
    if (region.size() > best.size()) {
      best = std::move(region);
      bestTouchesTop = touchesTop;
    }
  }
  if (best.empty()) return out;
  const int32_t bestLabel = label[best.front()];

  // Depth inside the region: breadth-first layers from its boundary (coarse voxels, 6-connected).
  std::vector<int32_t> depth(g.hu.size(), -1);
  std::vector<uint32_t> layer;
  for (uint32_t c : best) {
    glm::ivec3 p = coords(c);
    bool boundary = false;
    for (const glm::ivec3& f : kFaces) {
      glm::ivec3 q = p + f;
      boundary = boundary || !inside(q) || label[g.index(q.x, q.y, q.z)] != bestLabel;
    }
    if (boundary) {
      depth[c] = 0;
      layer.push_back(c);
    }
  }
  uint32_t deepest = best.front();
  for (int32_t level = 1; !layer.empty(); ++level) {
    std::vector<uint32_t> nextLayer;
    for (uint32_t c : layer) {
      glm::ivec3 p = coords(c);
      for (const glm::ivec3& f : kFaces) {
        glm::ivec3 q = p + f;
        if (!inside(q)) continue;
        size_t j = g.index(q.x, q.y, q.z);
        if (label[j] != bestLabel || depth[j] >= 0) continue;
        depth[j] = level;
        nextLayer.push_back(uint32_t(j));
        deepest = uint32_t(j);
      }
    }
    layer = std::move(nextLayer);
  }

  const glm::dvec3 coarseSpacing = volume.spacing * glm::dvec3(g.step);
  glm::ivec3 at = coords(deepest);
  out.found = true;
  out.touchesTop = bestTouchesTop;
  out.regionMl = double(best.size()) * coarseSpacing.x * coarseSpacing.y * coarseSpacing.z / 1000.0;
  out.depthMm = double(depth[deepest]) * std::min({coarseSpacing.x, coarseSpacing.y, coarseSpacing.z});
  out.position = volume.worldOf(glm::dvec3(at * g.step));

  // Look along the longest free line of sight of the 26 directions (in world mm).
  double longest = -1;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        glm::ivec3 dir(dx, dy, dz);
        if (dir == glm::ivec3(0)) continue;
        glm::ivec3 p = at;
        int steps = 0;
        while (inside(p + dir) && label[g.index(p.x + dir.x, p.y + dir.y, p.z + dir.z)] == bestLabel) {
          p += dir;
          ++steps;
        }
        double mm = steps * glm::length(glm::dvec3(dir) * coarseSpacing);
        if (mm > longest) {
          longest = mm;
          out.forward = glm::normalize(glm::dvec3(dir) * coarseSpacing);
        }
      }
  // Superior up, unless looking along z; then anterior (-y in LPS), as a bronchoscopist holds the scope.
  out.up = std::abs(out.forward.z) > 0.8 ? glm::dvec3(0, -1, 0) : glm::dvec3(0, 0, 1);
  return out;
}

}  // namespace corridor
