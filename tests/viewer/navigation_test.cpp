// Fly camera, keyboard/mouse navigation and the lumen guard, without any window.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <memory>

#include "air_box.h"
#include "ui/fly_camera.h"
#include "ui/input_events.h"
#include "ui/lumen_guard.h"
#include "ui/navigator.h"

namespace corridor::ui {
namespace {

FlyCamera cameraAtOrigin() {
  FlyCamera c;
  c.setPose(glm::dvec3(0), glm::dvec3(0, 0, 1), glm::dvec3(0, -1, 0));
  return c;
}

void expectOrthonormal(const Pose& p) {
  EXPECT_NEAR(glm::length(p.forward), 1.0, 1e-12);
  EXPECT_NEAR(glm::length(p.up), 1.0, 1e-12);
  EXPECT_NEAR(glm::dot(p.forward, p.up), 0.0, 1e-12);
}

TEST(FlyCamera, YawPitchRollKeepAnOrthonormalFrame) {
  FlyCamera c = cameraAtOrigin();
  glm::dvec3 right = c.pose().right();
  c.yaw(M_PI / 2);  // turn right: now looking where "right" was
  EXPECT_NEAR(glm::dot(c.pose().forward, right), 1.0, 1e-9);
  c = cameraAtOrigin();
  glm::dvec3 up = c.pose().up;
  c.pitch(M_PI / 2);  // look up
  EXPECT_NEAR(glm::dot(c.pose().forward, up), 1.0, 1e-9);
  for (int i = 0; i < 1000; ++i) {
    c.yaw(0.013);
    c.pitch(-0.007);
    c.roll(0.011);
  }
  expectOrthonormal(c.pose());
}

TEST(Navigator, SpeedIsMillimetresPerSecondWhateverTheFrameRate) {
  LumenGuard open;  // no grid: nothing blocks
  FlyCamera fast = cameraAtOrigin(), slow = cameraAtOrigin();
  Navigator a, b;
  a.keyDown(keys::W);
  b.keyDown(keys::W);
  for (int i = 0; i < 100; ++i) a.update(0.01, fast, open);  // 100 fps for 1 s
  for (int i = 0; i < 10; ++i) b.update(0.1, slow, open);    // 10 fps for 1 s
  EXPECT_NEAR(fast.pose().position.z, a.settings.speedMmPerS, 1e-9);
  EXPECT_NEAR(slow.pose().position.z, a.settings.speedMmPerS, 1e-9);
}

TEST(Navigator, KeysMapToTheirDirectionsAndShiftIsFaster) {
  LumenGuard open;
  struct Case {
    int key;
    glm::dvec3 localDirection;
  } cases[] = {{keys::W, {0, 0, 1}}, {keys::S, {0, 0, -1}}, {keys::Up, {0, 0, 1}}, {keys::Down, {0, 0, -1}},
               {keys::D, {1, 0, 0}}, {keys::A, {-1, 0, 0}}, {keys::R, {0, 1, 0}},  {keys::F, {0, -1, 0}}};
  for (const Case& c : cases) {
    FlyCamera cam = cameraAtOrigin();
    Navigator n;
    n.keyDown(c.key);
    n.update(0.5, cam, open);
    glm::dvec3 expected = cam.toWorld(c.localDirection) * (0.5 * n.settings.speedMmPerS);
    EXPECT_NEAR(glm::length(cam.pose().position - expected), 0.0, 1e-9) << "key " << c.key;
  }
  FlyCamera cam = cameraAtOrigin();
  Navigator n;
  n.keyDown(keys::W);
  n.keyDown(keys::LeftShift);
  n.update(1.0, cam, open);
  EXPECT_NEAR(cam.pose().position.z, n.settings.speedMmPerS * n.settings.fastFactor, 1e-9);
}

TEST(Navigator, DragLooksScrollChangesSpeedQERoll) {
  LumenGuard open;
  FlyCamera cam = cameraAtOrigin();
  Navigator n;
  glm::dvec3 right = cam.pose().right();
  n.mouseDown(0, 100, 100);
  n.mouseMove(150, 100);  // drag right
  EXPECT_TRUE(n.steering());
  n.update(0.016, cam, open);
  EXPECT_GT(glm::dot(cam.pose().forward, right), 0.1);
  n.mouseUp(0);
  EXPECT_FALSE(n.steering());

  double before = n.settings.speedMmPerS;
  n.scroll(2);
  EXPECT_NEAR(n.settings.speedMmPerS, before * n.settings.scrollSpeedFactor * n.settings.scrollSpeedFactor,
              1e-9);
  n.scroll(-100);
  EXPECT_EQ(n.settings.speedMmPerS, n.settings.minSpeedMmPerS);

  FlyCamera r = cameraAtOrigin();
  glm::dvec3 up0 = r.pose().up;
  n.keyDown(keys::E);
  n.update(0.5, r, open);
  EXPECT_NEAR(std::acos(glm::dot(r.pose().up, up0)), 0.5 * n.settings.rollRadPerS, 1e-9);
  EXPECT_NEAR(glm::dot(r.pose().forward, glm::dvec3(0, 0, 1)), 1.0, 1e-12);  // roll keeps the view direction
}

TEST(LumenGuard, AMoveIntoTheWallIsStopped) {
  AirBox box;
  LumenGuard guard(box.volume, box.cells, 1.0);
  glm::dvec3 from(20, 12, 12);
  ASSERT_TRUE(guard.isFree(from));
  EXPECT_FALSE(guard.isFree(glm::dvec3(43, 12, 12)));
  glm::dvec3 reached = guard.move(from, glm::dvec3(60, 12, 12));
  EXPECT_LT(reached.x, 42.0);
  EXPECT_TRUE(guard.isFree(reached));
  EXPECT_EQ(guard.move(from, glm::dvec3(25, 12, 12)), glm::dvec3(25, 12, 12));  // free moves are untouched
}

TEST(LumenGuard, AnObliqueMoveSlidesAlongTheWall) {
  AirBox box;
  LumenGuard guard(box.volume, box.cells, 1.0);
  glm::dvec3 from(20, 18, 12);
  glm::dvec3 reached = guard.move(from, glm::dvec3(26, 30, 12));  // mostly into the +y wall
  EXPECT_DOUBLE_EQ(reached.x, 26.0);                              // slid along x
  EXPECT_GE(reached.y, 18.0);                                     // up to the wall (y = 22 mm) ...
  EXPECT_LE(reached.y, 22.0 - 1.0);                               // ... less the clearance
  EXPECT_TRUE(guard.isFree(reached));
}

TEST(LumenGuard, NavigatorCannotFlyThroughTheWallEvenInOneLongFrame) {
  AirBox box;
  LumenGuard guard(box.volume, box.cells, 1.0);
  FlyCamera cam;
  cam.setPose(glm::dvec3(20, 12, 12), glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1));
  Navigator n;
  n.keyDown(keys::W);
  n.keyDown(keys::LeftShift);
  n.update(2.0, cam, guard);  // 160 mm in one frame
  EXPECT_TRUE(guard.isFree(cam.pose().position));
  EXPECT_LT(cam.pose().position.x, 42.0);
}

}  // namespace
}  // namespace corridor::ui
