// Autopilot along the synthetic colon's centerline: both directions, and a view that turns smoothly.
#include "ui/autopilot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>

#include "io/scene/phantom_colon.h"

namespace corridor::ui {
namespace {

const std::vector<glm::dvec3>& centerline() {
  static const std::vector<glm::dvec3> path = [] {
    ColonPhantomOptions o;
    o.dims = {125, 75, 100};
    return makeColonPhantom(o).centerline;
  }();
  return path;
}

struct Flight {
  std::vector<Pose> poses;
  double maxTurnRadPerS = 0;         // angular speed of the view
  double maxTurnChangeRadPerS2 = 0;  // angular acceleration: jitter shows up here
};

Flight fly(Autopilot& pilot, double dt, int frames) {
  Flight f;
  Pose p = pilot.poseAt(pilot.arcLength(), pilot.direction(), glm::dvec3(0, 0, 1));
  f.poses.push_back(p);
  double lastRate = -1;
  for (int i = 0; i < frames && pilot.playing(); ++i) {
    Pose next = pilot.update(dt, p);
    double angle = std::acos(std::clamp(glm::dot(next.forward, p.forward), -1.0, 1.0));
    double rate = angle / dt;
    f.maxTurnRadPerS = std::max(f.maxTurnRadPerS, rate);
    if (lastRate >= 0)
      f.maxTurnChangeRadPerS2 = std::max(f.maxTurnChangeRadPerS2, std::abs(rate - lastRate) / dt);
    lastRate = rate;
    p = next;
    f.poses.push_back(p);
  }
  return f;
}

TEST(Autopilot, FliesForwardAtItsSpeedLookingAhead) {
  Autopilot pilot{CenterlinePath(centerline())};
  pilot.setPlaying(true);
  Flight f = fly(pilot, 1.0 / 60, 60);
  EXPECT_NEAR(pilot.arcLength(), pilot.settings.speedMmPerS, 1e-6);
  glm::dvec3 tangent =
      glm::normalize(pilot.path().at(pilot.arcLength() + 5) - pilot.path().at(pilot.arcLength()));
  EXPECT_GT(glm::dot(f.poses.back().forward, tangent), 0.8);
  EXPECT_LT(glm::length(f.poses.back().position - pilot.path().at(pilot.arcLength())), 1e-6);
}

TEST(Autopilot, FliesBackwardFromTheEndFacingBack) {
  Autopilot pilot{CenterlinePath(centerline())};
  pilot.setDirection(-1);
  pilot.setArcLength(pilot.path().length());
  pilot.setPlaying(true);
  Flight f = fly(pilot, 1.0 / 60, 120);
  double s = pilot.arcLength();
  EXPECT_NEAR(s, pilot.path().length() - 2 * pilot.settings.speedMmPerS, 1e-6);
  glm::dvec3 backward = glm::normalize(pilot.path().at(s - 5) - pilot.path().at(s));
  EXPECT_GT(glm::dot(f.poses.back().forward, backward), 0.8);
}

TEST(Autopilot, StopsAtTheEndAndPlayStartsOver) {
  Autopilot pilot{CenterlinePath(centerline())};
  pilot.setArcLength(pilot.path().length() - 1);
  pilot.setPlaying(true);
  fly(pilot, 0.1, 10);
  EXPECT_FALSE(pilot.playing());
  EXPECT_DOUBLE_EQ(pilot.arcLength(), pilot.path().length());
  pilot.setPlaying(true);
  EXPECT_DOUBLE_EQ(pilot.arcLength(), 0.0);
}

// The whole colon, both directions, at 60 and 20 fps: the view never snaps or shakes on bends.
TEST(Autopilot, TurnsSmoothlyWithoutJitterOnBends) {
  for (int direction : {1, -1})
    for (double fps : {60.0, 20.0}) {
      Autopilot pilot{CenterlinePath(centerline())};
      pilot.setDirection(direction);
      pilot.setArcLength(direction > 0 ? 0.0 : pilot.path().length());
      pilot.setPlaying(true);
      Flight f = fly(pilot, 1.0 / fps, 100000);
      EXPECT_FALSE(pilot.playing());
      // Measured on the phantom at 15 mm/s: 1.9 rad/s and 2.7 rad/s^2 at both frame rates and in both
      // directions; the bounds leave margin. A frame-to-frame snap or shake would exceed them many times.
      EXPECT_LT(f.maxTurnRadPerS, 3.0) << "direction " << direction << " fps " << fps;
      EXPECT_LT(f.maxTurnChangeRadPerS2, 8.0) << "direction " << direction << " fps " << fps;
      std::printf("direction %+d at %.0f fps: max turn %.2f rad/s, max turn change %.2f rad/s^2\n", direction,
                  fps, f.maxTurnRadPerS, f.maxTurnChangeRadPerS2);
    }
}

TEST(Autopilot, TurnsRoundWhenReversedOnAStraightPath) {
  // Facing exactly backward on a straight path (B pressed), the view must still turn round.
  std::vector<glm::dvec3> line;
  for (int i = 0; i <= 100; ++i) line.push_back({0, 0, double(i)});
  Autopilot pilot{CenterlinePath(line)};
  pilot.setArcLength(30);
  pilot.setDirection(+1);
  pilot.setPlaying(true);
  Pose p;
  p.position = {0, 0, 30};
  p.forward = {0, 0, -1};
  p.up = {0, 1, 0};
  for (int i = 0; i < 60; ++i) p = pilot.update(1.0 / 30, p);
  EXPECT_GT(p.forward.z, 0.95);
  EXPECT_NEAR(glm::length(p.forward), 1.0, 1e-9);
  EXPECT_NEAR(glm::dot(p.forward, p.up), 0.0, 1e-9);
}

TEST(Autopilot, ResumesSmoothlyAfterTheUserSteeredOffThePath) {
  Autopilot pilot{CenterlinePath(centerline())};
  pilot.setArcLength(100);
  Pose p = pilot.poseAt(100, 1, glm::dvec3(0, 0, 1));
  p.position += glm::dvec3(0, 0, 4);  // the user flew 4 mm off the path
  pilot.resumeFrom(p.position);
  pilot.setPlaying(true);
  double lastOffset = 4.0;
  for (int i = 0; i < 120; ++i) {
    p = pilot.update(1.0 / 60, p);
    double offset = glm::length(p.position - pilot.path().at(pilot.arcLength()));
    EXPECT_LE(offset, lastOffset + 1e-9);  // drifts back, never jumps away
    lastOffset = offset;
  }
  EXPECT_LT(lastOffset, 0.1);
}

}  // namespace
}  // namespace corridor::ui
