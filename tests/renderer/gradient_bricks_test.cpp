// Lazily built gradient bricks hold exactly the eagerly built per-voxel directions.
#include "renderer/gradient_bricks.h"

#include <gtest/gtest.h>

#include <numeric>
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
