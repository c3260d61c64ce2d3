#include "io/scene/centerline_follower.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <stdexcept>

namespace corridor {

CenterlinePath::CenterlinePath(const std::vector<glm::dvec3>& points, const std::vector<PathGap>& gaps) {
  for (const glm::dvec3& p : points) {
    if (!points_.empty() && glm::length(p - points_.back()) < 1e-9) continue;
    arc_.push_back(points_.empty() ? 0.0 : arc_.back() + glm::length(p - points_.back()));
    points_.push_back(p);
  }
  for (const PathGap& g : gaps)
    if (g.fromMm >= 0 && g.toMm <= length() + 1e-9 && g.toMm > g.fromMm)
      gaps_.push_back({g.fromMm, std::min(g.toMm, length())});
  std::sort(gaps_.begin(), gaps_.end(),
            [](const PathGap& a, const PathGap& b) { return a.fromMm < b.fromMm; });
}

double CenterlinePath::flownLength() const {
  double l = length();
  for (const PathGap& g : gaps_) l -= g.lengthMm();
  return std::max(0.0, l);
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
  // The window stops at the near edge of the first gap ahead: the view looks along the segment it is
  // in, not into the tissue the jump crosses.
  double limit = direction > 0 ? length() : 0.0;
  for (const PathGap& g : gaps_) {
    if (direction > 0 && g.fromMm >= s) limit = std::min(limit, g.fromMm);
    if (direction < 0 && g.toMm <= s) limit = std::max(limit, g.toMm);
  }
  glm::dvec3 sum(0.0);
  for (int k = 1; k <= samples; ++k) {
    const double t = s + direction * aheadMm * double(k) / samples;
    sum += at(direction > 0 ? std::min(t, limit) : std::max(t, limit));
  }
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

void CenterlineFollower::setPlaying(bool playing) {
  // Play at the end of the path in the current direction starts over from the other end.
  if (playing && !playing_) {
    if (direction_ > 0 && s_ >= path_.length()) s_ = 0;
    if (direction_ < 0 && s_ <= 0) s_ = path_.length();
  }
  playing_ = playing && !path_.empty();
}

void CenterlineFollower::setArcLength(double s) {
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

CameraPose CenterlineFollower::poseAt(double s, int direction, const glm::dvec3& upHint) const {
  CameraPose p;
  p.position = path_.at(s);
  glm::dvec3 aim = path_.lookAheadMean(s, direction, settings.lookAheadMm) - p.position;
  if (glm::length(aim) < 1e-6) aim = p.position - path_.lookAheadMean(s, -direction, settings.lookAheadMm);
  p.forward = glm::length(aim) > 1e-9 ? glm::normalize(aim) : glm::dvec3(0, 0, 1);
  p.up = perpendicularUp(p.forward, upHint);
  return p;
}

CameraPose CenterlineFollower::update(double dt, const CameraPose& current) {
  jumps_.clear();
  if (!playing_ || dt <= 0) return current;
  glm::dvec3 offset = current.position - path_.at(s_);
  // The travel of this step; a gap met on the way (or one the follower was put inside) is jumped,
  // the rest of the travel goes on beyond it.
  double travel = settings.speedMmPerS * dt, s = s_;
  for (const PathGap& g : path_.gaps()) {
    if (direction_ > 0 && s > g.fromMm && s < g.toMm) s = g.toMm, jumps_.push_back(g);
    if (direction_ < 0 && s > g.fromMm && s < g.toMm) s = g.fromMm, jumps_.push_back(g);
  }
  for (bool crossed = true; crossed;) {
    crossed = false;
    for (const PathGap& g : path_.gaps()) {
      if (direction_ > 0 && s <= g.fromMm && s + travel > g.fromMm) {
        travel -= g.fromMm - s, s = g.toMm, crossed = true;
        jumps_.push_back(g);
      } else if (direction_ < 0 && s >= g.toMm && s - travel < g.toMm) {
        travel -= s - g.toMm, s = g.fromMm, crossed = true;
        jumps_.push_back(g);
      }
    }
  }
  s_ = std::clamp(s + direction_ * travel, 0.0, path_.length());
  if ((direction_ > 0 && s_ >= path_.length()) || (direction_ < 0 && s_ <= 0)) playing_ = false;
  if (!jumps_.empty()) return poseAt(s_, direction_, current.up);  // a cut, as an endoscope cannot fly it

  CameraPose next;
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

glm::dvec3 defaultUpForPath(const CenterlinePath& path) {
  const glm::dvec3 along = path.at(std::min(10.0, path.length())) - path.at(0);
  const bool vertical = glm::length(along) > 0 && std::abs(glm::normalize(along).z) > 0.8;
  return vertical ? glm::dvec3(0, -1, 0) : glm::dvec3(0, 0, 1);
}

namespace {

CenterlineFollower followerOn(const std::vector<glm::dvec3>& path) {
  CenterlineFollower follower{CenterlinePath(path)};
  if (follower.path().empty())
    throw std::runtime_error("path: it needs two distinct waypoints (zero length)");
  return follower;
}

}  // namespace

CameraPose startPoseOnPath(const std::vector<glm::dvec3>& path, std::optional<glm::dvec3> up) {
  const CenterlineFollower follower = followerOn(path);
  return follower.poseAt(0.0, +1, up.value_or(defaultUpForPath(follower.path())));
}

std::vector<CameraPose> settledPosesAt(const CenterlinePath& path, const std::vector<double>& arcsMm,
                                       std::optional<glm::dvec3> up) {
  const CenterlineFollower follower{path};
  if (follower.path().empty())
    throw std::runtime_error("path: it needs two distinct waypoints (zero length)");
  glm::dvec3 hint = up.value_or(defaultUpForPath(follower.path()));
  std::vector<CameraPose> out;
  for (double s : arcsMm) {
    out.push_back(follower.poseAt(s, +1, hint));
    hint = out.back().up;
  }
  return out;
}

std::vector<FlightPose> flightPoses(const std::vector<glm::dvec3>& path, int frames, double speedMmPerS,
                                    std::optional<glm::dvec3> up, double updateHz) {
  return flightPoses(CenterlinePath(path), frames, speedMmPerS, up, updateHz);
}

std::vector<FlightPose> flightPoses(const CenterlinePath& path, int frames, double speedMmPerS,
                                    std::optional<glm::dvec3> up, double updateHz) {
  CenterlineFollower follower{path};
  if (follower.path().empty())
    throw std::runtime_error("path: it needs two distinct waypoints (zero length)");
  if (!(speedMmPerS > 0) || !(updateHz > 0))
    throw std::runtime_error("flight: speed and rate must be positive");
  follower.settings.speedMmPerS = speedMmPerS;
  const double dt = frames > 1 ? follower.path().flownLength() / speedMmPerS / double(frames - 1) : 0.0;
  const int substeps = std::max(1, int(std::ceil(dt / (1.0 / updateHz))));
  std::vector<FlightPose> out;
  CameraPose pose = follower.poseAt(0.0, +1, up.value_or(defaultUpForPath(follower.path())));
  follower.setArcLength(0.0);
  follower.setPlaying(true);
  for (int f = 0; f < frames; ++f) {
    double jumped = 0;
    if (f > 0)  // the viewer's follower advances once per displayed frame: integrate at that rate
      for (int k = 0; k < substeps; ++k) {
        pose = follower.update(dt / substeps, pose);
        for (const PathGap& g : follower.lastJumps()) jumped += g.lengthMm();
      }
    out.push_back({pose, follower.arcLength(), dt * f, jumped});
  }
  return out;
}

}  // namespace corridor
