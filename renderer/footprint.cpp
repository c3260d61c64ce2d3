#include "renderer/footprint.h"

#include <algorithm>
#include <glm/geometric.hpp>

namespace corridor {

ConvexOutline convexHull(const glm::dvec2* points, int n) {
  glm::dvec2 p[8];
  n = std::min(n, 8);
  std::copy(points, points + n, p);
  // Insertion sort: at most 8 points.
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0 && (p[j].x < p[j - 1].x || (p[j].x == p[j - 1].x && p[j].y < p[j - 1].y)); --j)
      std::swap(p[j], p[j - 1]);
  auto cross = [](const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  glm::dvec2 hull[16];
  int k = 0;
  for (int i = 0; i < n; ++i) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {  // upper chain
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  ConvexOutline out;
  out.count = std::max(1, std::min(k - 1, 8));  // last point repeats the first
  if (n == 1) out.count = 1;
  for (int i = 0; i < out.count; ++i) out.v[i] = hull[i];
  return out;
}

void cellCornersWorld(const glm::dvec3& origin, const glm::dvec3& spacing, const glm::ivec3& cell,
                      glm::dvec3 corners[8]) {
  for (int c = 0; c < 8; ++c) {
    glm::dvec3 v(cell.x + (c & 1), cell.y + ((c >> 1) & 1), cell.z + ((c >> 2) & 1));
    corners[c] = origin + v * spacing;
  }
}

void FootprintTemplate::build(const CameraFrame& frame, const glm::dvec3& spacing) {
  glm::dvec3 corners[8];
  cellCornersWorld(glm::dvec3(0), spacing, glm::ivec3(0), corners);
  glm::dvec2 projected[8];
  for (int c = 0; c < 8; ++c) {
    // Parallel projection is affine, so offsets from corner 0 are the same for every cell.
    glm::dvec2 a, b;
    frame.project(frame.eye + corners[c], a);
    frame.project(frame.eye, b);
    projected[c] = a - b;
  }
  outline = convexHull(projected, 8);
  valid = true;
}

CellProjector::CellProjector(const CameraFrame& frame, const glm::dvec3& gridOrigin,
                             const glm::dvec3& spacing) {
  auto cameraCoords = [&](const glm::dvec3& d) {
    return glm::dvec3(glm::dot(d, frame.right), glm::dot(d, frame.up), glm::dot(d, frame.forward));
  };
  origin_ = cameraCoords(gridOrigin - frame.eye);
  step_[0] = cameraCoords(glm::dvec3(spacing.x, 0, 0));
  step_[1] = cameraCoords(glm::dvec3(0, spacing.y, 0));
  step_[2] = cameraCoords(glm::dvec3(0, 0, spacing.z));
  // Same mapping as CameraFrame::project: px = (x / (z tanX) + 1) W / 2, py = (1 - y / (z tanY)) H / 2.
  sx_ = 0.5 * frame.width / frame.tanHalfX;
  sy_ = -0.5 * frame.height / frame.tanHalfY;
  cx_ = 0.5 * frame.width;
  cy_ = 0.5 * frame.height;
}

bool CellProjector::projectBlock(const glm::ivec3& lo, int edge, ConvexOutline& out) const {
  const glm::dvec3 base =
      origin_ + double(lo.x) * step_[0] + double(lo.y) * step_[1] + double(lo.z) * step_[2];
  const double e = double(edge);
  glm::dvec2 projected[8];
  for (int c = 0; c < 8; ++c) {
    glm::dvec3 p = base;
    if (c & 1) p += e * step_[0];
    if (c & 2) p += e * step_[1];
    if (c & 4) p += e * step_[2];
    if (p.z <= 1e-9) return false;
    double inv = 1.0 / p.z;
    projected[c] = glm::dvec2(cx_ + sx_ * p.x * inv, cy_ + sy_ * p.y * inv);
  }
  out = convexHull(projected, 8);
  return true;
}

}  // namespace corridor
