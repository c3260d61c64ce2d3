// The run-based labelling of air regions against a plain voxel flood fill on random volumes: the
// same partition into 6-connected regions and the same statistics.
#include "io/lumen/air_regions.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <map>
#include <random>
#include <vector>

namespace corridor {
namespace {

Volume randomAirAndTissue(uint32_t seed, glm::ivec3 dims, double airShare) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Volume v;
  v.dims = dims;
  v.spacing = glm::dvec3(0.7, 0.8, 1.5);
  v.hu.resize(v.voxelCount());
  for (int16_t& h : v.hu)
    h = u(rng) < airShare ? int16_t(-1000 + int(u(rng) * 150)) : int16_t(int(u(rng) * 80));
  return v;
}

// Reference: breadth-first flood fill per voxel, regions numbered in storage order of their first voxel.
std::vector<int> floodLabels(const Volume& v, int16_t below, int& count) {
  std::vector<int> label(v.voxelCount(), -1);
  count = 0;
  const glm::ivec3 d = v.dims;
  std::vector<size_t> queue;
  for (size_t s = 0; s < v.voxelCount(); ++s) {
    if (label[s] >= 0 || v.hu[s] >= below) continue;
    queue.assign(1, s);
    label[s] = count;
    for (size_t head = 0; head < queue.size(); ++head) {
      const size_t i = queue[head];
      const int x = int(i % size_t(d.x)), y = int(i / size_t(d.x) % size_t(d.y)),
                z = int(i / (size_t(d.x) * d.y));
      const int nb[6][3] = {{x - 1, y, z}, {x + 1, y, z}, {x, y - 1, z},
                            {x, y + 1, z}, {x, y, z - 1}, {x, y, z + 1}};
      for (const auto& n : nb) {
        if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] >= d.x || n[1] >= d.y || n[2] >= d.z) continue;
        const size_t j = v.index(n[0], n[1], n[2]);
        if (label[j] < 0 && v.hu[j] < below) label[j] = count, queue.push_back(j);
      }
    }
    ++count;
  }
  return label;
}

TEST(AirRegions, SamePartitionAndStatisticsAsAFloodFill) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const double share = 0.2 + 0.1 * seed;  // from scattered bubbles to one percolating region
    const Volume v = randomAirAndTissue(seed, {23, 17, 11}, share);
    int count = 0;
    const std::vector<int> reference = floodLabels(v, -800, count);
    const AirRegions regions = labelAirRegions(v, -800);
    ASSERT_EQ(int(regions.regions.size()), count) << "seed " << seed;
    // Both number regions by their first voxel in storage order, so labels must agree voxel by voxel.
    for (int z = 0; z < v.dims.z; ++z)
      for (int y = 0; y < v.dims.y; ++y)
        for (int x = 0; x < v.dims.x; ++x)
          ASSERT_EQ(regions.regionAt({x, y, z}), reference[v.index(x, y, z)]) << x << "," << y << "," << z;
    for (int r = 0; r < count; ++r) {
      const AirRegion& g = regions.regions[size_t(r)];
      size_t n = 0;
      double sum = 0, sumXZ = 0;
      glm::ivec3 lo(1 << 30), hi(-1);
      bool sides = false;
      for (size_t i = 0; i < v.voxelCount(); ++i) {
        if (reference[i] != r) continue;
        const int x = int(i % 23), y = int(i / 23 % 17), z = int(i / (23 * 17));
        ++n;
        sum += v.hu[i];
        sumXZ += double(x) * z;
        lo = glm::min(lo, glm::ivec3(x, y, z));
        hi = glm::max(hi, glm::ivec3(x, y, z));
        sides |= x == 0 || y == 0 || x == 22 || y == 16;
      }
      ASSERT_EQ(g.voxels, n);
      EXPECT_NEAR(g.meanHu, sum / double(n), 1e-9);
      EXPECT_NEAR(g.sumXZ, sumXZ, 1e-6);
      EXPECT_EQ(g.lo, lo);
      EXPECT_EQ(g.hi, hi);
      EXPECT_EQ(g.touchesSides, sides);
      EXPECT_EQ(regions.voxelsOf(uint32_t(r)).size(), n);
    }
  }
}

TEST(AirRegions, CancelFlagStopsTheLabelling) {
  const Volume v = randomAirAndTissue(3, {16, 16, 16}, 0.5);
  std::atomic<bool> cancel{true};
  EXPECT_THROW(labelAirRegions(v, -800, &cancel), SearchCancelled);
}

}  // namespace
}  // namespace corridor
