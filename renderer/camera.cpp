#include "renderer/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <stdexcept>

namespace corridor {

Camera Camera::lookAt(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up) {
  Camera c;
  c.position = eye;
  c.forward = target - eye;
  c.up = up;
  return c;
}

glm::dvec3 CameraPose::right() const {
  return glm::normalize(glm::cross(forward, up));
}

namespace {

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

CameraFrame::CameraFrame(const Camera& camera, int w, int h)
    : eye(camera.position), projection(camera.projection), width(w), height(h) {
  // Last line of defence for the kernels: a non-finite camera would give non-finite rays, which no
  // clamp turns into valid voxel indices. Refused here, never clamped.
  const bool lensFinite = camera.projection == Projection::Perspective
                              ? std::isfinite(camera.verticalFovDeg)
                              : std::isfinite(camera.viewWidthMm) && camera.viewWidthMm > 0;
  if (!finite(camera.position) || !finite(camera.forward) || !finite(camera.up) || !lensFinite)
    throw std::invalid_argument("camera: position, direction, up or field of view is not a finite number");
  forward = glm::length(camera.forward) > 0 ? glm::normalize(camera.forward) : glm::dvec3(0, 0, 1);
  glm::dvec3 r = glm::cross(forward, camera.up);
  if (glm::length(r) < 1e-12) {
    // Up parallel to forward: pick any perpendicular so the frame stays valid.
    glm::dvec3 alt = std::abs(forward.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    r = glm::cross(forward, alt);
  }
  right = glm::normalize(r);
  up = glm::cross(right, forward);  // image up; pixel rows grow along -up
  double aspect = double(w) / double(h > 0 ? h : 1);
  double fov = std::clamp(camera.verticalFovDeg, 1e-3, 179.9);
  tanHalfY = std::tan(fov * 0.5 * M_PI / 180.0);
  tanHalfX = tanHalfY * aspect;
  halfWidthMm = 0.5 * camera.viewWidthMm;
  halfHeightMm = halfWidthMm / aspect;
  ndcPerPixelX = 2.0 / (w > 0 ? w : 1);
  ndcPerPixelY = 2.0 / (h > 0 ? h : 1);
  if (!finite(forward) || !finite(right) || !finite(up) || !std::isfinite(tanHalfX) ||
      !std::isfinite(halfHeightMm))
    throw std::invalid_argument("camera: its view frame is not finite (direction or lens out of range)");
}

bool CameraFrame::project(const glm::dvec3& world, glm::dvec2& pixel) const {
  glm::dvec3 d = world - eye;
  double x = glm::dot(d, right), y = glm::dot(d, up), z = glm::dot(d, forward);
  double nx, ny;
  if (projection == Projection::Perspective) {
    if (z <= 1e-9) return false;
    nx = x / (z * tanHalfX);
    ny = y / (z * tanHalfY);
  } else {
    nx = x / halfWidthMm;
    ny = y / halfHeightMm;
  }
  pixel.x = (nx + 1.0) * 0.5 * width;
  pixel.y = (1.0 - ny) * 0.5 * height;
  return true;
}

double CameraFrame::pixelSizeMmAt(double depthMm) const {
  if (projection == Projection::Parallel) return 2.0 * halfWidthMm / width;
  return 2.0 * depthMm * tanHalfY / height;
}

}  // namespace corridor
