// Corridor footprints: the parallel template covers exactly the pixels whose centres fall inside the
// projected hexagon; the perspective outline contains every pixel whose ray enters the cell.
#include "renderer/footprint.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <set>

#include "test_scenes.h"

namespace corridor::test {
namespace {

using PixelSet = std::set<std::pair<int, int>>;

// Independent reference: a pixel centre is inside the projected cell when it lies on the inner side
// of every line through two projected corners that has all 8 corners on one side (a hull edge).
bool insideProjectedCorners(const glm::dvec2 p[8], glm::dvec2 q) {
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 8; ++b) {
      if (a == b || glm::length(p[b] - p[a]) < 1e-12) continue;
      glm::dvec2 e = p[b] - p[a];
      bool allLeft = true;
      for (int c = 0; c < 8; ++c) allLeft &= (e.x * (p[c].y - p[a].y) - e.y * (p[c].x - p[a].x)) >= -1e-9;
      if (allLeft && (e.x * (q.y - p[a].y) - e.y * (q.x - p[a].x)) < -1e-9) return false;
    }
  return true;
}

TEST(Footprint, ParallelTemplateCoversExactlyTheHexagon) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1), w(3, 40), sp(0.5, 3.0);
  int checkedPixels = 0;
  for (int trial = 0; trial < 200; ++trial) {
    glm::dvec3 spacing(sp(rng), sp(rng), sp(rng));
    glm::dvec3 fwd(u(rng), u(rng), u(rng));
    if (glm::length(fwd) < 0.1) continue;
    Camera cam = parallelLookAt({0, 0, 0}, fwd, w(rng));
    CameraFrame frame(cam, 64, 48);
    FootprintTemplate tmpl;
    tmpl.build(frame, spacing);
    glm::ivec3 cell(int(10 * u(rng)), int(10 * u(rng)), int(10 * u(rng)));
    glm::dvec3 corners[8];
    cellCornersWorld(glm::dvec3(0), spacing, cell, corners);
    glm::dvec2 projected[8];
    for (int c = 0; c < 8; ++c) frame.project(corners[c], projected[c]);
    PixelSet got, want;
    PixelRect all{0, 0, 64, 48};
    rasterizeOutline(tmpl.placedAt(projected[0]), all, 0.0, [&](int x, int y) { got.insert({x, y}); });
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x) {
        glm::dvec2 q(x + 0.5, y + 0.5);
        // Skip centres within rounding distance of an edge: both answers are right there.
        bool in = insideProjectedCorners(projected, q);
        bool inShrunk = true, inGrown = false;
        {
          ConvexOutline o = convexHull(projected, 8);
          bool a = false, b = false;
          rasterizeOutline(o, PixelRect{x, y, x + 1, y + 1}, -1e-7, [&](int, int) { a = true; });
          rasterizeOutline(o, PixelRect{x, y, x + 1, y + 1}, 1e-7, [&](int, int) { b = true; });
          inShrunk = a;
          inGrown = b;
        }
        if (inShrunk != inGrown) continue;
        if (in) want.insert({x, y});
        ++checkedPixels;
        EXPECT_EQ(got.count({x, y}) > 0, in) << "trial " << trial << " pixel " << x << "," << y;
      }
  }
  EXPECT_GT(checkedPixels, 100000);
}

// Edge 1 is a single cell; edge 3 the block of 3x3x3 cells projected with CorridorSettings::blockCells = 3.
class PerspectiveBlock : public ::testing::TestWithParam<int> {};

TEST_P(PerspectiveBlock, OutlineContainsEveryPixelWhoseRayEntersTheBlock) {
  const int edge = GetParam();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1, 1), sp(0.4, 2.0);
  int hits = 0;
  for (int trial = 0; trial < 300; ++trial) {
    glm::dvec3 spacing(sp(rng), sp(rng), sp(rng));
    glm::ivec3 cell(trial % 3, (trial / 3) % 2, 0);  // cells away from the grid origin too
    glm::dvec3 centre = (glm::dvec3(cell) + 0.5 * edge) * spacing;
    // Eye 1.5 to 30 cell sizes away, looking roughly at the cell.
    glm::dvec3 dir = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)) + glm::dvec3(1e-3));
    double dist = (1.5 + 28.5 * (0.5 + 0.5 * u(rng))) * edge * glm::length(spacing);
    glm::dvec3 eye = centre + dir * dist;
    Camera cam = perspectiveLookAt(eye, centre + glm::dvec3(u(rng), u(rng), u(rng)) * 0.5,
                                   20 + 120 * (0.5 + 0.5 * u(rng)));
    CameraFrame frame(cam, 80, 60);
    ConvexOutline outline;
    if (!CellProjector(frame, glm::dvec3(0), spacing).projectBlock(cell, edge, outline)) continue;
    PixelSet covered;
    rasterizeOutline(outline, PixelRect{0, 0, 80, 60}, 1e-6, [&](int x, int y) { covered.insert({x, y}); });
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 80; ++x) {
        glm::dvec3 o, d;
        frame.ray(x + 0.5, y + 0.5, o, d);
        // Slab test in world space against the block's box.
        double t0 = 0, t1 = 1e300;
        for (int a = 0; a < 3; ++a) {
          double lo = cell[a] * spacing[a], hi = (cell[a] + edge) * spacing[a];
          if (d[a] == 0) {
            if (o[a] < lo || o[a] > hi) t0 = 2e300;
            continue;
          }
          double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
          t0 = std::max(t0, std::min(ta, tb));
          t1 = std::min(t1, std::max(ta, tb));
        }
        if (t0 < t1 - 1e-9 * (1 + t1)) {
          ++hits;
          EXPECT_TRUE(covered.count({x, y})) << "trial " << trial << ": ray of pixel " << x << "," << y
                                             << " enters the block but is outside the footprint";
        }
      }
  }
  EXPECT_GT(hits, 1000);
}

INSTANTIATE_TEST_SUITE_P(Edges, PerspectiveBlock, ::testing::Values(1, 3));

}  // namespace
}  // namespace corridor::test
