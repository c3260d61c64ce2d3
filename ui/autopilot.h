#pragma once
// Flight along the centerline: play/pause, forward (rectum to caecum) or backward, a speed in mm/s,
// and a view that looks ahead along the path and turns smoothly (no jitter on tight bends).
#include <glm/vec3.hpp>
#include <vector>

#include "ui/fly_camera.h"

namespace corridor::ui {

// A polyline in world mm parameterised by arc length s in [0, length()].
class CenterlinePath {
 public:
  CenterlinePath() = default;
  explicit CenterlinePath(const std::vector<glm::dvec3>& points);  // repeated points are dropped
  bool empty() const { return points_.size() < 2; }
  double length() const { return arc_.empty() ? 0.0 : arc_.back(); }
  glm::dvec3 at(double s) const;  // s clamped to the path
  // Mean of the path points over the arc [s, s + direction * aheadMm] (1 mm samples, clamped at the
  // ends). Averaging a window instead of taking one point ahead is what keeps bends free of jitter.
  glm::dvec3 lookAheadMean(double s, int direction, double aheadMm) const;
  double nearestArcLength(const glm::dvec3& p) const;

 private:
  std::vector<glm::dvec3> points_;
  std::vector<double> arc_;  // cumulative length at each point
};

struct AutopilotSettings {
  double speedMmPerS = 15.0;
  double lookAheadMm = 20.0;  // window of path the view aims at
  double turnTimeS = 0.35;    // time constant of the view turning toward the look-ahead
  double returnTimeS = 0.5;   // time constant of drifting back onto the path after the user steered off it
};

class Autopilot {
 public:
  AutopilotSettings settings;

  Autopilot() = default;
  explicit Autopilot(CenterlinePath path) : path_(std::move(path)) {}
  const CenterlinePath& path() const { return path_; }

  bool playing() const { return playing_; }
  void setPlaying(bool playing);
  void togglePlaying() { setPlaying(!playing_); }
  int direction() const { return direction_; }  // +1 along the path, -1 back
  void setDirection(int direction) { direction_ = direction < 0 ? -1 : 1; }
  double arcLength() const { return s_; }
  void setArcLength(double s);
  double progress() const { return path_.length() > 0 ? s_ / path_.length() : 0.0; }

  // The settled pose at arc length s facing the travel direction; upHint orients the roll.
  Pose poseAt(double s, int direction, const glm::dvec3& upHint) const;
  // When playing, advances speed * dt along the path (stopping at its end) and moves `current`
  // smoothly toward the path and the look-ahead direction. When paused, returns `current` unchanged.
  Pose update(double dt, const Pose& current);
  // The user flew the camera to `position`: carry on from the nearest path point.
  void resumeFrom(const glm::dvec3& position) { setArcLength(path_.nearestArcLength(position)); }

 private:
  CenterlinePath path_;
  double s_ = 0;
  int direction_ = 1;
  bool playing_ = false;
};

}  // namespace corridor::ui
