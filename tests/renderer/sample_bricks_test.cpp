// The bricked sample layout holds exactly the linear volume's samples, apron and volume edges included,
// and the kernels read the same values from it: the same trilinear samples, images and counters.
#include "renderer/sample_bricks.h"

#include <gtest/gtest.h>

#include <cstring>
#include <glm/common.hpp>
#include <random>

#include "frame_compare.h"
#include "renderer/ray_kernels.h"
#include "renderer/ray_packets.h"
#include "test_scenes.h"

namespace corridor::test {
namespace {

// Odd sizes, one-voxel axes, exact multiples of a brick (9 voxels = 8 cells) and one past it.
const glm::ivec3 kShapes[] = {{1, 1, 1}, {1, 7, 9},   {13, 1, 5},   {8, 8, 1},   {2, 2, 2},
                              {9, 9, 9}, {10, 17, 8}, {17, 16, 15}, {31, 5, 23}, {3, 40, 2}};

// Every int16 value is possible, so a sample taken from the wrong voxel shows.
std::shared_ptr<Volume> randomVolume(uint32_t seed, glm::ivec3 dims) {
  auto v = makeVolume(dims, glm::dvec3(0.7, 0.9, 1.1), 0);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> hu(-32768, 32767);
  for (int16_t& s : v->hu) s = int16_t(hu(rng));
  return v;
}

int clampTo(int v, int n) {
  return std::min(v, n - 1);
}

TEST(SampleBricks, EveryStoredSampleIsItsClampedVoxel) {
  uint32_t seed = 1;
  for (const glm::ivec3& d : kShapes) {
    SCOPED_TRACE(testing::Message() << d.x << "x" << d.y << "x" << d.z);
    const auto vol = randomVolume(seed++, d);
    SampleBricks bricks;
    bricks.build(*vol, 2);
    const glm::ivec3 cells = glm::max(d - 1, glm::ivec3(1));
    const glm::ivec3 bd = bricks.brickDims();
    ASSERT_EQ(bd, (cells + 7) / 8);
    size_t compared = 0;
    const int16_t* b = bricks.data();
    for (int bk = 0; bk < bd.z; ++bk)
      for (int bj = 0; bj < bd.y; ++bj)
        for (int bi = 0; bi < bd.x; ++bi)
          for (int z = 0; z < 9; ++z)
            for (int y = 0; y < 9; ++y)
              for (int x = 0; x < 9; ++x, ++b, ++compared) {
                const int vx = clampTo(8 * bi + x, d.x), vy = clampTo(8 * bj + y, d.y),
                          vz = clampTo(8 * bk + z, d.z);
                ASSERT_EQ(*b, vol->at(vx, vy, vz))
                    << "brick " << bi << "," << bj << "," << bk << " sample " << x << "," << y << "," << z;
              }
    EXPECT_EQ(compared, bricks.brickCount() * SampleBricks::kBrickSamples);
    EXPECT_EQ(size_t(b - bricks.data()), bricks.bytes() / sizeof(int16_t));
  }
}

// The kernels' addressing (sampleIndex and the neighbour offsets) reads, for every corner of every
// cell, the linear volume's voxel in both layouts; trilinear samples anywhere (the clamped outside,
// the last voxel plane and brick faces included) are the same floats.
TEST(SampleBricks, KernelsReadTheLinearVolumesSamplesFromBricks) {
  uint32_t seed = 50;
  std::mt19937 rng(7);
  for (const glm::ivec3& d : kShapes) {
    SCOPED_TRACE(testing::Message() << d.x << "x" << d.y << "x" << d.z);
    const auto vol = randomVolume(seed++, d);
    TransferLut lut;
    lut.build(TransferFunction::colonoscopyPreset(), 0.5);
    CellGrid cells;
    cells.classify(*vol, lut, 1);
    SampleBricks bricks;
    bricks.build(*vol, 1);
    const kernels::Grid linear = kernels::makeGrid(*vol, cells, lut, nullptr);
    const kernels::Grid bricked = kernels::makeGrid(*vol, cells, lut, nullptr, &bricks);
    ASSERT_EQ(bricked.hu, bricks.data());
    // The apron gives every voxel its x neighbour in the next sample, one-voxel x axes included.
    EXPECT_TRUE(kernels::packetsSupport(bricked));
    EXPECT_EQ(kernels::packetsSupport(linear), d.x > 1);
    const glm::ivec3 cd = cells.cellDims();
    for (int iz = 0; iz < cd.z; ++iz)
      for (int iy = 0; iy < cd.y; ++iy)
        for (int ix = 0; ix < cd.x; ++ix) {
          const size_t pl = kernels::sampleIndex(linear, ix, iy, iz);
          const size_t pb = kernels::sampleIndex(bricked, ix, iy, iz);
          EXPECT_EQ(pb, bricks.indexOf(ix, iy, iz));
          for (int o = 0; o < 8; ++o) {
            const int ox = o & 1, oy = (o >> 1) & 1, oz = o >> 2;
            const int16_t expected =
                vol->at(clampTo(ix + ox, d.x), clampTo(iy + oy, d.y), clampTo(iz + oz, d.z));
            const size_t l = pl + ox * linear.sx + oy * linear.sy + oz * linear.sz;
            const size_t b = pb + ox * bricked.sx + oy * bricked.sy + oz * bricked.sz;
            ASSERT_LT(b, bricked.sampleCount);
            ASSERT_EQ(linear.hu[l], expected) << "cell " << ix << "," << iy << "," << iz << " corner " << o;
            ASSERT_EQ(bricked.hu[b], expected) << "cell " << ix << "," << iy << "," << iz << " corner " << o;
          }
        }
    std::uniform_real_distribution<float> u(-0.2f, 1.2f);
    for (int i = 0; i < 4000; ++i) {
      float p[3];
      for (int a = 0; a < 3; ++a) {
        const float extent = float(d[a] - 1);
        // A quarter of the coordinates sit exactly on a voxel plane: brick faces, the volume's ends.
        p[a] = i % 4 == 0 ? float(int(u(rng) * float(d[a]))) : u(rng) * extent;
      }
      const kernels::Loc lb = kernels::locate(bricked, p[0], p[1], p[2]);
      const kernels::Loc ll = kernels::locate(linear, p[0], p[1], p[2]);
      const float vb = kernels::trilinear(bricked, lb), vl = kernels::trilinear(linear, ll);
      ASSERT_EQ(std::memcmp(&vb, &vl, sizeof vb), 0) << "at " << p[0] << "," << p[1] << "," << p[2];
    }
  }
}

// Every mode, scalar and packets on every dispatch target: the bricked layout gives the linear
// layout's image and counters, and exact on bricks equals basic on the linear volume.
TEST(SampleBricks, EveryModeRendersTheSameFrameFromBricks) {
  // A one-voxel x axis: packets on bricks against the scalar kernels on the linear layout.
  const glm::ivec3 shapes[] = {{37, 29, 23}, {2, 18, 33}, {1, 18, 33}};
  uint32_t seed = 90;
  for (const glm::ivec3& d : shapes) {
    SCOPED_TRACE(testing::Message() << d.x << "x" << d.y << "x" << d.z);
    const auto vol = makeRandomBlobs(seed++, d, glm::dvec3(0.8, 0.6, 1.1));
    Renderer r;
    r.setVolume(vol);
    r.setTransferFunction(TransferFunction::colonoscopyPreset());
    const glm::dvec3 centre = vol->worldOf(glm::dvec3(d - 1) * 0.5), corner = vol->worldMax();
    const Camera cams[] = {perspectiveLookAt(centre, corner), parallelLookAt(corner * 1.5, centre, 40.0)};
    for (int64_t target : kernels::packetTargets()) {
      kernels::forcePacketTarget(target);
      SCOPED_TRACE(kernels::packetTargetName());
      for (const Camera& cam : cams) {
        FrameStats basicStats;
        const Image basic = renderSmallFrame(r, cam, RenderMode::Basic, 64, 48,
                                             {.packets = true, .bricked = false}, basicStats);
        ASSERT_GT(basicStats.colourLookups, 0u) << "the view must see tissue";
        for (RenderMode mode :
             {RenderMode::Basic, RenderMode::Exact, RenderMode::Preview, RenderMode::Oracle})
          for (bool packets : {false, true}) {
            FrameStats linearStats, brickStats;
            const Image linear = renderSmallFrame(
                r, cam, mode, 64, 48, {.packets = packets, .bricked = false}, linearStats, &basic);
            const Image bricked = renderSmallFrame(r, cam, mode, 64, 48,
                                                   {.packets = packets, .bricked = true}, brickStats, &basic);
            expectSameFrame(bricked, brickStats, linear, linearStats,
                            std::string(toString(mode)) + (packets ? " packets" : " scalar"));
            if (mode == RenderMode::Exact) {
              EXPECT_EQ(bricked.rgba, basic.rgba) << "exact on bricks vs basic";
            }
          }
      }
    }
    kernels::forcePacketTarget(0);
  }
}

// The bricks are laid out once per volume, by the first frame that asks for them, and again for a new
// volume.
TEST(SampleBricks, LaidOutOncePerVolume) {
  Renderer r;
  r.setVolume(makeRandomBlobs(3, {20, 21, 22}, glm::dvec3(1.0)));
  r.setTransferFunction(TransferFunction::colonoscopyPreset());
  const Camera cam = perspectiveLookAt(glm::dvec3(10, 10, 10), glm::dvec3(19, 20, 21));
  FrameStats linear, first, second, renewed;
  renderSmallFrame(r, cam, RenderMode::Exact, 64, 48, {.packets = true, .bricked = false}, linear);
  renderSmallFrame(r, cam, RenderMode::Exact, 64, 48, {.packets = true, .bricked = true}, first);
  renderSmallFrame(r, cam, RenderMode::Exact, 64, 48, {.packets = true, .bricked = true}, second);
  EXPECT_EQ(linear.sampleBricksMs, 0.0) << "the linear layout builds nothing";
  EXPECT_GT(first.sampleBricksMs, 0.0);
  EXPECT_EQ(second.sampleBricksMs, 0.0);
  r.setVolume(makeRandomBlobs(4, {20, 21, 22}, glm::dvec3(1.0)));
  EXPECT_GT(r.prepareSampleBricks(1), 0.0) << "a new volume is laid out again";
  renderSmallFrame(r, cam, RenderMode::Exact, 64, 48, {.packets = true, .bricked = true}, renewed);
  EXPECT_EQ(renewed.sampleBricksMs, 0.0) << "prepareSampleBricks did it";
}

}  // namespace
}  // namespace corridor::test
