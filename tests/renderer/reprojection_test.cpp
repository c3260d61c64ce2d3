// Reprojection of the previous flight picture (renderer/reprojection.h) against full casting on random
// flights through the colon phantom: most pixels are reused, no pixel is older than the bound, the pictures
// stay close to full casting, the pixel mask casts exactly the marked pixels ray for ray, and exact frames
// are untouched by it.
#include "renderer/reprojection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <random>

#include "io/scene/phantom_colon.h"
#include "renderer/image_metrics.h"
#include "test_scenes.h"

namespace corridor::test {
namespace {

struct Reprojection : ::testing::Test {
  static std::shared_ptr<ColonPhantom> phantom;
  static void SetUpTestSuite() {
    ColonPhantomOptions o;
    o.dims = {125, 75, 100};
    phantom = std::make_shared<ColonPhantom>(makeColonPhantom(o));
  }
  // A flight of `pictures` cameras from a random centerline point: forward along the path at
  // stepMm per picture, the view turning a little each picture.
  static std::vector<Camera> randomFlight(std::mt19937& rng, int pictures, double stepMm) {
    const auto& path = phantom->centerline;
    std::uniform_int_distribution<size_t> at(0, path.size() - 12);
    std::normal_distribution<double> turn(0.0, 0.02);
    const size_t i = at(rng);
    glm::dvec3 eye = path[i];
    glm::dvec3 dir = glm::normalize(path[i + 8] - path[i]);
    std::vector<Camera> cameras;
    for (int k = 0; k < pictures; ++k) {
      cameras.push_back(perspectiveLookAt(eye, eye + dir));
      eye += dir * stepMm;
      dir = glm::normalize(dir + glm::dvec3(turn(rng), turn(rng), turn(rng)));
    }
    return cameras;
  }
  static Renderer& renderer() {
    static Renderer* r = [] {
      auto* x = new Renderer;  // shared by the suite's tests, never freed
      x->setVolume(std::make_shared<Volume>(phantom->volume));
      x->setTransferFunction(TransferFunction::colonoscopyPreset());
      return x;
    }();
    return *r;
  }
};
std::shared_ptr<ColonPhantom> Reprojection::phantom;

bool sameDepth(float a, float b) {
  return a == b || (std::isinf(a) && std::isinf(b));
}

TEST_F(Reprojection, FlightPicturesReuseMostPixelsWithinTheAgeBoundAndStayCloseToFullCasting) {
  Renderer& r = renderer();
  std::mt19937 rng(11);
  ReprojectionSettings reproject;
  for (int flight = 0; flight < 4; ++flight) {
    ReprojectionHistory history;
    const std::vector<Camera> cameras = randomFlight(rng, 9, 0.6);
    double worstPsnr = 1e9, reusedSum = 0, measuredMse = 0, trueMse = 0;
    for (size_t k = 0; k < cameras.size(); ++k) {
      RenderSettings s;
      s.mode = RenderMode::Preview;
      s.width = 112;
      s.height = 80;
      Image full, picture;
      FrameStats fullStats;
      ASSERT_TRUE(r.render(cameras[k], s, full, fullStats));
      ReprojectionStats stats;
      ASSERT_TRUE(renderReprojected(r, cameras[k], s, reproject, history, picture, stats));
      ASSERT_EQ(picture.width, s.width);
      ASSERT_EQ(picture.height, s.height);
      EXPECT_EQ(stats.full, k == 0) << "flight " << flight << " picture " << k;
      // Every pixel is counted once; the rays cast are the pixels not reused.
      EXPECT_EQ(stats.reused + stats.invalid + stats.aged + stats.refreshed, stats.pixels);
      EXPECT_EQ(stats.cast.raysCast, uint64_t(stats.pixels - stats.reused));
      ASSERT_EQ(history.age.size(), picture.pixelCount());
      int reusedAged = 0;
      for (uint8_t a : history.age) {
        EXPECT_LE(int(a), reproject.maxAge);
        reusedAged += a > 0;
      }
      EXPECT_EQ(reusedAged, stats.reused);
      const ImageError e = compareImages(picture, full);
      worstPsnr = std::min(worstPsnr, e.psnrDb);
      if (k > 0) {
        reusedSum += stats.reusedShare();
        EXPECT_GT(stats.checked, 0u);
        measuredMse += stats.measuredReuseMse();
        // The true error of the reused pixels against full casting of the same picture.
        double se = 0;
        for (size_t i = 0; i < history.age.size(); ++i)
          if (history.age[i] > 0)
            for (int c = 0; c < 3; ++c) {
              const double d = double(picture.rgba[i * 4 + size_t(c)]) - double(full.rgba[i * 4 + size_t(c)]);
              se += d * d;
            }
        trueMse += se / (3.0 * double(std::max(1, stats.reused)));
      }
    }
    // The documented bound (docs/flight_quality.md): above 30 dB against full casting on every picture
    // of this small phantom (a lumen of about 10 mm, 0.6 mm a picture, pictures of 112 x 80), and most
    // pixels reused on a smooth forward flight.
    EXPECT_GT(worstPsnr, 30.0) << "flight " << flight;
    // The error measured on the refreshed pixels (what the frame budget weighs) is the reused pixels' own,
    // within a factor of two.
    EXPECT_GT(measuredMse, 0.5 * trueMse) << "flight " << flight;
    EXPECT_LT(measuredMse, 2.0 * trueMse) << "flight " << flight;
    EXPECT_GT(reusedSum / double(cameras.size() - 1), 0.5) << "flight " << flight;
  }
}

TEST_F(Reprojection, AJumpOrAnotherModeCastsThePictureInFull) {
  Renderer& r = renderer();
  std::mt19937 rng(5);
  ReprojectionHistory history;
  RenderSettings s;
  s.width = 96;
  s.height = 64;
  const std::vector<Camera> a = randomFlight(rng, 2, 0.5);
  ReprojectionStats stats;
  Image picture;
  ASSERT_TRUE(renderReprojected(r, a[0], s, {}, history, picture, stats));
  EXPECT_TRUE(stats.full);
  ASSERT_TRUE(renderReprojected(r, a[1], s, {}, history, picture, stats));
  EXPECT_FALSE(stats.full);
  // Looking back the way it came: almost nothing of the last picture is in view.
  Camera back = a[1];
  back.forward = -back.forward;
  ASSERT_TRUE(renderReprojected(r, back, s, {}, history, picture, stats));
  EXPECT_TRUE(stats.full);
  // Exact is defined ray by ray: cast in full, equal to render() bit for bit.
  RenderSettings exact = s;
  exact.mode = RenderMode::Exact;
  Image fullExact;
  FrameStats fs;
  ASSERT_TRUE(r.render(back, exact, fullExact, fs));
  ASSERT_TRUE(renderReprojected(r, back, exact, {}, history, picture, stats));
  EXPECT_TRUE(stats.full);
  EXPECT_EQ(picture.rgba, fullExact.rgba);
  for (size_t i = 0; i < picture.depth.size(); ++i)
    ASSERT_TRUE(sameDepth(picture.depth[i], fullExact.depth[i]));
}

TEST_F(Reprojection, APixelMaskCastsExactlyTheMarkedPixelsRayForRay) {
  Renderer& r = renderer();
  std::mt19937 rng(3);
  const Camera camera = randomFlight(rng, 1, 0.5)[0];
  for (RenderMode mode : {RenderMode::Exact, RenderMode::Basic}) {
    RenderSettings s;
    s.mode = mode;
    s.width = 100;
    s.height = 70;
    Image full;
    FrameStats fs;
    ASSERT_TRUE(r.render(camera, s, full, fs));
    std::vector<uint8_t> mask(full.pixelCount());
    std::bernoulli_distribution mark(0.3);
    for (auto& m : mask) m = mark(rng);
    Image masked;
    masked.resize(s.width, s.height);
    std::fill(masked.rgba.begin(), masked.rgba.end(), uint8_t(7));
    RenderControl control;
    control.pixelMask = &mask;
    FrameStats ms;
    ASSERT_TRUE(r.render(camera, s, masked, ms, nullptr, control));
    EXPECT_EQ(ms.raysCast, uint64_t(std::count(mask.begin(), mask.end(), uint8_t(1))));
    for (size_t i = 0; i < mask.size(); ++i) {
      if (mask[i]) {
        for (int c = 0; c < 4; ++c) ASSERT_EQ(masked.rgba[i * 4 + size_t(c)], full.rgba[i * 4 + size_t(c)]);
        ASSERT_TRUE(sameDepth(masked.depth[i], full.depth[i]));
      } else {
        for (int c = 0; c < 4; ++c) ASSERT_EQ(masked.rgba[i * 4 + size_t(c)], 7);
        ASSERT_TRUE(std::isinf(masked.depth[i]));
      }
    }
  }
}

}  // namespace
}  // namespace corridor::test
