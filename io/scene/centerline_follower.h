#pragma once
// The flight along a centerline that the viewer's autopilot, `corridor flythrough`, `bench` and
// `coverage` share: a path parameterised by arc length, a view aimed at the mean of the next 20 mm of
// path, and a speed in mm/s with time constants for turning, so the motion is the same at any frame
// rate. Pure math on world-mm points: no window, no clock.
#include <glm/vec3.hpp>
#include <optional>
#include <vector>

#include "io/lumen/colon_path.h"
#include "renderer/camera.h"

namespace corridor {

// The field of view every flight is seen through unless the user sets one (the viewer, flythrough,
// bench, coverage): 90 degrees vertical, the renderer's Lens default. Across, a square frame spans
// 90 degrees and a 16:10 window 116: within the 90-120 degrees reading workstations fly at.
inline constexpr double kFlightFovDeg = 90.0;
static_assert(Lens{}.verticalFovDeg == kFlightFovDeg, "the viewer's lens and the flights' default agree");

// A polyline in world mm parameterised by arc length s in [0, length()], with the arc ranges that are
// jumped rather than flown (gaps of a whole-colon path, io/lumen/colon_path.h: a collapsed or
// fluid-filled section between two gas segments).
class CenterlinePath {
 public:
  CenterlinePath() = default;
  // Repeated points are dropped; gaps outside [0, length()] or of no length are dropped, the rest sorted.
  explicit CenterlinePath(const std::vector<glm::dvec3>& points, const std::vector<PathGap>& gaps = {});
  bool empty() const { return points_.size() < 2; }
  double length() const { return arc_.empty() ? 0.0 : arc_.back(); }
  const std::vector<PathGap>& gaps() const { return gaps_; }
  double flownLength() const;     // length() without the gaps
  glm::dvec3 at(double s) const;  // s clamped to the path
  // Mean of the path points over the arc [s, s + direction * aheadMm] (1 mm samples, clamped at the
  // ends and at the edge of a gap ahead). Averaging a window instead of taking one point ahead is what
  // keeps bends free of jitter.
  glm::dvec3 lookAheadMean(double s, int direction, double aheadMm) const;
  double nearestArcLength(const glm::dvec3& p) const;

 private:
  std::vector<glm::dvec3> points_;
  std::vector<double> arc_;  // cumulative length at each point
  std::vector<PathGap> gaps_;
};

struct FollowerSettings {
  double speedMmPerS = 15.0;
  double lookAheadMm = 20.0;  // window of path the view aims at
  double turnTimeS = 0.35;    // time constant of the view turning toward the look-ahead
  double returnTimeS = 0.5;   // time constant of drifting back onto the path after the user steered off it
};

// Flies a CenterlinePath: play/pause, forward (+1, from the path's first point) or backward (-1).
// Poses have unit, orthogonal forward and up.
class CenterlineFollower {
 public:
  FollowerSettings settings;

  CenterlineFollower() = default;
  explicit CenterlineFollower(CenterlinePath path) : path_(std::move(path)) {}
  const CenterlinePath& path() const { return path_; }

  bool playing() const { return playing_; }
  void setPlaying(bool playing);
  void togglePlaying() { setPlaying(!playing_); }
  int direction() const { return direction_; }  // +1 along the path, -1 back
  void setDirection(int direction) { direction_ = direction < 0 ? -1 : 1; }
  double arcLength() const { return s_; }  // mm from the path's first point
  void setArcLength(double s);
  double progress() const { return path_.length() > 0 ? s_ / path_.length() : 0.0; }

  // The settled pose at arc length s facing the travel direction; upHint orients the roll.
  CameraPose poseAt(double s, int direction, const glm::dvec3& upHint) const;
  // When playing, advances speed * dt along the path (stopping at its end) and moves `current`
  // smoothly toward the path and the look-ahead direction. When paused, returns `current` unchanged.
  // Reaching a gap, the flight jumps across it: the pose is the settled one on its far side (no
  // blending through tissue) and lastJump() names the gap until the next update.
  CameraPose update(double dt, const CameraPose& current);
  // The gaps jumped by the last update (usually none), in the order they were crossed.
  const std::vector<PathGap>& lastJumps() const { return jumps_; }
  // The camera was moved to `position` by hand: carry on from the nearest path point.
  void resumeFrom(const glm::dvec3& position) { setArcLength(path_.nearestArcLength(position)); }

 private:
  CenterlinePath path_;
  double s_ = 0;
  int direction_ = 1;
  bool playing_ = false;
  std::vector<PathGap> jumps_;
};

// The up direction a flight along `path` starts with when the user gave none: anterior (-y in LPS)
// when the path's first 10 mm run head to foot (|z| of the direction above 0.8), as a bronchoscopist
// holds the scope; otherwise superior (+z), as for the colon.
glm::dvec3 defaultUpForPath(const CenterlinePath& path);

// Where every flight along `path` starts: the follower's settled pose at arc length 0, facing along
// the path, with `up` (default: defaultUpForPath). Throws std::runtime_error for a path of zero length.
CameraPose startPoseOnPath(const std::vector<glm::dvec3>& path, std::optional<glm::dvec3> up = std::nullopt);

// The follower's settled poses (poseAt, facing forward) at the given arc lengths along `path`, each
// pose's up the hint of the next (the first's: `up`, default defaultUpForPath): views spread along the
// path without flying between them (`report`'s views, `bench --stride`). Throws std::runtime_error for a
// path of zero length.
// Views spread along a path (settledPosesAt) stop this far (mm) before its end, so the last one still
// looks down the lumen rather than into the end wall.
inline constexpr double kViewEndMarginMm = 12.0;
std::vector<CameraPose> settledPosesAt(const CenterlinePath& path, const std::vector<double>& arcsMm,
                                       std::optional<glm::dvec3> up = std::nullopt);

struct FlightPose {
  CameraPose pose;
  double arcMm = 0;     // arc length along the path, mm
  double timeS = 0;     // seconds into the flight
  double jumpedMm = 0;  // length of the gaps jumped since the pose before, mm
};

// The follower's flight forward over the whole path at speedMmPerS: pose 0 is startPoseOnPath, then
// `frames` - 1 more at equal time steps until the path's end. Between poses the follower is updated at
// updateHz (a viewer's display rate), so pose k is the viewer's pose k * dt seconds into the flight
// whatever `frames` is. Throws std::runtime_error for a path of zero length.
std::vector<FlightPose> flightPoses(const std::vector<glm::dvec3>& path, int frames, double speedMmPerS,
                                    std::optional<glm::dvec3> up = std::nullopt, double updateHz = 60.0);
// The same over a path with gaps: the time steps spread over the flown length, the gaps jumped.
std::vector<FlightPose> flightPoses(const CenterlinePath& path, int frames, double speedMmPerS,
                                    std::optional<glm::dvec3> up = std::nullopt, double updateHz = 60.0);

}  // namespace corridor
