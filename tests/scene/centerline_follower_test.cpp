// The centerline follower (io/scene/centerline_follower.h) that the viewer's autopilot, flythrough,
// bench and coverage share: arc length, the 20 mm look-ahead, the end of the path, and the flight.
#include "io/scene/centerline_follower.h"

#include <gtest/gtest.h>

#include <array>
#include <glm/geometric.hpp>
#include <stdexcept>

namespace corridor {
namespace {

// 100 mm along +x, then 100 mm along +y (an L), waypoints 1 mm apart.
std::vector<glm::dvec3> lPath() {
  std::vector<glm::dvec3> p;
  for (int i = 0; i <= 100; ++i) p.emplace_back(i, 0, 0);
  for (int i = 1; i <= 100; ++i) p.emplace_back(100, i, 0);
  return p;
}

TEST(CenterlineFollower, ArcLengthGrowsBySpeedTimesTime) {
  CenterlineFollower f{CenterlinePath(lPath())};
  ASSERT_DOUBLE_EQ(f.path().length(), 200.0);
  f.settings.speedMmPerS = 12.0;
  f.setPlaying(true);
  CameraPose pose = f.poseAt(0, +1, glm::dvec3(0, 0, 1));
  for (int k = 0; k < 60; ++k) pose = f.update(1.0 / 60.0, pose);  // one second
  EXPECT_NEAR(f.arcLength(), 12.0, 1e-9);
  EXPECT_NEAR(f.progress(), 12.0 / 200.0, 1e-12);
  EXPECT_NEAR(glm::distance(pose.position, glm::dvec3(12, 0, 0)), 0.0, 1e-9);
  f.setPlaying(false);
  const CameraPose held = f.update(1.0, pose);
  EXPECT_EQ(held, pose);  // paused: nothing moves
  EXPECT_NEAR(f.arcLength(), 12.0, 1e-9);
}

TEST(CenterlineFollower, LooksAtTheMeanOfTheNext20Millimetres) {
  const CenterlinePath path(lPath());
  // On the straight leg the mean of the points 1..20 mm ahead is 10.5 mm ahead.
  const glm::dvec3 mean = path.lookAheadMean(30.0, +1, 20.0);
  EXPECT_NEAR(glm::distance(mean, glm::dvec3(40.5, 0, 0)), 0.0, 1e-9);
  // 10 mm before the corner the window reaches 10 mm into the second leg: the view turns toward +y.
  CenterlineFollower f{path};
  EXPECT_DOUBLE_EQ(f.settings.lookAheadMm, 20.0);
  const CameraPose before = f.poseAt(90.0, +1, glm::dvec3(0, 0, 1));
  EXPECT_GT(before.forward.x, 0.5);
  EXPECT_GT(before.forward.y, 0.05);
  const glm::dvec3 aim = path.lookAheadMean(90.0, +1, 20.0) - path.at(90.0);
  EXPECT_NEAR(glm::dot(before.forward, glm::normalize(aim)), 1.0, 1e-12);
  EXPECT_NEAR(glm::dot(before.up, before.forward), 0.0, 1e-12);
  // Backward travel looks the other way.
  EXPECT_LT(f.poseAt(50.0, -1, glm::dvec3(0, 0, 1)).forward.x, -0.99);
}

TEST(CenterlineFollower, StopsAtTheEndOfThePath) {
  CenterlineFollower f{CenterlinePath(lPath())};
  f.settings.speedMmPerS = 50.0;
  f.setPlaying(true);
  CameraPose pose = f.poseAt(0, +1, glm::dvec3(0, 0, 1));
  for (int k = 0; k < 600 && f.playing(); ++k) pose = f.update(1.0 / 60.0, pose);
  EXPECT_FALSE(f.playing());
  EXPECT_DOUBLE_EQ(f.arcLength(), 200.0);
  EXPECT_DOUBLE_EQ(f.progress(), 1.0);
  EXPECT_NEAR(glm::distance(pose.position, glm::dvec3(100, 100, 0)), 0.0, 1e-6);
  // At the end there is nothing ahead: the settled pose still faces along the last leg.
  EXPECT_GT(f.poseAt(200.0, +1, glm::dvec3(0, 0, 1)).forward.y, 0.99);
  // Play again at the end starts over from the beginning.
  f.setPlaying(true);
  EXPECT_DOUBLE_EQ(f.arcLength(), 0.0);
}

TEST(CenterlineFollower, TheFlightStartsOnThePathAndEndsAtItsEnd) {
  const std::vector<glm::dvec3> path = lPath();
  const std::vector<FlightPose> flight = flightPoses(path, 5, 15.0);
  ASSERT_EQ(flight.size(), 5u);
  EXPECT_EQ(flight.front().pose, startPoseOnPath(path));
  EXPECT_DOUBLE_EQ(flight.front().arcMm, 0.0);
  for (size_t k = 1; k < flight.size(); ++k) {
    EXPECT_NEAR(flight[k].arcMm, 50.0 * double(k), 1e-6) << k;  // equal time steps at constant speed
    EXPECT_NEAR(flight[k].timeS, 200.0 / 15.0 / 4.0 * double(k), 1e-9);
  }
  EXPECT_NEAR(glm::distance(flight.back().pose.position, glm::dvec3(100, 100, 0)), 0.0, 1e-6);
  // A faster flight lags less on the bend but covers the same arc.
  EXPECT_NEAR(flightPoses(path, 5, 60.0).back().arcMm, 200.0, 1e-6);
  EXPECT_THROW(flightPoses({{1, 2, 3}, {1, 2, 3}}, 3, 15.0), std::runtime_error);
}

TEST(CenterlineFollower, AHeadToFootPathStartsWithAnteriorUp) {
  std::vector<glm::dvec3> down, across;
  for (int i = 0; i <= 50; ++i) {
    down.emplace_back(0, 0, -i);
    across.emplace_back(i, 0, 0);
  }
  EXPECT_EQ(defaultUpForPath(CenterlinePath(down)), glm::dvec3(0, -1, 0));
  EXPECT_EQ(defaultUpForPath(CenterlinePath(across)), glm::dvec3(0, 0, 1));
  EXPECT_NEAR(startPoseOnPath(down).up.y, -1.0, 1e-12);
  EXPECT_NEAR(startPoseOnPath(across).up.z, 1.0, 1e-12);
  EXPECT_NEAR(startPoseOnPath(across, glm::dvec3(0, 1, 0)).up.y, 1.0, 1e-12);  // the user's up wins
}

// Two straight pieces 0..50 and 80..130 mm along x with a 30 mm jump between them (a whole-colon
// path's gap): the flight jumps it, says so once, and never poses inside it, both ways.
TEST(CenterlineFollower, AGapIsJumpedNotFlownAndSaysHowLongItWas) {
  std::vector<glm::dvec3> p;
  for (int i = 0; i <= 50; ++i) p.emplace_back(i, 0, 0);
  for (int i = 80; i <= 130; ++i) p.emplace_back(i, 0, 0);
  const CenterlinePath path(p, {{50, 80}});
  ASSERT_EQ(path.gaps().size(), 1u);
  EXPECT_DOUBLE_EQ(path.flownLength(), 100.0);
  // Looking ahead stops at the gap's near edge.
  EXPECT_LE(path.lookAheadMean(45.0, +1, 20.0).x, 50.0);
  for (int direction : {+1, -1}) {
    CenterlineFollower f{path};
    f.settings.speedMmPerS = 15.0;
    f.setDirection(direction);
    f.setArcLength(direction > 0 ? 0.0 : path.length());
    f.setPlaying(true);
    CameraPose pose = f.poseAt(f.arcLength(), direction, glm::dvec3(0, 0, 1));
    double jumped = 0;
    int jumps = 0;
    while (f.playing()) {
      pose = f.update(1.0 / 60.0, pose);
      for (const PathGap& g : f.lastJumps()) jumped += g.lengthMm(), ++jumps;
      ASSERT_FALSE(f.arcLength() > 50.0 + 1e-9 && f.arcLength() < 80.0 - 1e-9) << f.arcLength();
      ASSERT_FALSE(pose.position.x > 50.0 + 1e-6 && pose.position.x < 80.0 - 1e-6) << pose.position.x;
    }
    EXPECT_EQ(jumps, 1) << direction;
    EXPECT_DOUBLE_EQ(jumped, 30.0);
  }
  // The shared flight spreads its frames over the flown 100 mm and reports the jump on one frame.
  const std::vector<FlightPose> flight = flightPoses(path, 11, 15.0);
  double reported = 0;
  for (const FlightPose& f : flight) reported += f.jumpedMm;
  EXPECT_DOUBLE_EQ(reported, 30.0);
  EXPECT_NEAR(flight.back().arcMm, path.length(), 1e-6);
}

// Views spread along a path (report's, bench --stride's) are the follower's settled poses, the up
// carried from one view to the next.
TEST(CenterlineFollower, SettledViewsAreTheFollowersPosesWithTheUpCarried) {
  const CenterlinePath path(lPath());
  const CenterlineFollower follower{path};
  const std::vector<CameraPose> views = settledPosesAt(path, {0.0, 50.0, 100.0, 150.0});
  ASSERT_EQ(views.size(), 4u);
  EXPECT_EQ(views[0], startPoseOnPath(lPath()));
  glm::dvec3 up = defaultUpForPath(path);
  for (size_t k = 0; k < views.size(); ++k) {
    EXPECT_EQ(views[k], follower.poseAt(std::array{0.0, 50.0, 100.0, 150.0}[k], +1, up));
    up = views[k].up;
  }
  // At 50 mm on the first leg, the view looks ahead along +x; on the second leg along +y.
  EXPECT_NEAR(views[1].forward.x, 1.0, 1e-9);
  EXPECT_NEAR(views[3].forward.y, 1.0, 1e-9);
  EXPECT_NEAR(views[3].up.z, 1.0, 1e-9);
  EXPECT_THROW(settledPosesAt(CenterlinePath({glm::dvec3(1), glm::dvec3(1)}), {0.0}), std::runtime_error);
}

}  // namespace
}  // namespace corridor
