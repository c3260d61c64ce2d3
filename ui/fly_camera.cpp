#include "ui/fly_camera.h"

#include <cmath>
#include <glm/geometric.hpp>

namespace corridor::ui {

namespace {

// Rodrigues rotation of v about unit axis.
glm::dvec3 rotate(const glm::dvec3& v, const glm::dvec3& axis, double radians) {
  double c = std::cos(radians), s = std::sin(radians);
  return v * c + glm::cross(axis, v) * s + axis * glm::dot(axis, v) * (1 - c);
}

}  // namespace

void FlyCamera::setPose(const glm::dvec3& position, const glm::dvec3& forward, const glm::dvec3& up) {
  pose_.position = position;
  pose_.forward = glm::length(forward) > 0 ? forward : glm::dvec3(0, 0, 1);
  pose_.up = up;
  reorthonormalise();
}

void FlyCamera::reorthonormalise() {
  glm::dvec3 f = glm::normalize(pose_.forward);
  glm::dvec3 u = pose_.up - glm::dot(pose_.up, f) * f;
  if (glm::length(u) < 1e-9) {
    glm::dvec3 any = std::abs(f.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    u = any - glm::dot(any, f) * f;
  }
  pose_.forward = f;
  pose_.up = glm::normalize(u);
}

// The renderer's image has right = forward x up; positive yaw turns toward that right.
void FlyCamera::yaw(double radians) {
  pose_.forward = rotate(pose_.forward, pose_.up, -radians);
  reorthonormalise();
}

void FlyCamera::pitch(double radians) {
  glm::dvec3 r = pose_.right();
  pose_.forward = rotate(pose_.forward, r, radians);
  pose_.up = rotate(pose_.up, r, radians);
  reorthonormalise();
}

void FlyCamera::roll(double radians) {
  pose_.up = rotate(pose_.up, pose_.forward, radians);
  reorthonormalise();
}

glm::dvec3 FlyCamera::toWorld(const glm::dvec3& local) const {
  return pose_.right() * local.x + pose_.up * local.y + pose_.forward * local.z;
}

}  // namespace corridor::ui
