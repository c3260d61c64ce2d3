// Wall coverage on a straight synthetic tube: wall area against the analytic surface, one-way and
// two-way autopilot flights, unseen patches and the next unseen view, the tint mask, save/restore.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <memory>
#include <tuple>

#include "ui/reading/coverage_flight.h"
#include "ui/reading/wall_coverage.h"

namespace corridor::reading {
namespace {

// Air tube of radius 10 mm along z from z = 5 to z = 115 mm (flat ends) in 40 HU tissue, 1 mm voxels,
// a one-voxel partial-volume edge; the centerline runs along its axis 10 mm short of either end.
constexpr double kRadius = 10, kTubeStart = 5, kTubeEnd = 115;
struct Tube {
  std::shared_ptr<Volume> volume = std::make_shared<Volume>();
  Renderer renderer;
  std::vector<glm::dvec3> path;
  Tube() {
    volume->dims = {40, 40, 120};
    volume->spacing = glm::dvec3(1.0);
    volume->hu.resize(volume->voxelCount());
    for (int z = 0; z < 120; ++z)
      for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 40; ++x) {
          const double radial = std::hypot(x - 19.5, y - 19.5) - kRadius;
          const double along = std::max(kTubeStart - z, z - kTubeEnd);
          const double inside = std::clamp(0.5 - std::max(radial, along), 0.0, 1.0);
          volume->hu[volume->index(x, y, z)] = int16_t(std::lround(40 - 1040 * inside));
        }
    renderer.setVolume(volume);
    renderer.setTransferFunction(TransferFunction::colonoscopyPreset());
    renderer.prepare();
    for (double z = kTubeStart + 10; z <= kTubeEnd - 10 + 1e-9; z += 1.0) path.push_back({19.5, 19.5, z});
  }
  CoverageFlightSettings flight(bool both) const {
    CoverageFlightSettings s;
    s.fovDeg = 90;
    s.width = s.height = 64;
    s.bothDirections = both;
    s.upHint = {0, 1, 0};
    return s;
  }
};

Image renderDepth(Renderer& renderer, const Camera& camera, int size) {
  RenderSettings s;
  s.mode = RenderMode::Exact;
  s.width = s.height = size;
  s.shading = false;
  Image image;
  FrameStats stats;
  renderer.render(camera, s, image, stats);
  return image;
}

TEST(WallCoverage, WallAreaOfATubeIsItsAnalyticSurface) {
  Tube tube;
  const WallCoverage coverage(*tube.volume, tube.renderer.cells(), tube.path);
  ASSERT_GT(coverage.wallCells(), 0u);
  // The wall cells lie where the opacity starts, about half a voxel inside the nominal radius;
  // side plus the two flat ends.
  const double r = kRadius - 0.5, length = kTubeEnd - kTubeStart - 1.0;
  const double analytic = 2 * M_PI * r * length + 2 * M_PI * r * r;
  EXPECT_NEAR(coverage.wallAreaMm2(), analytic, 0.1 * analytic);
  EXPECT_EQ(coverage.seenCells(), 0u);
  EXPECT_EQ(coverage.seenShare(), 0.0);
  // The tissue outside the tube is not wall: no lumen reaches it.
  EXPECT_FALSE(coverage.wallCellAt({2, 2, 60}));
  EXPECT_TRUE(coverage.wallCellAt({19.5, 19.5 + kRadius, 60}));
  // Nothing seen: the whole tube is one unseen patch curving round the lumen; the view of it still
  // faces the wall near its centre from inside the tube.
  const std::vector<UnseenPatch> all = coverage.unseenPatches();
  ASSERT_EQ(all.size(), 1u);
  EXPECT_NEAR(all[0].areaMm2, coverage.wallAreaMm2(), 1e-6 * coverage.wallAreaMm2());
  const std::optional<Camera> view = coverage.nextUnseenView();
  ASSERT_TRUE(view);
  EXPECT_LT(std::hypot(view->position.x - 19.5, view->position.y - 19.5), kRadius - 2.0);
  EXPECT_GT(glm::dot(glm::normalize(all[0].centreMm - view->position), glm::normalize(view->forward)), 0.99);
}

TEST(WallCoverage, OneWayFlightWithA90DegreeViewMissesWallBothWaysSeesMore) {
  Tube oneWay, bothWays;
  WallCoverage forward(*oneWay.volume, oneWay.renderer.cells(), oneWay.path);
  const CoverageFlightResult a = flyForCoverage(oneWay.renderer, forward, oneWay.path, oneWay.flight(false));
  WallCoverage both(*bothWays.volume, bothWays.renderer.cells(), bothWays.path);
  const CoverageFlightResult b =
      flyForCoverage(bothWays.renderer, both, bothWays.path, bothWays.flight(true));
  EXPECT_LT(a.seenShare, 1.0);
  EXPECT_GT(a.seenShare, 0.5);
  EXPECT_DOUBLE_EQ(a.seenShareForward, a.seenShare);
  EXPECT_NEAR(b.seenShareForward, a.seenShare, 1e-12);  // the same forward leg
  EXPECT_GT(b.seenShare, a.seenShare + 0.05);
  EXPECT_EQ(b.framesForward, a.frames);
  EXPECT_GT(b.frames, b.framesForward + 30);
  EXPECT_NEAR(a.pathLengthMm, 90.0, 1e-9);
  EXPECT_LE(both.seenAreaMm2(), both.wallAreaMm2());

  // Flying forward never looks back at the start: the largest unseen patch is there, and the next
  // unseen view is a camera inside the tube looking at it.
  const std::vector<UnseenPatch> patches = forward.unseenPatches(3);
  ASSERT_FALSE(patches.empty());
  EXPECT_LT(patches[0].centreMm.z, kTubeStart + 20);
  for (size_t i = 1; i < patches.size(); ++i) EXPECT_GE(patches[i - 1].areaMm2, patches[i].areaMm2);
  const std::optional<Camera> next = forward.nextUnseenView();
  ASSERT_TRUE(next);
  EXPECT_LT(std::hypot(next->position.x - 19.5, next->position.y - 19.5), kRadius - 2.0);
  EXPECT_GT(next->position.z, kTubeStart + 2.0);
  EXPECT_GT(glm::dot(glm::normalize(patches[0].centreMm - next->position), glm::normalize(next->forward)),
            0.99);
}

TEST(WallCoverage, AViewingAngleLimitCountsOnlyWallSeenFaceOn) {
  Tube wide, narrow;
  WallCoverage lenient(*wide.volume, wide.renderer.cells(), wide.path, {85.0});
  WallCoverage strict(*narrow.volume, narrow.renderer.cells(), narrow.path, {30.0});
  const double shareLenient = flyForCoverage(wide.renderer, lenient, wide.path, wide.flight(false)).seenShare;
  const double shareStrict =
      flyForCoverage(narrow.renderer, strict, narrow.path, narrow.flight(false)).seenShare;
  // Looking down a tube the side wall is met at 45 degrees or more from its normal: a 30 degree limit
  // leaves only the far end cap.
  EXPECT_LT(shareStrict, 0.2);
  EXPECT_GT(shareLenient, shareStrict + 0.4);
}

TEST(WallCoverage, TintMaskMarksUnseenWallAndRecordRestoresTheSeenCells) {
  Tube tube;
  WallCoverage coverage(*tube.volume, tube.renderer.cells(), tube.path);
  flyForCoverage(tube.renderer, coverage, tube.path, tube.flight(false));
  // From the middle, looking back toward the unseen start, most hits are unseen; looking ahead,
  // over the wall the flight saw, almost none.
  Camera back = Camera::lookAt({19.5, 19.5, 60}, {19.5, 19.5, 0}, {0, 1, 0});
  Camera ahead = Camera::lookAt({19.5, 19.5, 60}, {19.5, 19.5, 120}, {0, 1, 0});
  back.verticalFovDeg = ahead.verticalFovDeg = 20;
  const Image backImage = renderDepth(tube.renderer, back, 32),
              aheadImage = renderDepth(tube.renderer, ahead, 32);
  const std::vector<uint8_t> backMask = coverage.unseenMask(CameraFrame(back, 32, 32), backImage);
  const std::vector<uint8_t> aheadMask = coverage.unseenMask(CameraFrame(ahead, 32, 32), aheadImage);
  const auto count = [](const std::vector<uint8_t>& m) { return std::count(m.begin(), m.end(), 1); };
  EXPECT_GT(count(backMask), 32 * 32 * 3 / 4);
  EXPECT_LT(count(aheadMask), 32 * 32 / 10);
  Image tinted = backImage;
  applyTint(tinted, backMask, {255, 0, 255, 128});
  size_t changed = 0;
  for (size_t p = 0; p < tinted.pixelCount(); ++p)
    changed += tinted.rgba[p * 4 + 1] != backImage.rgba[p * 4 + 1];
  EXPECT_GT(changed, size_t(count(backMask)) / 2);

  const CoverageRecord saved = coverage.record();
  EXPECT_FALSE(saved.seenRuns.empty());
  const double share = coverage.seenShare();
  const size_t seen = coverage.seenCells();
  coverage.clearSeen();
  EXPECT_EQ(coverage.seenShare(), 0.0);
  ASSERT_TRUE(coverage.restore(saved));
  EXPECT_DOUBLE_EQ(coverage.seenShare(), share);
  EXPECT_EQ(coverage.seenCells(), seen);
  CoverageRecord otherGrid = saved;
  otherGrid.cellDims.x += 1;
  EXPECT_FALSE(coverage.restore(otherGrid));
  EXPECT_EQ(coverage.seenCells(), seen);
}

TEST(WallCoverage, TheSameFlightSeesTheSameCellsTwiceAndWithOneOrTwoThreads) {
  // The window-free coverage is a function of the frames: the same flight gives the same seen cells
  // and share, run again or rendered on another number of threads (96x80 frames are four 64-pixel
  // tiles, so two threads do split them).
  Tube tube;
  WallCoverage coverage(*tube.volume, tube.renderer.cells(), tube.path);
  CoverageFlightSettings flight = tube.flight(true);
  flight.width = 96;
  flight.height = 80;
  auto fly = [&](int threads) {
    coverage.clearSeen();
    flight.threads = threads;
    const CoverageFlightResult r = flyForCoverage(tube.renderer, coverage, tube.path, flight);
    return std::make_tuple(coverage.record(), coverage.seenCells(), r.seenShare, r.seenShareForward,
                           r.frames);
  };
  const auto first = fly(1), again = fly(1), twoThreads = fly(2);
  EXPECT_GT(std::get<1>(first), 100u);
  EXPECT_TRUE(std::get<0>(first) == std::get<0>(again));
  EXPECT_TRUE(std::get<0>(first) == std::get<0>(twoThreads));
  EXPECT_EQ(std::get<1>(first), std::get<1>(again));
  EXPECT_EQ(std::get<1>(first), std::get<1>(twoThreads));
  EXPECT_EQ(std::get<2>(first), std::get<2>(again));  // bit for bit, not near
  EXPECT_EQ(std::get<2>(first), std::get<2>(twoThreads));
  EXPECT_EQ(std::get<3>(first), std::get<3>(twoThreads));
  EXPECT_EQ(std::get<4>(first), std::get<4>(twoThreads));
}

TEST(WallCoverage, EveryOtherPixelSeesMostOfTheWall) {
  // Looking 100 mm down a 1 mm-voxel tube at 128x128, far cells are under two pixels wide, so
  // every other pixel misses some of them (about 30 % here); close wall is seen all the same.
  Tube a, b;
  WallCoverage full(*a.volume, a.renderer.cells(), a.path), strided(*b.volume, b.renderer.cells(), b.path);
  Camera view = Camera::lookAt({19.5, 19.5, 20}, {19.5, 19.5, 120}, {0, 1, 0});
  const Image image = renderDepth(a.renderer, view, 128);
  const size_t all = full.addFrame(CameraFrame(view, 128, 128), image);
  const size_t half = strided.addFrame(CameraFrame(view, 128, 128), image, 2);
  EXPECT_GT(all, 100u);
  EXPECT_LE(half, all);
  EXPECT_GT(double(half), 0.6 * double(all));
}

}  // namespace
}  // namespace corridor::reading
