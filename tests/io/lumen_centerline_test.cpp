// The centerline stays in the lumen: on the phantom against its known centerline, in the chest CT's
// trachea, and inside the abdomen CT's colon mask.
#include "io/lumen/lumen_centerline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/geometric.hpp>
#include <iostream>
#include <thread>

#include "io/scene/phantom_colon.h"
#include "io/volume_io.h"
#include "tests/io/io_test_support.h"

namespace corridor {
namespace {

glm::ivec3 nearestVoxel(const Volume& v, const glm::dvec3& world) {
  return glm::ivec3(glm::round(v.voxelOf(world)));
}

bool inVolume(const Volume& v, const glm::ivec3& p) {
  return glm::all(glm::greaterThanEqual(p, glm::ivec3(0))) && glm::all(glm::lessThan(p, v.dims));
}

void expectEvenSpacing(const Centerline& c, double spacing) {
  for (size_t i = 1; i + 1 < c.points.size(); ++i)
    ASSERT_NEAR(glm::length(c.points[i] - c.points[i - 1]), spacing, 1e-6 * spacing + 1e-9) << i;
}

TEST(LumenCenterline, PhantomFollowsTheKnownCenterline) {
  ColonPhantomOptions po;
  po.dims = {125, 75, 100};
  ColonPhantom ph = makeColonPhantom(po);
  CenterlineOptions opt;
  opt.seedMm = ph.centerline.front();
  opt.endMm = ph.centerline.back();
  Centerline c = findLumenCenterline(ph.volume, opt);
  ASSERT_GT(c.points.size(), 10u);
  expectEvenSpacing(c, 1.0);
  double known = 0;
  for (size_t i = 1; i < ph.centerline.size(); ++i)
    known += glm::length(ph.centerline[i] - ph.centerline[i - 1]);
  double worst = 0, sum = 0;
  for (const glm::dvec3& p : c.points) {
    // Distance to the known polyline (its points are 2 mm apart; nearest vertex is within 1 mm of it).
    double best = 1e9;
    size_t at = 0;
    for (size_t i = 0; i < ph.centerline.size(); ++i) {
      double d = glm::length(p - ph.centerline[i]);
      if (d < best) best = d, at = i;
    }
    // Inside the lumen: well within the nominal radius of the tube around the known centerline.
    ASSERT_LT(best, ph.lumenRadiusMm[at] - 3.0) << "point " << p.x << "," << p.y << "," << p.z;
    ASSERT_LT(ph.volume.at(nearestVoxel(ph.volume, p).x, nearestVoxel(ph.volume, p).y,
                           nearestVoxel(ph.volume, p).z),
              -800);
    worst = std::max(worst, best);
    sum += best;
  }
  std::cout << "phantom: centerline " << c.lengthMm << " mm (known " << known
            << " mm), mean distance to the known " << sum / double(c.points.size()) << " mm, max " << worst
            << " mm\n";
  EXPECT_LT(sum / double(c.points.size()), 3.0);
  EXPECT_NEAR(c.lengthMm, known, 0.15 * known);
}

TEST(LumenCenterline, PhantomAutomaticSeedFindsTheColonNotTheOutsideAir) {
  ColonPhantomOptions po;
  po.dims = {125, 75, 100};
  ColonPhantom ph = makeColonPhantom(po);
  Centerline c = findLumenCenterline(ph.volume, {});
  EXPECT_TRUE(c.automaticSeed);
  double known = 0;
  for (size_t i = 1; i < ph.centerline.size(); ++i)
    known += glm::length(ph.centerline[i] - ph.centerline[i - 1]);
  EXPECT_GT(c.lengthMm, 0.9 * known);  // end to end, not a short stub
  for (const glm::dvec3& p : c.points) {
    double best = 1e9;
    for (const glm::dvec3& q : ph.centerline) best = std::min(best, glm::length(p - q));
    ASSERT_LT(best, 20.0);
  }
}

// Largest distance from a point of `a` (more than `skipEndsMm` along it from either end) to the polyline `b`.
double maxDeviation(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b, double skipEndsMm) {
  auto toPolyline = [](const glm::dvec3& p, const std::vector<glm::dvec3>& line) {
    double best = 1e9;
    for (size_t i = 0; i + 1 < line.size(); ++i) {
      const glm::dvec3 ab = line[i + 1] - line[i];
      const double t = std::clamp(glm::dot(p - line[i], ab) / std::max(glm::dot(ab, ab), 1e-12), 0.0, 1.0);
      best = std::min(best, glm::length(p - (line[i] + t * ab)));
    }
    return best;
  };
  std::vector<double> arc(a.size(), 0.0);
  for (size_t i = 1; i < a.size(); ++i) arc[i] = arc[i - 1] + glm::length(a[i] - a[i - 1]);
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i)
    if (arc[i] >= skipEndsMm && arc.back() - arc[i] >= skipEndsMm)
      worst = std::max(worst, toPolyline(a[i], b));
  return worst;
}

TEST(LumenCenterline, CoarseSearchMatchesTheFullResolutionSearch) {
  // The default phantom (0.7 x 0.7 x 1.0 mm): the coarse grid groups 2 x 2 x 1 voxels.
  ColonPhantom ph = makeColonPhantom({});
  for (bool seeded : {true, false}) {
    CenterlineOptions opt;
    if (seeded) opt.seedMm = ph.centerline.front(), opt.endMm = ph.centerline.back();
    opt.coarseGraph = false;
    const Centerline full = findLumenCenterline(ph.volume, opt);
    opt.coarseGraph = true;
    const Centerline coarse = findLumenCenterline(ph.volume, opt);
    // Away from the ends the two paths run together; at an end the farthest point of a rounded tip is
    // not sharply defined (any voxel on its cap is nearly as far), so the ends only share the cap.
    const double deviation = std::max(maxDeviation(full.points, coarse.points, 20.0),
                                      maxDeviation(coarse.points, full.points, 20.0));
    const double allOf = std::max(maxDeviation(full.points, coarse.points, 0.0),
                                  maxDeviation(coarse.points, full.points, 0.0));
    std::cout << (seeded ? "seeded" : "automatic") << ": full " << full.lengthMm << " mm, coarse "
              << coarse.lengthMm << " mm, max deviation " << deviation << " mm beyond 20 mm from the ends, "
              << allOf << " mm in all\n";
    EXPECT_LT(deviation, 2.0);
    EXPECT_LT(allOf, 10.0);
    EXPECT_NEAR(coarse.lengthMm, full.lengthMm, 0.02 * full.lengthMm);
    EXPECT_LT(glm::length(coarse.startMm - full.startMm), 10.0);
    EXPECT_LT(glm::length(coarse.endMm - full.endMm), 10.0);
    EXPECT_EQ(coarse.lumenVoxels, full.lumenVoxels);
  }
}

TEST(LumenCenterline, ReportsProgressAndCanBeCancelled) {
  ColonPhantomOptions po;
  po.dims = {125, 75, 100};
  ColonPhantom ph = makeColonPhantom(po);
  std::vector<double> seen;
  CenterlineOptions opt;
  opt.progress = [&](double f) { seen.push_back(f); };
  findLumenCenterline(ph.volume, opt);
  ASSERT_GE(seen.size(), 4u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_EQ(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
  // Cancelled from the progress callback, as a loader thread's owner would.
  std::atomic<bool> cancel{false};
  opt.cancel = &cancel;
  opt.progress = [&](double f) {
    if (f >= 0.5) cancel = true;
  };
  EXPECT_THROW(findLumenCenterline(ph.volume, opt), SearchCancelled);
}

TEST(LumenCenterline, TwoThreadsAtOnceGiveTheSameResultAsOne) {
  ColonPhantomOptions po;
  po.dims = {125, 75, 100};
  const ColonPhantom ph = makeColonPhantom(po);
  const Centerline alone = findLumenCenterline(ph.volume, {});
  Centerline a, b;
  std::thread ta([&] { a = findLumenCenterline(ph.volume, {}); });
  std::thread tb([&] {
    CenterlineOptions opt;
    opt.seedMm = ph.centerline.front();
    b = findLumenCenterline(ph.volume, opt);
  });
  ta.join();
  tb.join();
  EXPECT_EQ(a.points, alone.points);
  EXPECT_GT(b.lengthMm, 100.0);
}

TEST(LumenCenterline, SeedOutsideAirIsRefused) {
  ColonPhantomOptions po;
  po.dims = {64, 40, 50};
  ColonPhantom ph = makeColonPhantom(po);
  CenterlineOptions opt;
  opt.seedMm = glm::dvec3(1e4, 0, 0);
  EXPECT_THROW(findLumenCenterline(ph.volume, opt), std::runtime_error);
  Volume solid = ph.volume;
  std::fill(solid.hu.begin(), solid.hu.end(), int16_t(40));
  EXPECT_THROW(findLumenCenterline(solid, {}), std::runtime_error);
}

TEST(LumenCenterline, ChestTracheaIntoABronchus) {
  const std::string chest = testing::sharedData("chest-ct-dicom");
  if (chest.empty()) GTEST_SKIP() << "../shared/data/chest-ct-dicom is absent";
  Volume vol = loadVolume(chest);
  CenterlineOptions opt;
  opt.seedMm = vol.worldOf(glm::dvec3(258, 220, 120));
  Centerline c = findLumenCenterline(vol, opt);
  std::cout << "trachea: " << c.lengthMm << " mm, " << c.lumenMl << " ml lumen\n";
  EXPECT_GT(c.lengthMm, 120.0);  // the trachea below the seed and on into a main bronchus
  EXPECT_LT(c.endMm.z, opt.seedMm->z - 100.0);
  for (const glm::dvec3& p : c.points) {
    glm::ivec3 v = nearestVoxel(vol, p);
    ASSERT_TRUE(inVolume(vol, v));
    ASSERT_LT(vol.at(v.x, v.y, v.z), -800) << "left the lumen at " << p.x << "," << p.y << "," << p.z;
  }
  // Without a seed: the airway is still the region found (not the lungs, not the outside air).
  Centerline automatic = findLumenCenterline(vol, {});
  EXPECT_NEAR(automatic.lumenMl, c.lumenMl, 1e-9);
  EXPECT_GT(automatic.startMm.z, 100.0);  // starts at the top of the trachea
}

TEST(LumenCenterline, AbdomenColonGasStaysInTheColonMask) {
  const std::string ct = testing::sharedData("abdomen-ct-3mm/abdomen_ct.nii.gz");
  const std::string maskPath = testing::sharedData("abdomen-ct-3mm/colon_mask.nii.gz");
  if (ct.empty() || maskPath.empty()) GTEST_SKIP() << "../shared/data/abdomen-ct-3mm is absent";
  Volume vol = loadVolume(ct), mask = loadVolume(maskPath);
  ASSERT_EQ(vol.dims, mask.dims);
  // Seed: the colon-mask voxel deepest in gas (the most gas voxels around it).
  glm::ivec3 seed(-1);
  int bestGas = -1;
  for (int z = 1; z + 1 < vol.dims.z; ++z)
    for (int y = 1; y + 1 < vol.dims.y; ++y)
      for (int x = 1; x + 1 < vol.dims.x; ++x) {
        if (!mask.at(x, y, z) || vol.at(x, y, z) >= -800) continue;
        int gas = 0;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) gas += vol.at(x + dx, y + dy, z + dz) < -800;
        if (gas > bestGas) bestGas = gas, seed = glm::ivec3(x, y, z);
      }
  ASSERT_GE(bestGas, 0) << "no gas in the colon mask";
  CenterlineOptions opt;
  opt.seedMm = vol.worldOf(glm::dvec3(seed));
  Centerline c = findLumenCenterline(vol, opt);
  std::cout << "abdomen colon gas: " << c.lengthMm << " mm, " << c.lumenMl << " ml\n";
  EXPECT_GT(c.lengthMm, 20.0);
  for (const glm::dvec3& p : c.points) {
    glm::ivec3 v = nearestVoxel(vol, p);
    ASSERT_TRUE(inVolume(vol, v));
    ASSERT_EQ(mask.at(v.x, v.y, v.z), 1) << "left the colon at " << p.x << "," << p.y << "," << p.z;
    ASSERT_LT(vol.at(v.x, v.y, v.z), -800);
  }
}

}  // namespace
}  // namespace corridor
