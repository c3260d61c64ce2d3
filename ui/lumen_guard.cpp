#include "ui/lumen_guard.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace corridor::ui {

LumenGuard::LumenGuard(std::shared_ptr<const Volume> volume, std::shared_ptr<const CellGrid> cells,
                       double clearanceMm)
    : volume_(std::move(volume)), cells_(std::move(cells)), clearanceMm_(clearanceMm) {}

bool LumenGuard::cellIsSpace(const glm::dvec3& world) const {
  glm::dvec3 v = volume_->voxelOf(world);
  glm::ivec3 dims = cells_->cellDims();
  for (int a = 0; a < 3; ++a)
    if (!(v[a] >= 0.0) || v[a] > double(dims[a])) return false;
  int i = std::min(int(v.x), dims.x - 1), j = std::min(int(v.y), dims.y - 1),
      k = std::min(int(v.z), dims.z - 1);
  return cells_->isSpace(i, j, k);
}

bool LumenGuard::isFree(const glm::dvec3& world) const {
  return isFreeWithin(world, clearanceMm_);
}

bool LumenGuard::isFreeWithin(const glm::dvec3& world, double clearanceMm) const {
  if (!active()) return true;
  if (!cellIsSpace(world)) return false;
  if (clearanceMm <= 0) return true;
  for (int a = 0; a < 3; ++a)
    for (double sign : {-1.0, 1.0}) {
      glm::dvec3 p = world;
      p[a] += sign * clearanceMm;
      if (!cellIsSpace(p)) return false;
    }
  // The eight diagonals too: with a clearance of several voxels, a wall edge between two axes would
  // otherwise come much closer than the clearance.
  double d = clearanceMm / std::sqrt(3.0);
  for (double sx : {-d, d})
    for (double sy : {-d, d})
      for (double sz : {-d, d})
        if (!cellIsSpace(world + glm::dvec3(sx, sy, sz))) return false;
  return true;
}

bool LumenGuard::pathFree(const glm::dvec3& from, const glm::dvec3& to, double clearanceMm) const {
  // Sub-steps of half a voxel so a fast frame cannot tunnel through a thin fold.
  double spacing = std::min({volume_->spacing.x, volume_->spacing.y, volume_->spacing.z});
  int steps = std::max(1, int(std::ceil(glm::length(to - from) / (0.5 * spacing))));
  for (int s = 1; s <= steps; ++s)
    if (!isFreeWithin(from + (to - from) * (double(s) / steps), clearanceMm)) return false;
  return true;
}

glm::dvec3 LumenGuard::move(const glm::dvec3& from, const glm::dvec3& to) const {
  if (!active() || !cellIsSpace(from)) return to;
  // Already nearer the wall than the clearance: hold it to space cells only, so it can fly on
  // through a narrow passage (or back out of it) but never into the wall.
  double clearance = isFree(from) ? clearanceMm_ : 0.0;
  if (pathFree(from, to, clearance)) return to;
  glm::dvec3 p = from;
  // Slide: keep the components of the move that stay free, largest first so the main direction wins.
  glm::dvec3 d = to - from;
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int a, int b) { return std::abs(d[a]) > std::abs(d[b]); });
  for (int a : order) {
    glm::dvec3 q = p;
    q[a] = to[a];
    if (pathFree(p, q, clearance)) {
      p = q;
      continue;
    }
    // Up to the wall, not short of it: the farthest free share of this component (a long frame
    // would otherwise stop the camera wherever it was).
    double lo = 0, hi = 1;
    for (int i = 0; i < 16; ++i) {
      double mid = 0.5 * (lo + hi);
      (pathFree(p, p + (q - p) * mid, clearance) ? lo : hi) = mid;
    }
    p += (q - p) * lo;
  }
  return p;
}

}  // namespace corridor::ui
