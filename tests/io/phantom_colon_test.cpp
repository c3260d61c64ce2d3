// The synthetic colon in both layouts: the classic box and the CT geometry (a scanner's field of view
// with an abdomen inside), and the second gas segment that is not connected to the colon.
#include "io/scene/phantom_colon.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace corridor {
namespace {

int16_t huAt(const Volume& v, const glm::dvec3& world) {
  const glm::ivec3 p = glm::clamp(glm::ivec3(glm::round(v.voxelOf(world))), glm::ivec3(0), v.dims - 1);
  return v.at(p.x, p.y, p.z);
}

// Distance from p to the pocket's axis segment.
double distanceToAxis(const GasPocket& c, const glm::dvec3& p) {
  const glm::dvec3 ab = c.b - c.a;
  const double t = std::clamp(glm::dot(p - c.a, ab) / glm::dot(ab, ab), 0.0, 1.0);
  return glm::length(p - (c.a + t * ab));
}

// Tissue between the pocket's gas and the colon's gas: the two walls (3 mm each) and more.
void expectPocketClearOfTheColon(const ColonPhantom& ph) {
  ASSERT_TRUE(ph.gasPocket);
  double clearance = 1e9;
  for (size_t i = 0; i < ph.centerline.size(); ++i)
    clearance = std::min(clearance, distanceToAxis(*ph.gasPocket, ph.centerline[i]) - ph.lumenRadiusMm[i] -
                                        ph.gasPocket->radiusMm);
  EXPECT_GT(clearance, 8.0);
  EXPECT_GT(ph.gasPocket->volumeMl(), 20.0);
}

ColonPhantom smallCtPhantom() {
  ColonPhantomOptions o;
  o.dims = {128, 128, 108};
  o.spacingMm =
      glm::dvec3(2.6, 2.6, 4.0);  // the 333 x 333 x 430 mm field of view of 512x512x430 at 0.65x0.65x1
  return makeColonPhantom(o);
}

TEST(ColonPhantom, ClassicLayoutKeepsItsBoxAndHoldsASeparatePocket) {
  ColonPhantomOptions o;
  o.dims = {125, 75, 100};
  ColonPhantom ph = makeColonPhantom(o);
  EXPECT_FALSE(ph.ctGeometry);
  EXPECT_NEAR(ph.volume.spacing.x * o.dims.x, 175.0, 1e-9);
  EXPECT_NEAR(ph.volume.spacing.z * o.dims.z, 200.0, 1e-9);
  expectPocketClearOfTheColon(ph);
  const GasPocket& p = *ph.gasPocket;
  EXPECT_LT(huAt(ph.volume, 0.5 * (p.a + p.b)), -900);
  // Halfway between the pocket's gas and the colon's: tissue.
  o.gasPocket = false;
  ColonPhantom without = makeColonPhantom(o);
  EXPECT_FALSE(without.gasPocket);
  EXPECT_GT(huAt(without.volume, 0.5 * (p.a + p.b)), -200);
}

TEST(ColonPhantom, CtGeometryHasAnAbdomenInAScannersFieldOfView) {
  ColonPhantom ph = smallCtPhantom();
  const Volume& v = ph.volume;
  EXPECT_TRUE(ph.ctGeometry);
  EXPECT_NEAR((v.dims.x) * v.spacing.x, 332.8, 1e-9);
  EXPECT_NEAR((v.dims.z) * v.spacing.z, 432.0, 1e-9);
  // Air around the body on every x/y side, at every height.
  for (int z : {0, v.dims.z / 2, v.dims.z - 1}) {
    EXPECT_LT(v.at(0, v.dims.y / 2, z), -900);
    EXPECT_LT(v.at(v.dims.x - 1, v.dims.y / 2, z), -900);
    EXPECT_LT(v.at(v.dims.x / 2, 0, z), -900);
    EXPECT_LT(v.at(v.dims.x / 2, v.dims.y - 1, z), -900);
  }
  // Fat, muscle and bone: the histogram of the body has all three.
  size_t fat = 0, soft = 0, bone = 0, air = 0;
  for (int16_t h : v.hu) {
    fat += h > -150 && h < -50;
    soft += h > 20 && h < 80;
    bone += h > 400;
    air += h < -900;
  }
  const double n = double(v.voxelCount());
  EXPECT_GT(double(fat) / n, 0.10);
  EXPECT_GT(double(soft) / n, 0.03);
  EXPECT_GT(double(bone) / n, 0.002);
  EXPECT_GT(double(air) / n, 0.3);  // mostly the air around the body
  // The colon's centerline runs through gas, inside the body (never near the field of view's edge).
  for (const glm::dvec3& p : ph.centerline) {
    ASSERT_LT(huAt(v, p), -800) << p.x << "," << p.y << "," << p.z;
    ASSERT_GT(p.x, 60.0);
    ASSERT_LT(p.x, 333.0 - 60.0);
  }
  expectPocketClearOfTheColon(ph);
  EXPECT_LT(huAt(v, 0.5 * (ph.gasPocket->a + ph.gasPocket->b)), -900);
}

TEST(ColonPhantom, RefusesAFieldOfViewTooSmallForTheAbdomen) {
  ColonPhantomOptions o;
  o.dims = {64, 64, 64};
  o.spacingMm = glm::dvec3(1.0);
  EXPECT_THROW(makeColonPhantom(o), std::invalid_argument);
  o.spacingMm = glm::dvec3(6.0, -6.0, 6.0);
  EXPECT_THROW(makeColonPhantom(o), std::invalid_argument);
}

}  // namespace
}  // namespace corridor
