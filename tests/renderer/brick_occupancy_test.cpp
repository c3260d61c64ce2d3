// CellGrid's brick distances follow their definition on random volumes: a brick is occupied (0) when a
// non-space cell lies in it or within one cell of it, and every other brick holds the Chebyshev
// distance in bricks to the nearest occupied one (capped at 255).
#include <gtest/gtest.h>

#include <algorithm>
#include <glm/common.hpp>
#include <random>

#include "renderer/cell_grid.h"
#include "test_scenes.h"

namespace corridor::test {
namespace {

TEST(BrickOccupancy, DistancesFollowTheDefinitionOnRandomVolumes) {
  // Sizes that are and are not multiples of a brick, one-voxel axes, a single brick.
  const glm::ivec3 shapes[] = {{37, 29, 23}, {17, 9, 33}, {1, 18, 14}, {5, 5, 5}, {22, 1, 9}, {41, 26, 2}};
  const TransferFunction functions[] = {
      TransferFunction::colonoscopyPreset(),
      TransferFunction(
          {{-1024, 0, 0, 0, 0}, {-300, 0, 0, 0, 0}, {-200, 0.5, 1, 1, 1}, {3071, 0.5, 1, 1, 1}})};
  uint32_t seed = 300;
  size_t occupied = 0, free = 0;
  for (const glm::ivec3& dims : shapes)
    for (const TransferFunction& tf : functions) {
      SCOPED_TRACE(testing::Message() << dims.x << "x" << dims.y << "x" << dims.z);
      const auto vol = makeRandomBlobs(seed++, dims, glm::dvec3(1.0));
      TransferLut lut;
      lut.build(tf, 0.5);
      CellGrid cells;
      cells.classify(*vol, lut, 2);
      const glm::ivec3 cd = cells.cellDims(), bd = cells.brickDims();
      constexpr int b = CellGrid::kBrickCells;
      std::vector<glm::ivec3> occupiedBricks;
      for (int bk = 0; bk < bd.z; ++bk)
        for (int bj = 0; bj < bd.y; ++bj)
          for (int bi = 0; bi < bd.x; ++bi) {
            const glm::ivec3 lo = glm::max(glm::ivec3(bi, bj, bk) * b - 1, glm::ivec3(0));
            const glm::ivec3 hi = glm::min(glm::ivec3(bi + 1, bj + 1, bk + 1) * b + 1, cd);
            bool any = false;
            for (int k = lo.z; k < hi.z; ++k)
              for (int j = lo.y; j < hi.y; ++j)
                for (int i = lo.x; i < hi.x; ++i) any |= !cells.isSpace(i, j, k);
            if (any) occupiedBricks.push_back({bi, bj, bk});
          }
      for (int bk = 0; bk < bd.z; ++bk)
        for (int bj = 0; bj < bd.y; ++bj)
          for (int bi = 0; bi < bd.x; ++bi) {
            int expected = 255;
            for (const glm::ivec3& o : occupiedBricks)
              expected =
                  std::min(expected, std::max({std::abs(o.x - bi), std::abs(o.y - bj), std::abs(o.z - bk)}));
            ASSERT_EQ(int(cells.brickDistance(bi, bj, bk)), expected)
                << "brick " << bi << "," << bj << "," << bk;
            (expected == 0 ? occupied : free) += 1;
          }
    }
  EXPECT_GT(occupied, 100u);
  EXPECT_GT(free, 100u);
}

}  // namespace
}  // namespace corridor::test
