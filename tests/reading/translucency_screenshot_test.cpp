// The translucency view in the reading layout, drawn through OSMesa: on the built-in phantom with the
// camera facing its 8 mm polyp, a click picks the polyp and T colours the wall around it by what lies
// behind it; compared with tests/reading/baselines/reading_translucency.png (CORRIDOR_UPDATE_BASELINES=1
// rewrites it) and with the same run without T.
#include <gtest/gtest.h>

#include <algorithm>
#include <glm/geometric.hpp>
#include <memory>

#include "baseline_compare.h"
#include "io/scene/phantom_colon.h"
#include "reading_test_config.h"
#include "small_colon_scene.h"
#include "ui/viewer_app.h"
#include "ui/viewer_run.h"

namespace corridor::ui {
namespace {

struct PolypScene {
  ViewerScene scene;
  Polyp polyp;
};

// The small colon with the camera on the centerline point nearest its 8 mm polyp, looking at it.
const PolypScene& polypScene() {
  static const PolypScene s = [] {
    PolypScene r;
    r.scene = makeSmallColonScene();
    ColonPhantomOptions o;
    o.dims = {125, 75, 100};  // the same phantom, for its polyps
    const ColonPhantom ph = makeColonPhantom(o);
    for (const Polyp& p : ph.polyps)
      if (p.diameterMm == 8) r.polyp = p;
    glm::dvec3 eye = r.scene.path[0];
    for (const glm::dvec3& c : r.scene.path)
      if (glm::length(c - r.polyp.centre) < glm::length(eye - r.polyp.centre)) eye = c;
    r.scene.startCamera = Camera::lookAt(eye, r.polyp.centre, {0, 0, 1});
    return r;
  }();
  return s;
}

std::unique_ptr<ViewerApp> run(const std::string& script, Rgba8Image& image) {
  RunOptions r;
  r.windowWidth = 720;
  r.windowHeight = 420;
  r.script = parseEventScript(script);
  auto app = std::make_unique<ViewerApp>(polypScene().scene, readingConfig());
  image = runOffscreen(*app, r);
  return app;
}

TEST(ReadingScreenshot, TranslucencyViewColoursThePolypAsSoftTissue) {
  ASSERT_EQ(polypScene().polyp.diameterMm, 8);
  // The 3-D view spans x 270..510 of the 720x420 window: its centre is the polyp.
  const std::string pick = "0.1 mouse_move 390 210\n0.2 click\n";
  Rgba8Image image, plain;
  auto app = run(pick + "0.4 key_press T\n", image);
  ASSERT_TRUE(app->reading()->picked());
  EXPECT_TRUE(app->reading()->translucencyOn());
  EXPECT_LT(glm::length(*app->reading()->picked() - polypScene().polyp.centre), 4.0 + 1.5);
  const WindowRect area = app->viewArea();
  const double radiusMm = app->reading()->translucencySettings().radiusMm;
  EXPECT_EQ(radiusMm, 10.0);
  app.reset();  // one ViewerApp (ImGui context) at a time
  run(pick, plain);
  ASSERT_EQ(image.rgba.size(), plain.rgba.size());
  // In the 3-D view: the polyp's middle reddened (soft tissue behind it), and the view coloured
  // around it but not all over.
  auto px = [&](const Rgba8Image& im, int x, int y) {
    return &im.rgba[(size_t(y) * size_t(im.width) + size_t(x)) * 4];
  };
  const uint8_t* centre = px(image, area.x + area.width / 2 + 3, area.y + area.height / 2 + 3);
  const uint8_t* centrePlain = px(plain, area.x + area.width / 2 + 3, area.y + area.height / 2 + 3);
  EXPECT_GT(int(centre[0]) - int(centre[2]), int(centrePlain[0]) - int(centrePlain[2]) + 40);
  size_t differing = 0;
  for (int y = area.y; y < area.y + area.height; ++y)
    for (int x = area.x; x < area.x + area.width; ++x) {
      const uint8_t *a = px(image, x, y), *b = px(plain, x, y);
      differing += a[0] != b[0] || a[1] != b[1] || a[2] != b[2];
    }
  const size_t viewPixels = size_t(area.width) * size_t(area.height);
  EXPECT_GT(differing, viewPixels / 20);
  EXPECT_LT(differing, viewPixels * 3 / 4);
  EXPECT_MATCHES_BASELINE(image, std::string(CORRIDOR_READING_BASELINES) + "/reading_translucency.png",
                          test::screenshotTolerance());
}

TEST(ReadingScreenshot, TranslucencyTurnsOffAgainOnTheSamePicture) {
  // T twice with the camera still: the picture on screen is redone each time, without a new render,
  // and ends as it was before (the 3-D view as in a run without T).
  const std::string pick = "0.1 mouse_move 390 210\n0.2 click\n";
  Rgba8Image twice, plain;
  auto app = run(pick + "0.4 key_press T\n0.6 key_press T\n", twice);
  EXPECT_FALSE(app->reading()->translucencyOn());
  const WindowRect area = app->viewArea();
  app.reset();
  run(pick, plain);
  ASSERT_EQ(twice.rgba.size(), plain.rgba.size());
  for (int y = area.y; y < area.y + area.height; ++y)
    for (int x = area.x; x < area.x + area.width; ++x) {
      const size_t p = (size_t(y) * size_t(twice.width) + size_t(x)) * 4;
      ASSERT_TRUE(std::equal(&twice.rgba[p], &twice.rgba[p + 3], &plain.rgba[p]))
          << "pixel " << x << ", " << y;
    }
}

}  // namespace
}  // namespace corridor::ui
