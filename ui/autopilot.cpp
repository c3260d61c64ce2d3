#include "ui/autopilot.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace corridor::ui {

CenterlinePath::CenterlinePath(const std::vector<glm::dvec3>& points) {
  for (const glm::dvec3& p : points) {
    if (!points_.empty() && glm::length(p - points_.back()) < 1e-9) continue;
    arc_.push_back(points_.empty() ? 0.0 : arc_.back() + glm::length(p - points_.back()));
    points_.push_back(p);
  }
}

glm::dvec3 CenterlinePath::at(double s) const {
  if (points_.empty()) return glm::dvec3(0.0);
  if (points_.size() == 1 || s <= 0) return points_.front();
  if (s >= arc_.back()) return points_.back();
  size_t i = size_t(std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin()) - 1;
  double t = (s - arc_[i]) / (arc_[i + 1] - arc_[i]);
  return points_[i] + (points_[i + 1] - points_[i]) * t;
}

glm::dvec3 CenterlinePath::lookAheadMean(double s, int direction, double aheadMm) const {
  int samples = std::max(1, int(std::ceil(aheadMm)));
  glm::dvec3 sum(0.0);
  for (int k = 1; k <= samples; ++k) sum += at(s + direction * aheadMm * double(k) / samples);
  return sum / double(samples);
}

double CenterlinePath::nearestArcLength(const glm::dvec3& p) const {
  double best = 0, bestDist = INFINITY;
  for (size_t i = 0; i + 1 < points_.size(); ++i) {
    glm::dvec3 seg = points_[i + 1] - points_[i];
    double t = std::clamp(glm::dot(p - points_[i], seg) / glm::dot(seg, seg), 0.0, 1.0);
    double d = glm::length(points_[i] + seg * t - p);
    if (d < bestDist) {
      bestDist = d;
      best = arc_[i] + t * (arc_[i + 1] - arc_[i]);
    }
  }
  return best;
}

void Autopilot::setPlaying(bool playing) {
  // Play at the end of the path in the current direction starts over from the other end.
  if (playing && !playing_) {
    if (direction_ > 0 && s_ >= path_.length()) s_ = 0;
    if (direction_ < 0 && s_ <= 0) s_ = path_.length();
  }
  playing_ = playing && !path_.empty();
}

void Autopilot::setArcLength(double s) {
  s_ = std::clamp(s, 0.0, path_.length());
}

namespace {

glm::dvec3 perpendicularUp(const glm::dvec3& forward, const glm::dvec3& hint) {
  glm::dvec3 u = hint - glm::dot(hint, forward) * forward;
  if (glm::length(u) < 1e-6) {
    glm::dvec3 any = std::abs(forward.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    u = any - glm::dot(any, forward) * forward;
  }
  return glm::normalize(u);
}

}  // namespace

Pose Autopilot::poseAt(double s, int direction, const glm::dvec3& upHint) const {
  Pose p;
  p.position = path_.at(s);
  glm::dvec3 aim = path_.lookAheadMean(s, direction, settings.lookAheadMm) - p.position;
  if (glm::length(aim) < 1e-6) aim = p.position - path_.lookAheadMean(s, -direction, settings.lookAheadMm);
  p.forward = glm::length(aim) > 1e-9 ? glm::normalize(aim) : glm::dvec3(0, 0, 1);
  p.up = perpendicularUp(p.forward, upHint);
  return p;
}

Pose Autopilot::update(double dt, const Pose& current) {
  if (!playing_ || dt <= 0) return current;
  glm::dvec3 offset = current.position - path_.at(s_);
  s_ = std::clamp(s_ + direction_ * settings.speedMmPerS * dt, 0.0, path_.length());
  if ((direction_ > 0 && s_ >= path_.length()) || (direction_ < 0 && s_ <= 0)) playing_ = false;

  Pose next;
  // Exponential approach with time constants, so the motion is the same at any frame rate.
  double keep = std::exp(-dt / settings.returnTimeS);
  next.position = path_.at(s_) + offset * keep;
  glm::dvec3 aim = path_.lookAheadMean(s_, direction_, settings.lookAheadMm) - next.position;
  glm::dvec3 target = glm::length(aim) > 1e-6 ? glm::normalize(aim) : current.forward;
  double follow = 1.0 - std::exp(-dt / settings.turnTimeS);
  glm::dvec3 f = current.forward + (target - current.forward) * follow;
  // Facing (almost) exactly away from the target, that blend only shortens the view and never turns
  // it (a straight path reversed with B): turn about the up vector by the same share of the angle.
  if (glm::dot(current.forward, target) < -0.999) {
    const double a = M_PI * follow;
    f = current.forward * std::cos(a) + glm::cross(current.up, current.forward) * std::sin(a);
  }
  next.forward = glm::length(f) > 1e-9 ? glm::normalize(f) : target;
  // Carry the previous up across (minimal twist) instead of recomputing it from a fixed axis.
  next.up = perpendicularUp(next.forward, current.up);
  return next;
}

}  // namespace corridor::ui
