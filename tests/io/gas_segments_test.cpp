// Gas segments: a synthetic two-segment colon inside a body, the phantom's second gas segment, and
// that the air around the body, small bubbles and lung-like air are not listed.
#include "io/lumen/gas_segments.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <iostream>

#include "io/scene/phantom_colon.h"

namespace corridor {
namespace {

constexpr double kPi = 3.14159265358979323846;

// 1 mm voxels: air outside an elliptical body of soft tissue; inside it two gas tubes (one along x,
// one along z cut by the volume's bottom face, as a scan cuts the rectum), a 0.1 ml bubble and a
// lung-like region at -850 HU.
struct TwoSegmentColon {
  Volume volume;
  double tubeAMl = 0, tubeBMl = 0;
  TwoSegmentColon() {
    Volume& v = volume;
    v.dims = {140, 110, 90};
    v.spacing = glm::dvec3(1.0);
    v.hu.assign(v.voxelCount(), -1000);
    const double rA = 9.0, rB = 7.0;
    for (int z = 0; z < v.dims.z; ++z)
      for (int y = 0; y < v.dims.y; ++y)
        for (int x = 0; x < v.dims.x; ++x) {
          const double ex = (x - 69.5) / 66.0, ey = (y - 54.5) / 50.0;
          if (ex * ex + ey * ey > 1.0) continue;  // outside the body: air touching the sides
          int16_t hu = 40;
          if (x >= 25 && x < 105 && std::hypot(y - 40.0, z - 45.0) <= rA)
            hu = -1000;                                                   // tube A, 80 mm along x
          if (z < 60 && std::hypot(x - 70.0, y - 78.0) <= rB) hu = -990;  // tube B, z 0..59
          if (std::hypot(x - 30.0, y - 75.0) + std::fabs(z - 20.0) < 3.0) hu = -1000;  // a tiny bubble
          if (std::hypot(x - 110.0, y - 70.0) < 8 && z > 20 && z < 50) hu = -850;      // lung-like
          v.hu[v.index(x, y, z)] = hu;
        }
    tubeAMl = kPi * rA * rA * 80.0 / 1000.0;
    tubeBMl = kPi * rB * rB * 60.0 / 1000.0;
  }
};

// The tests list the synthetic colon's segments over 1 ml (both tubes), with centerlines on demand.
GasSegmentOptions overOneMl(bool centerlines = false) {
  GasSegmentOptions opt;
  opt.minMl = 1.0;
  opt.centerlines = centerlines;
  return opt;
}

TEST(GasSegments, TwoSeparateTubesInsideTheBodyAndNothingElse) {
  TwoSegmentColon colon;
  GasSegmentOptions opt = overOneMl();
  const std::vector<GasSegment> found = findGasSegments(colon.volume, opt);
  ASSERT_EQ(found.size(), 2u);
  const GasSegment &a = found[0], &b = found[1];  // largest first
  // Within 4 %: the voxelised discs hold a few lattice points fewer than pi r^2.
  EXPECT_NEAR(a.volumeMl, colon.tubeAMl, 0.04 * colon.tubeAMl);
  EXPECT_NEAR(b.volumeMl, colon.tubeBMl, 0.04 * colon.tubeBMl);
  EXPECT_NEAR(a.extentMm, 80.0, 2.0);
  EXPECT_NEAR(b.extentMm, 60.0, 2.0);
  // Through the tube: at most corner to opposite corner (82.0 and 61.6 mm), measured along 26-neighbour
  // steps, which run up to 8 % long off the grid's axes.
  EXPECT_GT(a.lengthMm, 78.0);
  EXPECT_LT(a.lengthMm, 92.0);
  EXPECT_GT(b.lengthMm, 58.0);
  EXPECT_LT(b.lengthMm, 69.0);
  EXPECT_GT(std::fabs(a.principalAxis.x), 0.99);
  EXPECT_GT(std::fabs(b.principalAxis.z), 0.99);
  // Seeds deep inside each tube: on its axis, in gas.
  EXPECT_LE(std::hypot(a.seedVoxel.y - 40.0, a.seedVoxel.z - 45.0), 1.0);
  EXPECT_LE(std::hypot(b.seedVoxel.x - 70.0, b.seedVoxel.y - 78.0), 1.0);
  EXPECT_NEAR(a.seedWallMm, 9.0, 1.5);
  for (const GasSegment& s : found)
    EXPECT_LT(colon.volume.at(s.seedVoxel.x, s.seedVoxel.y, s.seedVoxel.z), -800);
  // The bubble is listed only when the minimum allows it; the outside air never.
  opt.minMl = 0.01;
  EXPECT_EQ(findGasSegments(colon.volume, opt).size(), 3u);
  opt.gasMeanBelowHu = -800;  // the -850 HU region counts as gas with a laxer mean
  EXPECT_EQ(findGasSegments(colon.volume, opt).size(), 4u);
  opt.minMl = -1;
  EXPECT_THROW(findGasSegments(colon.volume, opt), std::invalid_argument);
}

TEST(GasSegments, CentrelinePerSegmentRunsItsLength) {
  TwoSegmentColon colon;
  GasSegmentOptions opt = overOneMl(true);
  const std::vector<GasSegment> found = findGasSegments(colon.volume, opt);
  ASSERT_EQ(found.size(), 2u);
  ASSERT_TRUE(found[0].centerline && found[1].centerline);
  EXPECT_NEAR(found[0].centerline->lengthMm, 80.0, 12.0);  // end to end, ends rounded by the smoothing
  EXPECT_NEAR(found[1].centerline->lengthMm, 60.0, 10.0);
  EXPECT_NEAR(found[0].centerline->lumenMl, found[0].volumeMl, 1e-9);
}

TEST(GasSegments, PhantomHasItsColonAndASecondSegment) {
  ColonPhantomOptions o;
  o.dims = {125, 75, 100};
  const ColonPhantom ph = makeColonPhantom(o);
  const std::vector<GasSegment> found = findGasSegments(ph.volume);
  ASSERT_EQ(found.size(), 2u);
  ASSERT_TRUE(ph.gasPocket);
  // The pocket's gas is the air below -800 HU: a little inside its nominal radius (partial volume).
  EXPECT_NEAR(found[1].volumeMl, ph.gasPocket->volumeMl(), 0.15 * ph.gasPocket->volumeMl());
  EXPECT_GT(found[1].volumeMl, 20.0);
  EXPECT_GT(found[0].volumeMl, 200.0);
  // The colon's length through it against its known centerline (382 mm); its straight span is far less.
  double known = 0;
  for (size_t i = 1; i < ph.centerline.size(); ++i)
    known += glm::length(ph.centerline[i] - ph.centerline[i - 1]);
  std::cout << "phantom colon: length " << found[0].lengthMm << " mm (known centerline " << known
            << " mm), extent " << found[0].extentMm << " mm\n";
  EXPECT_NEAR(found[0].lengthMm, known, 0.1 * known);
  EXPECT_LT(found[0].extentMm, 0.7 * known);
  o.gasPocket = false;
  EXPECT_EQ(findGasSegments(makeColonPhantom(o).volume).size(), 1u);
}

// Seeding by a click: the voxel's gas region is the listed segment it lies in, whatever its size;
// tissue, the air around the body and voxels outside the volume say what they are.
TEST(GasSegments, VoxelSeedsTheSegmentHoldingIt) {
  TwoSegmentColon colon;
  GasSegmentOptions opt = overOneMl();
  const std::vector<GasSegment> listed = findGasSegments(colon.volume, opt);
  ASSERT_EQ(listed.size(), 2u);
  const SeededSegment inA = gasSegmentAt(colon.volume, {50, 40, 45}, opt);
  ASSERT_EQ(inA.outcome, SeededSegment::Outcome::Segment);
  EXPECT_TRUE(inA.segment->sameRegionAs(listed[0]));
  EXPECT_FALSE(inA.segment->sameRegionAs(listed[1]));
  EXPECT_EQ(inA.segment->seedVoxel, listed[0].seedVoxel);
  EXPECT_FALSE(inA.segment->centerline);
  opt.centerlines = true;
  const SeededSegment inB = gasSegmentAt(colon.volume, {72, 80, 10}, opt);
  ASSERT_EQ(inB.outcome, SeededSegment::Outcome::Segment);
  EXPECT_TRUE(inB.segment->sameRegionAs(listed[1]));
  ASSERT_TRUE(inB.segment->centerline);
  EXPECT_NEAR(inB.segment->centerline->lengthMm, 60.0, 10.0);
  EXPECT_NEAR(inB.hu, -990, 0.5);
  // The 0.1 ml bubble is not listed at 1 ml but a click in it still seeds it.
  const SeededSegment bubble = gasSegmentAt(colon.volume, {30, 75, 20}, GasSegmentOptions{});
  ASSERT_EQ(bubble.outcome, SeededSegment::Outcome::Segment);
  EXPECT_LT(bubble.segment->volumeMl, 0.2);
  const SeededSegment tissue = gasSegmentAt(colon.volume, {69, 20, 80}, opt);
  EXPECT_EQ(tissue.outcome, SeededSegment::Outcome::NotAir);
  EXPECT_EQ(tissue.hu, 40);
  EXPECT_FALSE(tissue.segment);
  EXPECT_EQ(gasSegmentAt(colon.volume, {0, 0, 0}, opt).outcome, SeededSegment::Outcome::OutsideBody);
  EXPECT_EQ(gasSegmentAt(colon.volume, {-1, 5, 5}, opt).outcome, SeededSegment::Outcome::OutsideVolume);
  EXPECT_EQ(gasSegmentAt(colon.volume, {5, 5, 90}, opt).outcome, SeededSegment::Outcome::OutsideVolume);
}

}  // namespace
}  // namespace corridor
