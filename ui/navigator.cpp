#include "ui/navigator.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "ui/input_events.h"

namespace corridor::ui {

void Navigator::keyDown(int key) {
  if (key >= 0 && key < int(held_.size())) held_[size_t(key)] = true;
}

void Navigator::keyUp(int key) {
  if (key >= 0 && key < int(held_.size())) held_[size_t(key)] = false;
}

void Navigator::releaseAll() {
  held_.fill(false);
  dragging_ = false;
}

void Navigator::mouseDown(int button, double x, double y) {
  if (button != 0) return;
  dragging_ = true;
  lastX_ = x;
  lastY_ = y;
}

void Navigator::mouseUp(int button) {
  if (button == 0) dragging_ = false;
}

void Navigator::mouseMove(double x, double y) {
  if (dragging_) {
    pendingYawPx_ += x - lastX_;
    pendingPitchPx_ += y - lastY_;
  }
  lastX_ = x;
  lastY_ = y;
}

void Navigator::scroll(double notches) {
  settings.speedMmPerS = std::clamp(settings.speedMmPerS * std::pow(settings.scrollSpeedFactor, notches),
                                    settings.minSpeedMmPerS, settings.maxSpeedMmPerS);
}

bool Navigator::steering() const {
  static constexpr int flightKeys[] = {keys::W, keys::S, keys::A,  keys::D,    keys::R,    keys::F,
                                       keys::Q, keys::E, keys::Up, keys::Down, keys::Left, keys::Right};
  for (int k : flightKeys)
    if (held(k)) return true;
  return dragging_;
}

bool Navigator::update(double dt, FlyCamera& camera, const LumenGuard& guard) {
  bool changed = false;
  if (pendingYawPx_ != 0 || pendingPitchPx_ != 0) {
    // Dragging right turns the view right, dragging up looks up (window y grows downwards).
    camera.yaw(pendingYawPx_ * settings.lookRadPerPixel);
    camera.pitch(-pendingPitchPx_ * settings.lookRadPerPixel);
    pendingYawPx_ = pendingPitchPx_ = 0;
    changed = true;
  }
  double rollDir = (held(keys::E) ? 1.0 : 0.0) - (held(keys::Q) ? 1.0 : 0.0);
  if (rollDir != 0 && dt > 0) {
    camera.roll(rollDir * settings.rollRadPerS * dt);
    changed = true;
  }
  glm::dvec3 local{
      (held(keys::D) || held(keys::Right) ? 1.0 : 0.0) - (held(keys::A) || held(keys::Left) ? 1.0 : 0.0),
      (held(keys::R) ? 1.0 : 0.0) - (held(keys::F) ? 1.0 : 0.0),
      (held(keys::W) || held(keys::Up) ? 1.0 : 0.0) - (held(keys::S) || held(keys::Down) ? 1.0 : 0.0)};
  if (glm::length(local) > 0 && dt > 0) {
    double speed = settings.speedMmPerS;
    if (held(keys::LeftShift) || held(keys::RightShift)) speed *= settings.fastFactor;
    glm::dvec3 from = camera.pose().position;
    glm::dvec3 to = from + camera.toWorld(glm::normalize(local)) * (speed * dt);
    glm::dvec3 reached = guard.move(from, to);
    if (reached != from) {
      camera.setPosition(reached);
      changed = true;
    }
  }
  return changed;
}

}  // namespace corridor::ui
