#include "ui/reading/picking.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace corridor::reading {

std::optional<glm::dvec3> pickFirstHit(const CameraFrame& frame, const Image& image,
                                       const glm::dvec2& pixel) {
  if (!(pixel.x >= 0 && pixel.y >= 0 && pixel.x < image.width && pixel.y < image.height)) return std::nullopt;
  if (image.depth.size() != image.pixelCount()) return std::nullopt;
  const int px = int(pixel.x), py = int(pixel.y);
  const float depth = image.depth[size_t(py) * size_t(image.width) + size_t(px)];
  if (!std::isfinite(depth)) return std::nullopt;
  glm::dvec3 origin, direction;
  frame.ray(px + 0.5, py + 0.5, origin, direction);
  return origin + direction * double(depth);
}

double huAt(const Volume& volume, const glm::dvec3& world) {
  const glm::dvec3 v = volume.voxelOf(world);
  int i0[3], i1[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const double c = std::clamp(std::isfinite(v[a]) ? v[a] : 0.0, 0.0, double(volume.dims[a] - 1));
    i0[a] = std::min(int(c), std::max(volume.dims[a] - 2, 0));
    i1[a] = std::min(i0[a] + 1, volume.dims[a] - 1);
    t[a] = c - i0[a];
  }
  double sum = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const int x = corner & 1 ? i1[0] : i0[0], y = corner & 2 ? i1[1] : i0[1], z = corner & 4 ? i1[2] : i0[2];
    const double w =
        (corner & 1 ? t[0] : 1 - t[0]) * (corner & 2 ? t[1] : 1 - t[1]) * (corner & 4 ? t[2] : 1 - t[2]);
    sum += w * volume.at(x, y, z);
  }
  return sum;
}

std::optional<glm::dvec3> pickEdge(const Volume& volume, const CameraFrame& frame, const Image& image,
                                   const glm::dvec2& pixel, double edgeHu, double searchMm) {
  const std::optional<glm::dvec3> hit = pickFirstHit(frame, image, pixel);
  if (!hit) return hit;
  glm::dvec3 origin, direction;
  frame.ray(int(pixel.x) + 0.5, int(pixel.y) + 0.5, origin, direction);
  const double depth = glm::dot(*hit - origin, direction);
  const double spacing = std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z});
  constexpr double kStepMm = 0.05;
  double t = std::max(0.0, depth - spacing), previous = huAt(volume, origin + direction * t);
  for (; t <= depth + searchMm; t += kStepMm) {
    const double next = huAt(volume, origin + direction * (t + kStepMm));
    if (previous < edgeHu && next >= edgeHu) {
      const double f = (edgeHu - previous) / (next - previous);
      return origin + direction * (t + f * kStepMm);
    }
    previous = next;
  }
  return hit;
}

double distanceMm(const glm::dvec3& a, const glm::dvec3& b) {
  return glm::length(b - a);
}

double largestDiameterMm(const std::vector<glm::dvec3>& points) {
  double best = 0;
  for (size_t i = 0; i < points.size(); ++i)
    for (size_t j = i + 1; j < points.size(); ++j) best = std::max(best, distanceMm(points[i], points[j]));
  return best;
}

void Measurement::add(const glm::dvec3& point) {
  if (!from || to) {
    from = point;
    to.reset();
  } else {
    to = point;
  }
}

}  // namespace corridor::reading
