// Headless screenshots: the whole viewer window frame (blit shaders + ImGui panel) drawn through
// OSMesa with no display, compared with tests/viewer/baselines/*.png by tests/support/baseline_compare.
// Runs are on a virtual clock with synchronous rendering, so every frame is deterministic.
#include <gtest/gtest.h>

#include <memory>

#include <glm/geometric.hpp>

#include "small_colon_scene.h"
#include "baseline_compare.h"
#include "io/phantom_colon.h"
#include "ui/viewer_app.h"
#include "ui/viewer_run.h"

namespace corridor::ui {
namespace {

const ViewerScene& colonScene() {
  static const ViewerScene scene = makeSmallColonScene();
  return scene;
}

// Same tolerance for every screenshot: the renderer and Mesa's llvmpipe are deterministic, so any
// real change shows up far above it; it only absorbs last-bit rounding between Mesa builds.
test::BaselineTolerance screenshotTolerance() {
  test::BaselineTolerance t;
  t.channelTolerance = 2;
  t.maxDifferingShare = 0.002;
  t.minPsnrDb = 40.0;
  return t;
}

void expectMatchesBaseline(const Rgba8Image& image, const std::string& name) {
  auto r = test::compareWithBaseline(image.rgba.data(), image.width, image.height,
                                     std::string(CORRIDOR_VIEWER_BASELINES) + "/" + name, screenshotTolerance());
  EXPECT_TRUE(r.passed) << r.message;
  std::printf("%s\n", r.message.c_str());
}

struct Shot {
  ViewerConfig config;
  RunOptions run;
  Camera lens;
};

Shot smallWindow(ViewMode mode) {
  Shot s;
  s.config.mode = mode;
  s.config.synchronous = true;
  s.config.freezeTimings = true;
  s.config.showPanel = false;
  s.config.renderScale = 1.0;
  s.run.windowWidth = 160;
  s.run.windowHeight = 120;
  s.lens = colonScene().startCamera;
  return s;
}

Shot panelWindow(ViewMode mode) {
  Shot s = smallWindow(mode);
  s.config.showPanel = true;
  s.config.renderScale = 0.4;
  s.run.windowWidth = 400;
  s.run.windowHeight = 300;
  return s;
}

Rgba8Image take(const Shot& shot, std::unique_ptr<ViewerApp>* keep = nullptr) {
  ViewerScene scene = colonScene();
  scene.startCamera = shot.lens;
  auto app = std::make_unique<ViewerApp>(scene, shot.config);
  Rgba8Image image = runOffscreen(*app, shot.run);
  if (keep) *keep = std::move(app);
  return image;
}

TEST(ViewerScreenshot, DefaultViewPreview) {
  std::unique_ptr<ViewerApp> app;
  Rgba8Image image = take(smallWindow(ViewMode::Preview), &app);
  EXPECT_EQ(app->shown().request.settings.mode, RenderMode::Preview);
  expectMatchesBaseline(image, "default_preview.png");
}

TEST(ViewerScreenshot, DefaultViewExact) {
  std::unique_ptr<ViewerApp> app;
  Rgba8Image image = take(smallWindow(ViewMode::Exact), &app);
  EXPECT_EQ(app->shown().request.settings.mode, RenderMode::Exact);
  expectMatchesBaseline(image, "default_exact.png");
}

TEST(ViewerScreenshot, ParallelProjection) {
  Shot s = smallWindow(ViewMode::Exact);
  s.lens.projection = Projection::Parallel;
  s.lens.viewWidthMm = 40;
  expectMatchesBaseline(take(s), "parallel_exact.png");
}

class PanelInMode : public ::testing::TestWithParam<ViewMode> {};

TEST_P(PanelInMode, MatchesBaseline) {
  std::unique_ptr<ViewerApp> app;
  Rgba8Image image = take(panelWindow(GetParam()), &app);
  // Auto mode settles on the exact frame once the camera has been still.
  RenderMode expected = GetParam() == ViewMode::Preview ? RenderMode::Preview
                        : GetParam() == ViewMode::Basic ? RenderMode::Basic
                                                        : RenderMode::Exact;
  EXPECT_EQ(app->shown().request.settings.mode, expected);
  expectMatchesBaseline(image, std::string("panel_") + toString(GetParam()) + ".png");
}

INSTANTIATE_TEST_SUITE_P(AllModes, PanelInMode,
                         ::testing::Values(ViewMode::Auto, ViewMode::Preview, ViewMode::Exact, ViewMode::Basic),
                         [](const auto& param) { return std::string(toString(param.param)); });

// Keys and mouse through the same event path as the window: fly forward, drag to look, scroll,
// click the panel's Shading checkbox.
TEST(ViewerScreenshot, AfterScriptedKeyAndMouseEvents) {
  Shot s = panelWindow(ViewMode::Auto);
  s.run.windowHeight = 400;
  s.run.script = parseEventScript(
      "0.10 key_down W\n"
      "0.60 key_up W\n"
      "0.70 mouse_move 300 200\n"
      "0.70 mouse_down left\n"
      "0.80 mouse_move 330 190\n"
      "0.90 mouse_up left\n"
      "1.00 scroll 2\n"
      "1.10 mouse_move 16 314\n"  // the Shading checkbox
      "1.10 click left\n");
  std::unique_ptr<ViewerApp> app;
  Rgba8Image image = take(s, &app);
  const ViewerScene& scene = colonScene();
  glm::dvec3 moved = app->pose().position - scene.startCamera.position;
  EXPECT_GT(glm::length(moved), 5.0);  // W for 0.5 s at 20 mm/s, unless a fold stopped it
  EXPECT_GT(glm::dot(moved, glm::normalize(scene.startCamera.forward)), 0.0);
  EXPECT_LT(glm::dot(app->pose().forward, glm::normalize(scene.startCamera.forward)), 0.999);  // looked around
  EXPECT_GT(app->navigator().settings.speedMmPerS, 20.0);                                       // scrolled
  EXPECT_FALSE(app->shown().request.settings.shading);                                          // clicked
  expectMatchesBaseline(image, "scripted_events.png");
}

}  // namespace
}  // namespace corridor::ui
