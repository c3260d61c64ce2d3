// Lazily built gradient bricks hold exactly the eagerly built per-voxel gradients, and those gradients
// are what shading needs: the blurred volume's direction, with a length that grows with the edge's
// strength (so a wall outweighs the noise beside it).
#include "renderer/gradient_bricks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <thread>

#include "renderer/gradient_volume.h"
#include "test_scenes.h"

namespace corridor::test {
namespace {

TEST(GradientBricks, LazyBricksEqualTheEagerGradientVolume) {
  const glm::ivec3 shapes[] = {{29, 22, 19}, {1, 7, 9}, {13, 1, 5}, {8, 8, 1}, {2, 2, 2}, {17, 5, 12}};
  uint32_t seed = 40;
  for (const glm::ivec3& dims : shapes) {
    SCOPED_TRACE(testing::Message() << dims.x << "x" << dims.y << "x" << dims.z);
    auto vol = makeRandomBlobs(seed++, dims, glm::dvec3(0.6, 0.9, 1.3));
    GradientVolume eager;
    eager.build(*vol, 1);
    GradientBricks lazy;
    lazy.reset(vol.get());
    EXPECT_EQ(lazy.builtCount(), 0u) << "nothing is built before it is asked for";

    // Two threads ask for every brick, in opposite orders, so some bricks are requested concurrently.
    std::vector<size_t> order(lazy.brickCount());
    std::iota(order.begin(), order.end(), size_t(0));
    std::thread other([&] {
      for (auto it = order.rbegin(); it != order.rend(); ++it) lazy.ensure(*it);
    });
    for (size_t i : order) lazy.ensure(i);
    other.join();
    EXPECT_EQ(lazy.builtCount(), lazy.brickCount()) << "each brick is built exactly once";

    const glm::ivec3 bd = lazy.brickDims();
    size_t compared = 0;
    for (int bk = 0; bk < bd.z; ++bk)
      for (int bj = 0; bj < bd.y; ++bj)
        for (int bi = 0; bi < bd.x; ++bi) {
          const int8_t* b = lazy.brick(bi, bj, bk);
          for (int z = 0; z < 5; ++z)
            for (int y = 0; y < 5; ++y)
              for (int x = 0; x < 5; ++x) {
                const int vx = std::min(4 * bi + x, dims.x - 1), vy = std::min(4 * bj + y, dims.y - 1);
                const int vz = std::min(4 * bk + z, dims.z - 1);
                const int8_t* e = eager.data() + vol->index(vx, vy, vz) * 3;
                const int8_t* l =
                    b + x * GradientBricks::kStepX + y * GradientBricks::kStepY + z * GradientBricks::kStepZ;
                for (int a = 0; a < 3; ++a)
                  ASSERT_EQ(l[a], e[a]) << "brick " << bi << "," << bj << "," << bk << " voxel " << vx << ","
                                        << vy << "," << vz << " axis " << a;
                ++compared;
              }
        }
    EXPECT_EQ(compared, lazy.brickCount() * 125);
  }
}

// Stored length of a voxel's gradient (int8 units).
double storedLength(const int8_t* g) {
  return std::sqrt(double(g[0]) * g[0] + double(g[1]) * g[1] + double(g[2]) * g[2]);
}

TEST(ShadingGradient, ALinearRampKeepsItsDirectionAndCompressesItsLength) {
  // HU rising 12 per voxel along (1, 2, 0) at 0.5 x 0.8 x 1 mm: the blur leaves a linear ramp as it is,
  // so every interior voxel stores the ramp's gradient, 24 HU/mm along x and 30 along y.
  auto vol = makeVolume({12, 12, 6}, glm::dvec3(0.5, 0.8, 1.0), 0);
  for (int z = 0; z < 6; ++z)
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 12; ++x) vol->hu[vol->index(x, y, z)] = int16_t(12 * x + 24 * y - 500);
  GradientVolume g;
  g.build(*vol, 1);
  const double gx = 24.0, gy = 30.0, len = std::hypot(gx, gy);
  const double stored = 127.0 * len / (len + kShadingGradientKneeHuPerMm);
  for (int y = 2; y < 10; ++y)
    for (int x = 2; x < 10; ++x) {
      const int8_t* v = g.data() + vol->index(x, y, 3) * 3;
      EXPECT_EQ(int(v[0]), int(std::lround(stored * gx / len))) << x << "," << y;
      EXPECT_EQ(int(v[1]), int(std::lround(stored * gy / len))) << x << "," << y;
      EXPECT_EQ(int(v[2]), 0) << "no change along z";
    }
}

TEST(ShadingGradient, AWallOutweighsTheNoiseBesideIt) {
  // Air with CT-like noise (sigma 15 HU) in front of a 40 HU wall at x = 16 with a one-voxel ramp, at
  // 0.7 mm: the noise's gradients (the old per-voxel directions stored each at full length) must be
  // small beside the wall's, and the wall's must point along x.
  auto vol = makeVolume({32, 20, 20}, glm::dvec3(0.7), -1000);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 15.0);
  for (int z = 0; z < 20; ++z)
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 32; ++x) {
        const double wall = std::clamp(double(x) - 15.5, 0.0, 1.0);
        vol->hu[vol->index(x, y, z)] = int16_t(std::lround(-1000.0 + 1040.0 * wall + noise(rng)));
      }
  GradientVolume g;
  g.build(*vol, 1);
  double airSum = 0, wallMin = 1e9, worstCos = 1;
  int air = 0;
  for (int z = 2; z < 18; ++z)
    for (int y = 2; y < 18; ++y) {
      for (int x = 2; x < 10; ++x, ++air) airSum += storedLength(g.data() + vol->index(x, y, z) * 3);
      const int8_t* w = g.data() + vol->index(16, y, z) * 3;
      wallMin = std::min(wallMin, storedLength(w));
      worstCos = std::min(worstCos, double(w[0]) / storedLength(w));
    }
  const double airMean = airSum / air;
  EXPECT_LT(airMean, 5.0) << "noise-level gradients stay short";
  EXPECT_GT(wallMin, 60.0) << "the wall's edge is long";
  EXPECT_GT(worstCos, 0.995) << "the wall's direction is its normal despite the noise";
}

TEST(GradientBricks, OnlyBricksRaysShadeInAreBuilt) {
  // A blob in one corner of a large air volume: a view of it builds a small share of the bricks.
  auto vol = makeVolume({96, 96, 96}, {1, 1, 1}, -1000);
  for (int z = 10; z < 20; ++z)
    for (int y = 10; y < 20; ++y)
      for (int x = 10; x < 20; ++x) vol->hu[vol->index(x, y, z)] = 40;
  Renderer r;
  r.setVolume(vol);
  r.setTransferFunction(TransferFunction::colonoscopyPreset());
  FrameStats s;
  renderWith(r, perspectiveLookAt({15, -30, 15}, {15, 15, 15}, 40), RenderMode::Exact, 64, 64, true, 0, &s);
  EXPECT_GT(s.shadedSamples, 0u);
  EXPECT_GT(s.gradientBricksBuilt, 0u);
  EXPECT_LT(s.gradientBricksBuilt, 24u * 24u * 24u / 50u) << "a blob's front face needs few bricks";
  renderWith(r, perspectiveLookAt({15, -30, 15}, {15, 15, 15}, 40), RenderMode::Exact, 64, 64, true, 0, &s);
  EXPECT_EQ(s.gradientBricksBuilt, 0u) << "the same view needs no new bricks";
}

}  // namespace
}  // namespace corridor::test
