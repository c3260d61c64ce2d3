// Exact mode and the oracle must reproduce basic casting bit for bit; images must not depend on the
// thread count.
#include <gtest/gtest.h>

#include "io/scene/phantom_colon.h"
#include "renderer/image_metrics.h"
#include "test_scenes.h"

namespace corridor::test {
namespace {

void expectIdentical(const Image& a, const Image& b, const std::string& what) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  size_t diff = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) diff += a.rgba[i] != b.rgba[i];
  EXPECT_EQ(diff, 0u) << what << ": " << diff << " bytes differ";
  for (size_t i = 0; i < a.depth.size(); ++i)
    if (!(a.depth[i] == b.depth[i] || (std::isinf(a.depth[i]) && std::isinf(b.depth[i])))) {
      ADD_FAILURE() << what << ": depth differs at pixel " << i;
      break;
    }
}

struct PhantomFixture : ::testing::Test {
  static std::shared_ptr<ColonPhantom> phantom;
  static void SetUpTestSuite() {
    ColonPhantomOptions o;
    o.dims = {125, 75, 100};
    phantom = std::make_shared<ColonPhantom>(makeColonPhantom(o));
  }
};
std::shared_ptr<ColonPhantom> PhantomFixture::phantom;

TEST_F(PhantomFixture, ExactEqualsBasicAlongTheCenterline) {
  Renderer r;
  r.setVolume(std::make_shared<Volume>(phantom->volume));
  r.setTransferFunction(TransferFunction::colonoscopyPreset());
  const auto& path = phantom->centerline;
  int nonBlack = 0;
  for (size_t i = 0; i + 6 < path.size(); i += path.size() / 7) {
    for (bool shade : {true, false}) {
      Camera persp = perspectiveLookAt(path[i], path[i + 5]);
      Image basic = renderWith(r, persp, RenderMode::Basic, 96, 80, shade);
      expectIdentical(renderWith(r, persp, RenderMode::Exact, 96, 80, shade), basic, "perspective exact");
      expectIdentical(renderWith(r, persp, RenderMode::Oracle, 96, 80, shade, 0, nullptr, &basic), basic,
                      "oracle");
      Camera par = parallelLookAt(path[i], path[i + 5], 30.0);
      expectIdentical(renderWith(r, par, RenderMode::Exact, 64, 64, shade),
                      renderWith(r, par, RenderMode::Basic, 64, 64, shade), "parallel exact");
      for (size_t p = 0; p < basic.pixelCount(); ++p) nonBlack += basic.rgba[p * 4] > 20;
    }
  }
  EXPECT_GT(nonBlack, 1000) << "the views should show the colon wall";
}

TEST_F(PhantomFixture, OutsideViewOfTheWholeVolume) {
  Renderer r;
  r.setVolume(std::make_shared<Volume>(phantom->volume));
  // Air clear and the body surface visible: rays cross large empty regions outside the body.
  r.setTransferFunction(
      TransferFunction({{-1024, 0, 0, 0, 0}, {-600, 0, 1, 1, 1}, {-300, 0.8, 1, 0.9, 0.8}}));
  Camera c = perspectiveLookAt({87, -250, 100}, {87, 52, 100}, 40);
  expectIdentical(renderWith(r, c, RenderMode::Exact, 80, 80), renderWith(r, c, RenderMode::Basic, 80, 80),
                  "outside view");
}

TEST(ExactMode, RandomVolumesAndTransferFunctions) {
  std::mt19937 rng(7);
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    auto vol = makeRandomBlobs(seed, {24 + int(seed) * 3, 20, 18 + int(seed)}, {1.0, 0.8 + 0.1 * seed, 1.3});
    std::uniform_real_distribution<double> hu(-900, 0), op(0.05, 1.0), u(0, 1);
    double lo = hu(rng);
    TransferFunction tf({{lo, 0, u(rng), u(rng), u(rng)},
                         {lo + 50 + 300 * u(rng), op(rng), u(rng), u(rng), u(rng)},
                         {200, op(rng), u(rng), u(rng), u(rng)}});
    Renderer r;
    r.setVolume(vol);
    r.setTransferFunction(tf);
    glm::dvec3 centre = vol->worldOf(glm::dvec3(vol->dims) * 0.5);
    std::uniform_real_distribution<double> dir(-1, 1);
    for (int view = 0; view < 4; ++view) {
      glm::dvec3 d(dir(rng), dir(rng), dir(rng));
      glm::dvec3 eye = view % 2 ? centre + d * 60.0 : centre + d * 5.0;  // outside, then inside
      Camera c = perspectiveLookAt(eye, centre + glm::dvec3(dir(rng), dir(rng), dir(rng)), 70);
      expectIdentical(renderWith(r, c, RenderMode::Exact, 48, 40),
                      renderWith(r, c, RenderMode::Basic, 48, 40),
                      "random volume seed " + std::to_string(seed));
    }
  }
}

TEST_F(PhantomFixture, ImagesDoNotDependOnThreadCount) {
  Renderer r;
  r.setVolume(std::make_shared<Volume>(phantom->volume));
  r.setTransferFunction(TransferFunction::colonoscopyPreset());
  const auto& path = phantom->centerline;
  Camera c = perspectiveLookAt(path[20], path[26]);
  for (RenderMode mode : {RenderMode::Basic, RenderMode::Exact, RenderMode::Preview}) {
    Image one = renderWith(r, c, mode, 150, 130, true, 1);
    expectIdentical(renderWith(r, c, mode, 150, 130, true, 2), one,
                    std::string(toString(mode)) + " 2 threads");
    expectIdentical(renderWith(r, c, mode, 150, 130, true, 3), one,
                    std::string(toString(mode)) + " 3 threads");
  }
  Image a = renderWith(r, c, RenderMode::Preview, 150, 130),
        b = renderWith(r, c, RenderMode::Preview, 150, 130);
  expectIdentical(a, b, "repeated preview");
}

TEST_F(PhantomFixture, PreviewIsCloseToBasicOnThePhantom) {
  Renderer r;
  r.setVolume(std::make_shared<Volume>(phantom->volume));
  r.setTransferFunction(TransferFunction::colonoscopyPreset());
  const auto& path = phantom->centerline;
  for (size_t i = 10; i + 6 < path.size(); i += path.size() / 5) {
    Camera c = perspectiveLookAt(path[i], path[i + 5]);
    FrameStats stats;
    Image preview = renderWith(r, c, RenderMode::Preview, 128, 128, true, 0, &stats);
    ImageError e = compareImages(preview, renderWith(r, c, RenderMode::Basic, 128, 128));
    EXPECT_GT(e.psnrDb, 30.0) << "view " << i;
    EXPECT_LT(e.pixelsDifferingPct, 10.0) << "view " << i;
    EXPECT_LT(stats.spaceTraversalShare(), 0.5) << "the corridor should spare most rays the search";
    EXPECT_GT(stats.cellsProjected, 0u);
  }
}

}  // namespace
}  // namespace corridor::test
