// Preview's clear-sample walk (renderer/clear_walk.h): the packet walk returns the scalar walk's samples
// and counts on every instruction set, from either sample layout; integrating from the walked sample gives
// the pixel and depth integrating from the start gives; a preview frame is the same image with and without
// the walk.
#include "renderer/clear_walk.h"

#include <gtest/gtest.h>

#include <cstring>
#include <glm/geometric.hpp>
#include <limits>
#include <random>

#include "io/scene/phantom_colon.h"
#include "renderer/ray_packets.h"
#include "renderer/sample_bricks.h"
#include "test_scenes.h"

namespace corridor::test {
namespace {

// A ray from anywhere in the volume in a random direction (some axis-parallel), 0.35 mm step, with a
// random start sample k0.
kernels::Ray randomRay(std::mt19937& rng, const Volume& vol, int64_t& k0) {
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n(0, 1);
  glm::dvec3 dir(n(rng), n(rng), n(rng));
  if (rng() % 5 == 0) dir.y = 0;
  dir /= std::sqrt(glm::dot(dir, dir));
  const double x = u(rng) * (vol.dims.x - 1), y = u(rng) * (vol.dims.y - 1);
  const double z = u(rng) * (vol.dims.z - 1);
  const kernels::Ray r = rayFromVoxel(vol, {x, y, z}, dir, 3.0, int64_t(rng() % 200));
  k0 = r.count ? int64_t(rng() % uint64_t(r.count + 1)) : 0;
  return r;
}

// Random blobs under the colon preset and under a function whose first visible value is higher, so
// that more of the blobs' edges are non-space but transparent.
// With `bricked`, the kernels read the samples from SampleBricks.
struct BlobScene {
  std::shared_ptr<Volume> volume;
  TransferLut lut;
  CellGrid cells;
  SampleBricks bricks;
  kernels::Grid grid;
  BlobScene(uint32_t seed, const TransferFunction& tf, bool bricked = false)
      : volume(makeRandomBlobs(seed, {40, 32, 30}, {0.7, 0.8, 1.0})) {
    lut.build(tf, 0.35);
    cells.classify(*volume, lut, 1);
    if (bricked) bricks.build(*volume, 1);
    grid = kernels::makeGrid(*volume, cells, lut, nullptr, bricked ? &bricks : nullptr);
  }
  ClearWalk walk(int maxSamples) const { return ClearWalk{.maxSamples = maxSamples}; }
};

TransferFunction higherThreshold() {
  return TransferFunction(
      {{-1024, 0, 0, 0, 0}, {-300, 0, 0, 0, 0}, {-100, 0.6, 0.9, 0.5, 0.4}, {3071, 1, 1, 1, 1}});
}

TEST(ClearWalk, PacketWalkGivesTheScalarWalksSamplesAndCountsOnEveryTarget) {
  std::mt19937 rng(7);
  uint64_t moved = 0, walked = 0;
  for (int scene = 0; scene < 4; ++scene) {
    const bool bricked = scene >= 2;  // the samples from SampleBricks
    SCOPED_TRACE(bricked ? "bricked samples" : "linear samples");
    const BlobScene s(uint32_t(60 + scene % 2),
                      scene % 2 == 0 ? TransferFunction::colonoscopyPreset() : higherThreshold(), bricked);
    ASSERT_EQ(s.grid.bricked, bricked);
    ASSERT_TRUE(kernels::packetsSupport(s.grid));
    for (int64_t target : kernels::packetTargets()) {
      kernels::forcePacketTarget(target);
      SCOPED_TRACE(kernels::packetTargetName());
      const int lanes = kernels::packetWidth();
      for (int maxSamples : {1, 2, 3, 5, 16, 40}) {
        const ClearWalk w = s.walk(maxSamples);
        for (int packet = 0; packet < 60; ++packet) {
          const int n = 1 + int(rng() % uint32_t(lanes));
          kernels::Ray rays[kernels::kMaxPacketLanes];
          int64_t k0[kernels::kMaxPacketLanes], packed[kernels::kMaxPacketLanes];
          bool walk[kernels::kMaxPacketLanes];
          for (int i = 0; i < n; ++i) {
            rays[i] = randomRay(rng, *s.volume, k0[i]);
            walk[i] = rng() % 4 != 0;
            packed[i] = k0[i];
          }
          kernels::Counters packetCount, scalarCount;
          walkClearPacket(s.grid, rays, packed, walk, n, w, packetCount);
          for (int i = 0; i < n; ++i) {
            const int64_t scalar = walk[i] ? walkClearSamples(s.grid, rays[i], k0[i], w, scalarCount) : k0[i];
            ASSERT_EQ(packed[i], scalar) << "lane " << i << " of " << n << ", from " << k0[i];
            walked += walk[i];
            moved += scalar > k0[i];
          }
          EXPECT_EQ(packetCount.samples, scalarCount.samples);
          EXPECT_EQ(packetCount.cellChecks, scalarCount.cellChecks);
        }
      }
    }
    kernels::forcePacketTarget(0);
  }
  EXPECT_GT(moved, walked / 10) << "the walk should move a good share of the starts";
}

// Integrating from the walked sample composites nothing less: the same colour bytes and depth as from
// the start, and the walk stops only before a sample not below the clear value (or at its limit).
TEST(ClearWalk, IntegratingFromTheWalkedSampleGivesThePixelOfTheStart) {
  std::mt19937 rng(11);
  const kernels::Shading sh{0.98f};
  uint64_t moved = 0, visible = 0, rays = 0;
  for (int scene = 0; scene < 2; ++scene) {
    const BlobScene s(uint32_t(70 + scene),
                      scene == 0 ? TransferFunction::colonoscopyPreset() : higherThreshold());
    const ClearWalk w = s.walk(24);
    for (int i = 0; i < 1500; ++i) {
      int64_t k0 = 0;
      const kernels::Ray r = randomRay(rng, *s.volume, k0);
      kernels::Counters c;
      const int64_t k = walkClearSamples(s.grid, r, k0, w, c);
      ASSERT_GE(k, k0);
      ASSERT_LE(k, r.count);
      for (int64_t j = k0; j < k; ++j)
        ASSERT_LT(kernels::trilinear(s.grid, kernels::sampleAt(s.grid, r, j)), s.grid.segmentClearBelow)
            << "ray " << i << " walked past sample " << j;
      // The walk stopped at the sample after k (or at k0 itself) unless it reached its limit or the end.
      const auto value = [&](int64_t j) {
        return kernels::trilinear(s.grid, kernels::sampleAt(s.grid, r, j));
      };
      const int64_t stop = k == k0 && k0 < r.count && !(value(k0) < s.grid.segmentClearBelow) ? k0 : k + 1;
      if (stop < r.count && stop < k0 + w.maxSamples) {
        EXPECT_FALSE(value(stop) < s.grid.segmentClearBelow) << "ray " << i;
      }
      kernels::Accum fromStart, fromWalk;
      kernels::Counters c1, c2;
      const auto none = [](int64_t, const kernels::Loc&) {};
      kernels::integrateExact<false>(s.grid, r, k0, sh, fromStart, c1, none);
      kernels::integrateExact<false>(s.grid, r, k, sh, fromWalk, c2, none);
      ASSERT_EQ(std::memcmp(&fromStart.argb, &fromWalk.argb, sizeof fromStart.argb), 0) << "ray " << i;
      ASSERT_TRUE(fromStart.depth == fromWalk.depth ||
                  (std::isinf(fromStart.depth) && std::isinf(fromWalk.depth)))
          << "ray " << i;
      EXPECT_EQ(c1.composited, c2.composited) << "ray " << i;
      ++rays;
      moved += k > k0;
      visible += std::isfinite(fromStart.depth) && k > k0;
    }
  }
  EXPECT_GT(moved, rays / 10);
  EXPECT_GT(visible, rays / 50) << "walked rays that still meet a visible segment";
}

// On the phantom, preview with and without the walk: the same colour, depth and composited segments,
// with packets and without, perspective and parallel, shaded or not, linear or bricked samples.
TEST(ClearWalk, PreviewIsTheSameFrameWithAndWithoutTheWalk) {
  ColonPhantomOptions o;
  o.dims = {125, 75, 100};
  const ColonPhantom phantom = makeColonPhantom(o);
  Renderer r;
  r.setVolume(std::make_shared<Volume>(phantom.volume));
  r.setTransferFunction(TransferFunction::colonoscopyPreset());
  const auto& path = phantom.centerline;
  for (size_t i = 0; i + 6 < path.size(); i += path.size() / 3)
    for (bool parallel : {false, true})
      for (bool packets : {true, false})
        for (bool shade : {true, false})
          for (bool bricked : {false, true}) {
            const Camera cam = parallel ? parallelLookAt(path[i], path[i + 5], 30.0)
                                        : perspectiveLookAt(path[i], path[i + 5]);
            RenderSettings s;
            s.mode = RenderMode::Preview;
            s.width = 80, s.height = 64;
            s.packets = packets, s.shading = shade, s.brickedSamples = bricked;
            Image with, without;
            FrameStats a, b;
            r.render(cam, s, with, a);
            s.corridor.clearWalkSamples = 0;
            r.render(cam, s, without, b);
            const std::string what = std::string(parallel ? "parallel" : "perspective") +
                                     (packets ? " packets" : "") + (shade ? " shaded" : "") +
                                     (bricked ? " bricked" : "");
            EXPECT_EQ(with.rgba, without.rgba) << what;
            for (size_t p = 0; p < with.depth.size(); ++p)
              ASSERT_TRUE(with.depth[p] == without.depth[p] ||
                          (std::isinf(with.depth[p]) && std::isinf(without.depth[p])))
                  << what << ", pixel " << p;
            EXPECT_EQ(a.colourLookups, b.colourLookups) << what;
            EXPECT_EQ(a.shadedSamples, b.shadedSamples) << what;
            EXPECT_EQ(a.cellsProjected, b.cellsProjected) << what;
            EXPECT_EQ(a.raysTraversedSpace, b.raysTraversedSpace) << what;
          }
}

}  // namespace
}  // namespace corridor::test
