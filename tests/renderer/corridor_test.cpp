// The corridor's pieces on their own (renderer/corridor.h): the distance buffer keeps the first
// footprint over a pixel, the start rule on hand-made rays and cells, and the projection of one cell
// filling the pixels whose centres (parallel) or rays (perspective) meet it.
#include "renderer/corridor.h"

#include <gtest/gtest.h>

#include <cstring>
#include <glm/geometric.hpp>
#include <limits>
#include <random>
#include <set>

#include "test_scenes.h"

namespace corridor::test {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A ray along +x through the middle of voxel row (y, z) = (5.5, 5.5) of a 1 mm grid, from x = 2, with
// a 0.5 mm step: sample k lies at x = 2 + k / 2, and sample 0 is 10 mm from the eye.
kernels::Ray rayAlongX() {
  kernels::Ray r{};
  r.ox = 2.f, r.oy = 5.5f, r.oz = 5.5f;
  r.dx = 1.f, r.dy = 0.f, r.dz = 0.f;
  r.idx = 1.f, r.idy = kInf, r.idz = kInf;
  r.step = 0.5f, r.invStep = 2.f;
  r.lx = -1.f, r.ly = 0.f, r.lz = 0.f;
  r.tEnter = 10.0;
  r.count = 35;  // up to x = 19
  return r;
}

struct CorridorPieces : ::testing::Test {
  std::shared_ptr<Volume> volume = makeVolume({20, 20, 20}, {1.0, 1.0, 1.0}, -1000);
  Camera camera = parallelLookAt({-10, 10, 10}, {0, 10, 10}, 16.0);  // looking along +x
  CameraFrame frame{camera, 64, 64};
  glm::dvec3 boxLo{0.0}, boxHi{19.0};

  CorridorFrame corridorWith(double guardVoxels, int blockCells = 1,
                             CorridorStart start = CorridorStart::OwnEntry) const {
    CorridorSettings s;
    s.guardVoxels = guardVoxels;
    s.blockCells = blockCells;
    s.start = start;
    return CorridorFrame(frame, *volume, boxLo, boxHi, s);
  }
};

DistanceEntry ownEntry(int x, int y, int z) {
  DistanceEntry e;
  e.kind = DistanceEntry::kOwnEntry;
  e.cx = int16_t(x), e.cy = int16_t(y), e.cz = int16_t(z);
  return e;
}

DistanceEntry reuse(float startMm) {
  DistanceEntry e;
  e.kind = DistanceEntry::kReuse;
  e.startMm = startMm;
  return e;
}

TEST(DistanceBuffer, KeepsTheFirstFootprintAndNeverChangesARenderedPixel) {
  DistanceBuffer b;
  b.reset(PixelRect{8, 4, 12, 7});
  for (int y = 4; y < 7; ++y)
    for (int x = 8; x < 12; ++x) EXPECT_EQ(b.at(x, y).kind, DistanceEntry::kUnknown);
  EXPECT_TRUE(b.fillIfUnknown(9, 5, ownEntry(1, 2, 3)));
  EXPECT_FALSE(b.fillIfUnknown(9, 5, ownEntry(7, 7, 7))) << "a later footprint must not overwrite";
  EXPECT_EQ(b.at(9, 5).cx, 1);
  EXPECT_EQ(b.at(9, 5).cz, 3);
  const DistanceEntry taken = b.take(9, 5);
  EXPECT_EQ(taken.kind, DistanceEntry::kOwnEntry);
  EXPECT_EQ(taken.cy, 2);
  EXPECT_EQ(b.at(9, 5).kind, DistanceEntry::kDone);
  EXPECT_FALSE(b.fillIfUnknown(9, 5, reuse(3.f)));
  b.markDone(11, 6);
  EXPECT_FALSE(b.fillIfUnknown(11, 6, reuse(3.f)));
  EXPECT_EQ(b.take(10, 6).kind, DistanceEntry::kUnknown) << "neighbours are untouched";
  b.reset(PixelRect{8, 4, 12, 7});
  EXPECT_EQ(b.at(9, 5).kind, DistanceEntry::kUnknown) << "reset forgets the previous tile";
}

TEST_F(CorridorPieces, StartRuleSearchesWithoutAnEntry) {
  const CorridorFrame cf = corridorWith(1.0);
  const kernels::Ray ray = rayAlongX();
  EXPECT_TRUE(corridorStart(cf, ray, DistanceEntry{}).search);
  DistanceEntry done;
  done.kind = DistanceEntry::kDone;
  EXPECT_TRUE(corridorStart(cf, ray, done).search);
}

TEST_F(CorridorPieces, StartRuleOwnEntryStartsAGuardBeforeTheCell) {
  const kernels::Ray ray = rayAlongX();
  // Cell (8, 5, 5) begins at x = 8, 6 mm after sample 0: sample 12. A 1-voxel guard (1 mm) starts
  // 2 samples earlier, a 2-voxel guard 4 samples earlier, no guard at the cell itself.
  StartDecision d = corridorStart(corridorWith(1.0), ray, ownEntry(8, 5, 5));
  EXPECT_FALSE(d.search);
  EXPECT_EQ(d.k0, 10);
  EXPECT_EQ(corridorStart(corridorWith(0.0), ray, ownEntry(8, 5, 5)).k0, 12);
  EXPECT_EQ(corridorStart(corridorWith(2.0), ray, ownEntry(8, 5, 5)).k0, 8);
  // A 3x3x3 block starts one cell earlier: x = 7, sample 10, minus the guard.
  EXPECT_EQ(corridorStart(corridorWith(1.0, 3), ray, ownEntry(8, 5, 5)).k0, 8);
}

TEST_F(CorridorPieces, StartRuleSearchesWhenTheRayMissesItsProjectedCell) {
  // The footprint was a hair wide: this ray passes beside cell (8, 7, 5) and finds its own start.
  EXPECT_TRUE(corridorStart(corridorWith(1.0), rayAlongX(), ownEntry(8, 7, 5)).search);
  EXPECT_TRUE(corridorStart(corridorWith(1.0), rayAlongX(), ownEntry(8, 5, 3)).search);
}

TEST_F(CorridorPieces, StartRuleReusesTheFirstRaysDistance) {
  const CorridorFrame cf = corridorWith(1.0, 1, CorridorStart::ReuseDistance);
  const kernels::Ray ray = rayAlongX();
  // 13.2 mm from the eye is 3.2 mm after sample 0: the last sample at or before it is 6.
  StartDecision d = corridorStart(cf, ray, reuse(13.2f));
  EXPECT_FALSE(d.search);
  EXPECT_EQ(d.k0, 6);
  EXPECT_EQ(corridorStart(cf, ray, reuse(13.5f)).k0, 7);
}

TEST_F(CorridorPieces, StartRuleClampsToTheVolumeEntryAndEnd) {
  const kernels::Ray ray = rayAlongX();
  // The guard before a cell at the ray's first sample, and a reused distance in front of the volume,
  // both start at sample 0; a reused distance beyond the ray's end gives no samples.
  EXPECT_EQ(corridorStart(corridorWith(1.0), ray, ownEntry(2, 5, 5)).k0, 0);
  EXPECT_EQ(corridorStart(corridorWith(1.0), ray, reuse(4.f)).k0, 0);
  EXPECT_EQ(corridorStart(corridorWith(1.0), ray, reuse(100.f)).k0, ray.count);
}

TEST_F(CorridorPieces, ParallelCellProjectionFillsThePixelsInsideItsSquare) {
  // Looking along +x with 4 pixels per mm, cell (8, 9, 10) is the square y in [9, 10], z in [10, 11]:
  // 4 x 4 pixels, its edges on pixel borders.
  const CorridorFrame cf = corridorWith(1.0);
  const glm::ivec3 cell(8, 9, 10);
  DistanceBuffer buffer;
  buffer.reset(PixelRect{0, 0, 64, 64});
  FrameStats stats;
  projectCell(cf, rayAlongX(), cell, buffer, stats);
  // Reference: pixel centres strictly inside the projected square (no centre lies on its edges here).
  glm::dvec2 a, b;
  frame.project(volume->worldOf(glm::dvec3(cell)), a);
  frame.project(volume->worldOf(glm::dvec3(cell) + 1.0), b);
  std::set<std::pair<int, int>> want, got;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const double cx = x + 0.5, cy = y + 0.5;
      if (cx > std::min(a.x, b.x) && cx < std::max(a.x, b.x) && cy > std::min(a.y, b.y) &&
          cy < std::max(a.y, b.y))
        want.insert({x, y});
      const DistanceEntry& e = buffer.at(x, y);
      if (e.kind != DistanceEntry::kUnknown) {
        got.insert({x, y});
        EXPECT_EQ(e.kind, DistanceEntry::kOwnEntry);
        EXPECT_EQ(glm::ivec3(e.cx, e.cy, e.cz), cell);
      }
    }
  EXPECT_EQ(want.size(), 16u) << "a 1 mm cell at 4 px per mm";
  EXPECT_EQ(got, want);
  EXPECT_EQ(stats.cellsProjected, 1u);
  EXPECT_EQ(stats.footprintPixels, 16u);
  // A second cell over the same pixels fills nothing: the first footprint decided them.
  projectCell(cf, rayAlongX(), cell + glm::ivec3(3, 0, 0), buffer, stats);
  EXPECT_EQ(stats.cellsProjected, 2u);
  EXPECT_EQ(stats.footprintPixels, 16u);
}

TEST_F(CorridorPieces, ReuseDistanceFootprintCarriesTheFirstRaysEntryMinusTheGuard) {
  const CorridorFrame cf = corridorWith(1.0, 1, CorridorStart::ReuseDistance);
  DistanceBuffer buffer;
  buffer.reset(PixelRect{0, 0, 64, 64});
  FrameStats stats;
  projectCell(cf, rayAlongX(), glm::ivec3(8, 5, 5), buffer, stats);
  ASSERT_GT(stats.footprintPixels, 0u);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      if (buffer.at(x, y).kind != DistanceEntry::kUnknown) {
        EXPECT_EQ(buffer.at(x, y).kind, DistanceEntry::kReuse);
        // Entry at 6 mm after sample 0 (10 mm from the eye), minus the 1 mm guard.
        EXPECT_FLOAT_EQ(buffer.at(x, y).startMm, 15.f);
      }
}

TEST_F(CorridorPieces, PerspectiveCellProjectionCoversEveryPixelWhoseRayEntersTheCell) {
  const Camera persp = perspectiveLookAt({-6, 10.3, 10.6}, {10, 10.3, 10.6}, 60.0);
  const CameraFrame pf(persp, 96, 96);
  CorridorSettings s;
  const CorridorFrame cf(pf, *volume, boxLo, boxHi, s);
  const glm::ivec3 cell(9, 10, 10);
  DistanceBuffer buffer;
  buffer.reset(PixelRect{0, 0, 96, 96});
  FrameStats stats;
  projectCell(cf, rayAlongX(), cell, buffer, stats);
  int entering = 0, filled = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      glm::dvec3 o, d;
      pf.ray(x + 0.5, y + 0.5, o, d);
      // Slab test of the world ray against the cell's box.
      double t0 = 0, t1 = 1e30;
      for (int ax = 0; ax < 3; ++ax) {
        const double lo = double(cell[ax]), hi = lo + 1.0;
        const double ta = (lo - o[ax]) / d[ax], tb = (hi - o[ax]) / d[ax];
        t0 = std::max(t0, std::min(ta, tb));
        t1 = std::min(t1, std::max(ta, tb));
      }
      const bool enters = t0 <= t1;
      const bool isFilled = buffer.at(x, y).kind == DistanceEntry::kOwnEntry;
      entering += enters;
      filled += isFilled;
      EXPECT_TRUE(isFilled || !enters) << "pixel " << x << "," << y << " enters the cell";
    }
  EXPECT_GT(entering, 20) << "the cell should cover a few dozen pixels at this distance";
  EXPECT_LE(filled, entering + 2) << "the outline is the cell's: only rounding may add a pixel";
  EXPECT_EQ(stats.footprintPixels, uint64_t(filled));
}

TEST_F(CorridorPieces, HintsAreRefusedWhereThePreviousFrameSawAWall) {
  const Camera persp = perspectiveLookAt({1, 10, 10}, {10, 10, 10}, 60.0);
  const CameraFrame pf(persp, 32, 32);
  std::vector<float> sawSpace(32 * 32, kInf), sawWall(32 * 32, 0.5f);
  kernels::Grid g;
  HintCheck open{pf, pf, sawSpace.data(), g, 1.0, 2.0};
  HintCheck blocked{pf, pf, sawWall.data(), g, 1.0, 2.0};
  EXPECT_TRUE(previousFrameSawSpace(open, 16, 16, 5.0));
  EXPECT_FALSE(previousFrameSawSpace(blocked, 16, 16, 5.0)) << "the previous frame hit something at 0.5 mm";
}

// Random rays through random blobs: the search stops at integrateExact's first non-space sample, with
// integrateExact's checks and leaps, so integrating from there gives integrateExact's ray from sample 0.
TEST(SearchFirstNonSpace, StopsWhereIntegrateExactEntersAndSplitsItsWork) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n(0, 1);
  uint64_t leaps = 0, found = 0, none = 0;
  for (int scene = 0; scene < 3; ++scene) {
    auto vol = makeRandomBlobs(uint32_t(40 + scene), {40, 30, 26 + 4 * scene}, {0.7, 0.8, 1.0});
    TransferLut lut;
    lut.build(TransferFunction::colonoscopyPreset(), 0.35);
    CellGrid cells;
    cells.classify(*vol, lut, 1);
    const kernels::Grid g = kernels::makeGrid(*vol, cells, lut, nullptr);
    const kernels::Shading sh{0.98f};
    for (int i = 0; i < 400; ++i) {
      glm::dvec3 dir(n(rng), n(rng), n(rng));
      if (rng() % 5 == 0) dir.z = 0;  // an axis the ray does not move along
      dir /= std::sqrt(glm::dot(dir, dir));
      const double x = u(rng) * (vol->dims.x - 1), y = u(rng) * (vol->dims.y - 1);
      const double z = u(rng) * (vol->dims.z - 1);
      const kernels::Ray r = rayFromVoxel(*vol, {x, y, z}, dir, 5.0, 1 + int64_t(rng() % 300));

      kernels::Accum whole;
      kernels::Counters wholeCount;
      int64_t entered = r.count;
      kernels::Loc enteredCell{};
      kernels::integrateExact<false>(g, r, 0, sh, whole, wholeCount, [&](int64_t k, const kernels::Loc& l) {
        entered = k;
        enteredCell = l;
      });

      kernels::Loc cell{};
      kernels::Counters searchCount, restCount;
      const int64_t k = searchFirstNonSpace(g, r, cell, searchCount);
      ASSERT_EQ(k, entered) << "ray " << i;
      kernels::Accum rest;
      kernels::integrateExact<false>(g, r, integrationStart(r, k), sh, rest, restCount,
                                     [](int64_t, const kernels::Loc&) {});
      EXPECT_EQ(std::memcmp(&rest.argb, &whole.argb, sizeof rest.argb), 0) << "ray " << i;
      EXPECT_TRUE(rest.depth == whole.depth || (std::isinf(rest.depth) && std::isinf(whole.depth)));
      EXPECT_TRUE(rest.entry == whole.entry || (std::isinf(rest.entry) && std::isinf(whole.entry)));
      // Starting at the front sample k - 1 checks its cell once more.
      const uint64_t recheck = k > 0 && k < r.count ? 1 : 0;
      EXPECT_EQ(searchCount.cellChecks + restCount.cellChecks, wholeCount.cellChecks + recheck)
          << "ray " << i;
      EXPECT_EQ(searchCount.leaps + restCount.leaps, wholeCount.leaps) << "ray " << i;
      EXPECT_EQ(searchCount.samples, 0u) << "the search samples nothing";
      EXPECT_EQ(restCount.samples, wholeCount.samples);
      if (k < r.count) {
        EXPECT_EQ(glm::ivec3(cell.ix, cell.iy, cell.iz),
                  glm::ivec3(enteredCell.ix, enteredCell.iy, enteredCell.iz));
        ++found;
      } else {
        ++none;
      }
      leaps += searchCount.leaps;
    }
  }
  EXPECT_GT(found, 100u);
  EXPECT_GT(none, 20u) << "rays that meet no non-space cell";
  EXPECT_GT(leaps, 50u) << "the searches should leap across empty bricks";
}

}  // namespace
}  // namespace corridor::test
