// Headless screenshots: the whole viewer window frame (blit shaders + ImGui panel) drawn through
// OSMesa with no display, compared with tests/viewer/baselines/*.png by tests/support/baseline_compare.
// Runs are on a virtual clock with synchronous rendering, so every frame is deterministic.
#include <gtest/gtest.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <memory>
#include <mutex>
#include <numeric>
#include <thread>

#include "baseline_compare.h"
#include "io/scene/phantom_colon.h"
#include "small_colon_scene.h"
#include "ui/frame_presenter.h"
#include "ui/offscreen_session.h"
#include "ui/viewer_app.h"
#include "ui/viewer_run.h"

namespace corridor::ui {
namespace {

const ViewerScene& colonScene() {
  static const ViewerScene scene = makeSmallColonScene();
  return scene;
}

void expectMatchesBaseline(const Rgba8Image& image, const std::string& name) {
  EXPECT_MATCHES_BASELINE(image, std::string(CORRIDOR_VIEWER_BASELINES) + "/" + name,
                          test::screenshotTolerance());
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
                         ::testing::Values(ViewMode::Auto, ViewMode::Preview, ViewMode::Exact,
                                           ViewMode::Basic),
                         [](const auto& param) { return std::string(toString(param.param)); });

// Keys and mouse through the same event path as the window: fly forward, drag to look, scroll,
// click the panel's Shading checkbox.
TEST(ViewerScreenshot, AfterScriptedKeyAndMouseEvents) {
  Shot s = panelWindow(ViewMode::Auto);
  s.run.windowHeight = 400;
  // Flight frames at a fixed scale: the frame budget's choice depends on the wall clock, and so would
  // the label's wrapping and what the panel looks like during the flight.
  s.config.movingScale = 0.5;
  s.run.script = parseEventScript(
      "0.10 key_down W\n"
      "0.60 key_up W\n"
      "0.70 mouse_move 300 200\n"
      "0.70 mouse_down left\n"
      "0.80 mouse_move 330 190\n"
      "0.90 mouse_up left\n"
      "1.00 scroll 2\n"
      "1.10 mouse_move 16 333\n"  // the Shading checkbox (below the Renderer statistics)
      "1.10 click left\n");
  std::unique_ptr<ViewerApp> app;
  Rgba8Image image = take(s, &app);
  const ViewerScene& scene = colonScene();
  glm::dvec3 moved = app->pose().position - scene.startCamera.position;
  std::printf("pose %.9f %.9f %.9f fwd %.9f %.9f %.9f\n", app->pose().position.x, app->pose().position.y,
              app->pose().position.z, app->pose().forward.x, app->pose().forward.y, app->pose().forward.z);
  EXPECT_GT(glm::length(moved), 5.0);  // W for 0.5 s at 20 mm/s, unless a fold stopped it
  EXPECT_GT(glm::dot(moved, glm::normalize(scene.startCamera.forward)), 0.0);
  EXPECT_LT(glm::dot(app->pose().forward, glm::normalize(scene.startCamera.forward)),
            0.999);                                        // looked around
  EXPECT_GT(app->navigator().settings.speedMmPerS, 20.0);  // scrolled
  EXPECT_FALSE(app->shown().request.settings.shading);     // clicked
  expectMatchesBaseline(image, "scripted_events.png");
}

// The sharp still arriving progressively: with one render thread tiles finish in cast order, and the
// worker stops the full-resolution exact frame after 7 of its 20 tiles; the screenshot shows those
// tiles exact over the reduced flight frame, through the tile sheet.
TEST(ViewerScreenshot, ProgressiveStillShowsFinishedTilesOverTheFlightFrame) {
  const Rgba8Image exact = take(smallWindow(ViewMode::Exact));  // the complete still, for comparison
  Shot s = smallWindow(ViewMode::Exact);
  s.config.render.threads = 1;
  s.config.render.tileSize = 32;  // 5 x 4 tiles at 160x120
  s.config.movingScale = 0.25;
  s.config.progressiveTileLimitForTests = 7;
  s.run.seconds = 0.5;
  s.run.settle = false;
  std::unique_ptr<ViewerApp> app;
  Rgba8Image image = take(s, &app);
  ASSERT_TRUE(app->showTiles());
  EXPECT_EQ(app->tiles().tilesTotal, 20);
  EXPECT_EQ(app->tiles().tilesDone, 7);
  EXPECT_EQ(app->tiles().width, 160);
  EXPECT_TRUE(app->shown().request.moving);  // underneath: the reduced flight frame, of the chosen mode
  EXPECT_EQ(app->shown().request.settings.mode, RenderMode::Exact);
  EXPECT_EQ(app->shown().image->width, 40);

  // The finished tiles, cast centre first (renderer tileCastOrder: the middle two rows' three middle
  // tiles, then the top row's middle one), equal the complete exact frame there; the rest still shows
  // the reduced frame, so it differs from it.
  auto rowDiffers = [&](int y0, int y1, int x0, int x1) {
    size_t differing = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x)
        for (int c = 0; c < 3; ++c) {
          size_t i = (size_t(y) * 160 + size_t(x)) * 4 + size_t(c);
          differing += std::abs(int(image.rgba[i]) - int(exact.rgba[i])) > 2;
        }
    return double(differing) / double((y1 - y0) * (x1 - x0) * 3);
  };
  EXPECT_LT(rowDiffers(32, 96, 32, 128), 0.001);  // tiles 6, 7, 8, 11, 12, 13
  EXPECT_LT(rowDiffers(0, 32, 64, 96), 0.001);    // tile 2
  // Not yet: the 40x30 frame, upsampled (a few % of channels off by more than 2 since the smoothed
  // shading gradients, 20x the finished tiles' limit): the left column, where the wall is near.
  EXPECT_GT(rowDiffers(0, 120, 0, 32), 0.02);
  expectMatchesBaseline(image, "progressive_still.png");
}

// The frame budget's reduced flight frame: at a fixed flight scale of 0.25 while W is held, the
// 40x30 preview is upsampled to the 160x120 window with GL_LINEAR (smooth, not 4x4 blocks).
TEST(ViewerScreenshot, ReducedFlightFrameIsUpsampledSmoothly) {
  Shot s = smallWindow(ViewMode::Auto);
  s.config.movingScale = 0.25;
  s.run.script = parseEventScript("0.05 key_down W\n");
  s.run.seconds = 0.4;
  s.run.settle = false;
  std::unique_ptr<ViewerApp> app;
  Rgba8Image image = take(s, &app);
  ASSERT_TRUE(app->shown().image);
  EXPECT_TRUE(app->shown().request.moving);
  EXPECT_EQ(app->shown().request.settings.mode, RenderMode::Preview);
  EXPECT_EQ(app->shown().image->width, 40);
  EXPECT_TRUE(app->smoothUpsampling());
  // Nearest filtering would repeat each rendered pixel over 4x4 window pixels; linear filtering makes
  // most horizontally neighbouring window pixels inside a block differ.
  size_t steps = 0, pairs = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x + 1 < 160; ++x) {
      if ((x + 1) % 4 == 0) continue;  // block edges differ under either filter
      const uint8_t* a = &image.rgba[(size_t(y) * 160 + size_t(x)) * 4];
      ++pairs;
      steps += a[0] != a[4] || a[1] != a[5] || a[2] != a[6];
    }
  EXPECT_GT(double(steps) / double(pairs), 0.3);
  expectMatchesBaseline(image, "budget_reduced_preview.png");
}

// The UI loop sleeps when nothing changes: once the still is on screen and no input is pending,
// wantsRedraw() is false (runWindow then waits in glfwWaitEventsTimeout); an event or the autopilot
// makes it draw again.
TEST(ViewerIdle, NoRedrawWhenNothingChanges) {
  std::unique_ptr<ViewerApp> app;
  take(smallWindow(ViewMode::Auto), &app);
  double t = 10.0;
  for (int i = 0; i < 5; ++i, t += 0.1) app->frame(t, 160, 120);  // let ImGui settle after the run
  EXPECT_TRUE(app->settled(t));
  EXPECT_FALSE(app->wantsRedraw(t));
  EXPECT_FALSE(app->wantsRedraw(t + 100.0));  // nor later: there is no timer running
  // Nor would a frame present anything: ImGui's output is the one presented last.
  app->notePresented(t, 160, 120);
  app->frame(t + 1.0, 160, 120);
  EXPECT_FALSE(app->presentDue());
  InputEvent move;
  move.type = EventType::MouseMove;
  move.x = 50;
  move.y = 50;
  app->pushEvent(move);
  EXPECT_TRUE(app->wantsRedraw(t));
  for (int i = 0; i < 5; ++i, t += 0.1) app->frame(t, 160, 120);
  EXPECT_FALSE(app->wantsRedraw(t));
  InputEvent space;
  space.type = EventType::KeyDown;
  space.key = keys::Space;
  app->pushEvent(space);
  app->frame(t, 160, 120);
  t += 0.1;
  EXPECT_TRUE(app->autopilot().playing());
  EXPECT_TRUE(app->wantsRedraw(t));
}

// Auto mode casts the still at once unless queued input could still change the image: a queued
// release only ends a motion, anything else may start one.
TEST(InputRouting, OnlyReleasesCannotChangeTheImage) {
  InputRouter router;
  EXPECT_FALSE(router.pendingMayChange());
  InputEvent up;
  up.type = EventType::KeyUp;
  up.key = keys::Space;
  router.push(up);
  InputEvent release;
  release.type = EventType::MouseUp;
  router.push(release);
  EXPECT_TRUE(router.pending());
  EXPECT_FALSE(router.pendingMayChange());
  InputEvent move;
  move.type = EventType::MouseMove;
  router.push(move);
  EXPECT_TRUE(router.pendingMayChange());
}

// Flying time starts with the frame that applied the input, not with the frame before it: the window
// loop sleeps while nothing changes, so that frame's dt is the sleep (here 2 s), which counted as
// flying (and halved the reported pictures per second) and moved the camera by 2 s of flight.
TEST(ViewerReport, FlyingTimeExcludesTheSleepBeforeTheFlight) {
  std::unique_ptr<ViewerApp> app;
  take(smallWindow(ViewMode::Auto), &app);
  double t = 10.0;
  for (int i = 0; i < 5; ++i, t += 0.1) app->frame(t, 160, 120);
  ASSERT_TRUE(app->settled(t));
  const double flyingBefore =
      std::accumulate(app->report().flyingFrameS.begin(), app->report().flyingFrameS.end(), 0.0);
  t += 2.0;  // the loop slept
  InputEvent space;
  space.type = EventType::KeyDown;
  space.key = keys::Space;
  app->pushEvent(space);
  const glm::dvec3 before = app->pose().position;
  app->frame(t, 160, 120);  // applies the press: dt is the 2 s sleep
  t += 0.05;
  ASSERT_TRUE(app->autopilot().playing());
  // Nor does the camera jump by the sleep: it moves at most kMaxMotionStepS of flight.
  EXPECT_LE(glm::length(app->pose().position - before),
            app->autopilot().settings.speedMmPerS * ViewerApp::kMaxMotionStepS + 1e-6);
  for (int i = 0; i < 9; ++i, t += 0.05) app->frame(t, 160, 120);  // 0.45 s more of autopilot
  const std::vector<double>& frames = app->report().flyingFrameS;
  const double flying = std::accumulate(frames.begin(), frames.end(), 0.0) - flyingBefore;
  EXPECT_GT(flying, 0.35);
  EXPECT_LT(flying, 0.5);  // 2.45 s when the sleep counted
}

}  // namespace
}  // namespace corridor::ui

namespace corridor::ui {
namespace {

// The window's cached panel (drawn into a texture, then put over the frame) looks like the panel
// drawn straight into the frame, up to 8-bit rounding of the premultiplied texture.
TEST(ViewerScreenshot, CachedPanelMatchesThePanelDrawnDirectly) {
  const int w = 320, h = 240;
  ViewerConfig config;
  config.synchronous = true;
  config.freezeTimings = true;
  ViewerApp app(colonScene(), config);
  OffscreenContext context(w, h);
  FramePresenter presenter(OffscreenContext::procLookup());
  for (int i = 0; i < 4; ++i) app.frame(i / 30.0, w, h);  // the still on screen, the panel laid out
  FramePresenter::Screen screen;
  screen.image = app.shown().image.get();
  screen.serial = app.shown().serial;
  ASSERT_TRUE(screen.image);
  std::vector<uint8_t> direct, cached;
  presenter.draw(screen, w, h, true);
  presenter.readPixels(w, h, direct);
  screen.cachePanel = true;
  screen.panelSerial = 1;
  presenter.draw(screen, w, h, true);
  presenter.readPixels(w, h, cached);
  ASSERT_EQ(direct.size(), cached.size());
  size_t differing = 0, panelPixels = 0;
  int worst = 0;
  for (size_t p = 0; p < direct.size(); p += 4) {
    int d = 0;
    for (size_t c = 0; c < 3; ++c) d = std::max(d, std::abs(int(direct[p + c]) - int(cached[p + c])));
    worst = std::max(worst, d);
    if (d > 2) ++differing;
    if ((p / 4) % size_t(w) < 100) ++panelPixels;
  }
  EXPECT_LE(worst, 3) << "largest channel difference";
  EXPECT_LE(double(differing), 0.002 * double(panelPixels)) << differing << " pixels differ by more than 2";
  // A second draw with the same serial reuses the texture: the same picture.
  std::vector<uint8_t> again;
  presenter.draw(screen, w, h, true);
  presenter.readPixels(w, h, again);
  EXPECT_EQ(again, cached);
}

}  // namespace
}  // namespace corridor::ui

namespace corridor::ui {
namespace {

// While a progressive still is being cast, the window presents its tiles at most once per
// stillTilePresentIntervalS (the first tiles 0.1 s after the last present) and nothing in between, not
// even the label's tile count or the key that stopped the flight: each present's CPU is taken from the
// tiles being cast. The complete still is presented at once. The viewer runs on an injected clock that
// advances kClockStepS per UI frame while the loop sleeps 5 ms of real time between frames: the viewer
// sees the still cast at least ten times slower than it is, so on any machine the cast spans several
// present intervals and the test always checks them (a real-clock run skipped when the still took
// under 0.2 s).
TEST(ViewerStill, TilesArePresentedAtMostOncePerIntervalWhileTheStillIsCast) {
  const int w = 1024, h = 768;
  ViewerConfig config;
  config.mode = ViewMode::Basic;  // every step sampled: a still slow enough to arrive in parts
  config.freezeTimings = true;
  config.render.threads = 1;
  config.render.tileSize = 16;
  config.movingScale = 0.125;
  config.stillTilePresentIntervalS = 0.25;
  ViewerApp app(colonScene(), config);
  OffscreenContext context(w, h);
  FramePresenter presenter(OffscreenContext::procLookup());
  constexpr double kClockStepS = 0.05;  // viewer seconds per UI frame (each at least 5 ms of real time)
  int framesRun = 0;
  auto now = [&] { return framesRun * kClockStepS; };
  const auto start = std::chrono::steady_clock::now();
  auto realS = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  auto press = [&](int key) {
    InputEvent e;
    e.type = EventType::KeyDown;
    e.key = key;
    app.pushEvent(e);
    e.type = EventType::KeyUp;
    app.pushEvent(e);
  };
  double lastPresentS = -1;
  std::vector<double> tilePresentGapsS;  // presents of new tiles: time since the present before
  bool firstTileGap = true;
  double firstTileGapS = -1;
  auto step = [&] {
    const double t = now();
    const uint64_t serialBefore = app.shown().serial;
    app.frame(t, w, h);
    if (app.presentDue()) {
      // A present for new tiles (not for a new picture, which is presented at once).
      const bool tilePresent =
          app.showTiles() && !app.tiles().tiles.empty() && app.shown().serial == serialBefore;
      if (tilePresent && lastPresentS >= 0) {
        (firstTileGap ? firstTileGapS : tilePresentGapsS.emplace_back()) = t - lastPresentS;
        firstTileGap = false;
      }
      presenter.draw(FramePresenter::Screen{.image = app.shown().image.get(),
                                            .serial = app.shown().serial,
                                            .tiles = &app.tiles(),
                                            .showTiles = app.showTiles()},
                     w, h, true);
      app.notePresented(t, w, h);
      lastPresentS = t;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ++framesRun;
  };
  while (now() < 0.3) step();  // the first picture (and part of a still)
  press(keys::Space);
  const double flightEndS = now() + 0.4;
  while (now() < flightEndS) step();
  press(keys::Space);        // stop: the still is cast at once
  tilePresentGapsS.clear();  // only this still's presents (the first picture's still came before)
  firstTileGap = true;
  firstTileGapS = -1;
  while (app.report().stopToSharpS.empty() && realS() < 120.0) step();
  ASSERT_EQ(app.report().stopToSharpS.size(), 1u) << "the still did not complete in 120 s";
  const double castS = app.report().stillRequestToSharpS.front();
  // Four UI frames at least (20 ms of real time: 1024x768 cast on one thread in basic mode takes longer
  // on any machine), so the first tiles are due before the still completes.
  ASSERT_GE(castS, 4 * kClockStepS - 1e-9) << "the still took only " << castS / kClockStepS << " UI frames";
  std::printf(
      "still cast over %.2f s of the viewer's clock (whole run %.2f s real): first tiles %.2f s after a "
      "present, "
      "%zu tile presents after them\n",
      castS, realS(), firstTileGapS, tilePresentGapsS.size());
  EXPECT_GE(firstTileGapS, 0.1 - 1e-9) << "the first tiles came " << firstTileGapS << " s after a present";
  for (double gap : tilePresentGapsS)
    EXPECT_GE(gap, 0.25 - 1e-9) << "tiles presented again after " << gap << " s";
  // The still showed progressively: tiles reached the window before it was complete, no more often
  // than the interval allows.
  EXPECT_GE(firstTileGapS, 0.0) << "no tile present in a " << castS << " s still";
  EXPECT_LE(double(tilePresentGapsS.size()), castS / 0.25 + 1.0);
}

}  // namespace
}  // namespace corridor::ui

namespace corridor::ui {
namespace {

// The window loop of runWindow without the window: it sleeps while wantsRedraw() is false, for
// idleTimeoutS() or until the render worker wakes it (setWake), and draws a frame otherwise. A still
// started by a stop completes with no further input: no event, no timer other than the loop's own.
struct SleepingLoop {
  ViewerApp& app;
  int w, h;
  std::mutex mutex;
  std::condition_variable woken;
  bool wake = false;
  OffscreenContext context;
  FramePresenter presenter;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  explicit SleepingLoop(ViewerApp& a, int width, int height)
      : app(a), w(width), h(height), context(width, height), presenter(OffscreenContext::procLookup()) {
    app.setWake([this] {
      std::lock_guard lock(mutex);
      wake = true;
      woken.notify_all();
    });
  }
  ~SleepingLoop() { app.setWake({}); }
  double now() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  // Runs the loop until done() or untilS; returns whether done() came true.
  template <class Done>
  bool runUntil(Done done, double untilS) {
    while (now() < untilS) {
      if (done()) return true;
      const double t = now();
      if (!app.wantsRedraw(t)) {
        std::unique_lock lock(mutex);
        woken.wait_for(lock, std::chrono::duration<double>(std::min(app.idleTimeoutS(t), untilS - t)),
                       [this] { return wake; });
        wake = false;
        continue;
      }
      app.frame(t, w, h);
      if (app.presentDue()) {
        presenter.draw(FramePresenter::Screen{.image = app.shown().image.get(),
                                              .serial = app.shown().serial,
                                              .tiles = &app.tiles(),
                                              .showTiles = app.showTiles()},
                       w, h, true);
        app.notePresented(t, w, h);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // the window's frame pacing
    }
    return done();
  }
};

TEST(ViewerStill, AStillCompletesWithNoFurtherInputOnTheSleepingLoop) {
  ViewerConfig config;
  config.mode = ViewMode::Auto;
  config.freezeTimings = true;
  config.showPanel = false;
  config.render.threads = 2;  // tiles finish out of order
  config.render.tileSize = 16;
  config.movingScale = 0.25;
  ViewerApp app(colonScene(), config);
  SleepingLoop loop(app, 320, 240);
  auto key = [&](EventType type, int k) {
    InputEvent e;
    e.type = type;
    e.key = k;
    app.pushEvent(e);
  };
  ASSERT_TRUE(loop.runUntil([&] { return app.shown().image != nullptr; }, 30.0));
  for (int stop = 0; stop < 6; ++stop) {
    key(EventType::KeyDown, 'W');
    const double flightEndS = loop.now() + 0.15 + 0.05 * stop;
    loop.runUntil([] { return false; }, flightEndS);
    key(EventType::KeyUp, 'W');
    const size_t before = app.report().stopToSharpS.size();
    // Nothing more happens: only the worker's wake-ups and the loop's timeouts drive it.
    const double stopS = loop.now();
    ASSERT_TRUE(loop.runUntil([&] { return app.report().stopToSharpS.size() > before; }, stopS + 20.0))
        << "stop " << stop << ": the still did not complete in 20 s without input (" << app.tiles().tilesDone
        << "/" << app.tiles().tilesTotal << " tiles)";
    EXPECT_TRUE(app.settled(loop.now()));
  }
}

}  // namespace
}  // namespace corridor::ui

namespace corridor::ui {
namespace {

// The flight quality measure upsamples a flight picture as the window does: asShownInView equals what
// FramePresenter draws (GL_LINEAR for reduced flight frames, GL_NEAREST otherwise, letterboxed in the
// window's clear colour) within llvmpipe's 8-bit filter weights.
TEST(FlightQuality, PicturesAreUpsampledAsTheWindowDrawsThem) {
  const int w = 160, h = 120;
  ImGui::CreateContext();  // the presenter initialises ImGui's GL backend
  ImGui::GetIO().DisplaySize = ImVec2(float(w), float(h));
  OffscreenContext context(w, h);
  auto presenter = std::make_unique<FramePresenter>(OffscreenContext::procLookup());
  for (const auto& [pw, ph] : {std::pair{40, 30}, std::pair{37, 31}, std::pair{160, 120}})
    for (int variant = 0; variant < 3; ++variant) {
      const bool smooth = variant != 1;
      const bool placedAsView = variant == 2;  // a reduced flight frame fills the still's rectangle
      Image picture;
      picture.resize(pw, ph);
      for (int y = 0; y < ph; ++y)
        for (int x = 0; x < pw; ++x) {
          uint8_t* p = &picture.rgba[(size_t(y) * size_t(pw) + size_t(x)) * 4];
          p[0] = uint8_t((x * 53 + y * 17) % 256);
          p[1] = uint8_t((x * x + 3 * y) % 256);
          p[2] = uint8_t(((x / 3 + y / 2) % 2) * 200 + 20);
          p[3] = 255;
        }
      static uint64_t serial = 0;
      presenter->draw(FramePresenter::Screen{.image = &picture,
                                             .serial = ++serial,
                                             .smooth = smooth,
                                             .placeW = placedAsView ? w : 0,
                                             .placeH = placedAsView ? h : 0},
                      w, h, false);
      std::vector<uint8_t> drawn;
      presenter->readPixels(w, h, drawn);
      const Image expected =
          placedAsView ? asShownInView(picture, w, h, smooth, w, h) : asShownInView(picture, w, h, smooth);
      int worst = 0;
      for (size_t i = 0; i < drawn.size(); ++i)
        if (i % 4 != 3) worst = std::max(worst, std::abs(int(drawn[i]) - int(expected.rgba[i])));
      EXPECT_LE(worst, 2) << pw << "x" << ph << (smooth ? " linear" : " nearest")
                          << (placedAsView ? " filling" : "");
    }
  presenter.reset();
  ImGui::DestroyContext();
}

}  // namespace
}  // namespace corridor::ui
