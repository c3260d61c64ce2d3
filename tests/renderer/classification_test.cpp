// Cell classification must be conservative: a cell marked space can never hold a sample with
// non-zero opacity, whatever the volume and transfer function.
#include <gtest/gtest.h>

#include <iostream>

#include "renderer/cell_grid.h"
#include "renderer/ray_kernels.h"
#include "test_scenes.h"

namespace corridor::test {
namespace {

TEST(Classification, ConservativeOnRandomVolumesAndTransferFunctions) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  size_t spaceSeen = 0, nonSpaceSeen = 0;
  for (int trial = 0; trial < 20; ++trial) {
    auto vol = makeVolume({9, 8, 7}, {1, 1, 1}, 0);
    std::uniform_int_distribution<int> value(-1100, 400);
    for (auto& v : vol->hu) v = int16_t(value(rng));
    // Opacity zero except on one or two random HU windows, some only 1 HU wide.
    std::vector<ControlPoint> pts{{-2000, 0, 0, 0, 0}};
    double at = -1000 + 1200 * u(rng);
    double width = trial % 3 == 0 ? 1.0 : 5 + 200 * u(rng);
    pts.push_back({at, 0, 1, 1, 1});
    pts.push_back({at + width * 0.5, 0.2 + 0.8 * u(rng), 1, 1, 1});
    pts.push_back({at + width, 0, 1, 1, 1});
    pts.push_back({3000, 0, 0, 0, 0});
    TransferFunction tf(pts);
    TransferLut lut;
    lut.build(tf, 0.5);
    CellGrid cells;
    cells.classify(*vol, lut, 1);
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < 7; ++j)
        for (int i = 0; i < 8; ++i) {
          int lo = 40000, hi = -40000;
          for (int c = 0; c < 8; ++c) {
            int v = vol->at(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
            lo = std::min(lo, v);
            hi = std::max(hi, v);
          }
          bool anyOpaque = false;
          // Every value an interpolated sample can take lies in [lo, hi].
          for (double v = lo; v <= hi && !anyOpaque; v += 0.25) anyOpaque = tf.opacityAt(v) > 0;
          if (cells.isSpace(i, j, k)) {
            ++spaceSeen;
            EXPECT_FALSE(anyOpaque) << "cell " << i << "," << j << "," << k << " marked space but range ["
                                    << lo << "," << hi << "] has opacity";
          } else {
            ++nonSpaceSeen;
          }
        }
  }
  EXPECT_GT(spaceSeen, 100u);
  EXPECT_GT(nonSpaceSeen, 100u);
}

// Some pair of whole HU in [lo, hi] reads a segment-table entry with opacity: such a range is not space.
bool someSegmentVisible(const TransferLut& lut, int lo, int hi) {
  CellGrid none;
  const kernels::Grid g = kernels::makeGrid(Volume{}, none, lut, nullptr);
  std::vector<int> values;
  for (int v = lo; v <= hi; v += std::max(1, (hi - lo) / 64)) values.push_back(v);
  for (int d = 0; d <= 8; ++d) values.insert(values.end(), {std::min(hi, lo + d), std::max(lo, hi - d)});
  for (int a : values)
    for (int b : values)
      if (kernels::segmentSample(g, float(a), float(b))[0] > 0.f) return true;
  return false;
}

// The codes follow the definition exactly (a cell is space exactly when TransferLut::spaceOver holds its
// voxel range), with 1 to 6 transparent runs in the table: classify compares against up to 4 ranges
// directly and falls back to spaceOver for more. Values reach both int16 ends. A cell that the uniform
// margin (transparentOver(lo - m, hi + m), m one node spacing + 1 HU) made space stays space, unless
// a segment within its range does have opacity (values clamped to a last node the nudged node scale
// never quite reaches, where the margin was wrong).
TEST(Classification, CodesFollowTheDefinitionForAnyNumberOfTransparentRuns) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0, 1);
  size_t marginWrong = 0;
  for (int trial = 0; trial < 24; ++trial) {
    auto vol = makeVolume({11, 6, 5}, {1, 1, 1}, 0);
    std::uniform_int_distribution<int> value(-1200, 500);
    for (auto& v : vol->hu) v = int16_t(rng() % 17 == 0 ? (rng() % 2 ? -32768 : 32767) : value(rng));
    // Opaque windows separate transparent runs: k windows leave k + 1 runs (fewer if one touches an end).
    const int windows = trial % 6;
    std::vector<ControlPoint> pts{{-1200, 0, 0, 0, 0}};
    double at = -1150;
    for (int w = 0; w < windows; ++w) {
      at += 20 + 200 * u(rng);
      double width = trial % 4 == 0 ? 1.0 : 2 + 60 * u(rng);
      pts.push_back({at, 0, 1, 1, 1});
      pts.push_back({at + width * 0.5, 0.2 + 0.8 * u(rng), 1, 1, 1});
      pts.push_back({at + width, 0, 1, 1, 1});
      at += width;
    }
    pts.push_back({600, trial % 5 == 0 ? 0.5 : 0.0, 1, 1, 1});
    TransferLut lut;
    lut.build(TransferFunction(pts), 0.5);
    CellGrid cells;
    cells.classify(*vol, lut, 1);
    size_t space = 0;
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 10; ++i) {
          int lo = 40000, hi = -40000;
          for (int c = 0; c < 8; ++c) {
            int v = vol->at(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
            lo = std::min(lo, v);
            hi = std::max(hi, v);
          }
          const bool expected = lut.spaceOver(lo, hi);
          if (!expected && lut.transparentOver(lo - lut.classifyMarginHu, hi + lut.classifyMarginHu)) {
            ASSERT_TRUE(someSegmentVisible(lut, lo, hi))
                << "trial " << trial << " range [" << lo << "," << hi << "] is no longer space";
            ++marginWrong;
          }
          ASSERT_EQ(cells.isSpace(i, j, k), expected) << "trial " << trial << " cell " << i << "," << j << ","
                                                      << k << " range [" << lo << "," << hi << "]";
          space += expected;
        }
    EXPECT_EQ(cells.spaceCells(), space);
  }
  std::cout << marginWrong << " cells the uniform margin called space read a visible segment\n";
}

TEST(Classification, ReclassifiesOnlyWhenTheOpacityPartChanges) {
  auto vol = makeRandomBlobs(3, {20, 20, 20}, {1, 1, 1});
  Renderer r;
  r.setVolume(vol);
  TransferFunction tf = TransferFunction::colonoscopyPreset();
  r.setTransferFunction(tf);
  Camera c = perspectiveLookAt({10, -30, 10}, {10, 10, 10});
  FrameStats s;
  renderWith(r, c, RenderMode::Preview, 16, 16, true, 0, &s);
  EXPECT_TRUE(s.ranClassification);
  renderWith(r, c, RenderMode::Preview, 16, 16, true, 0, &s);
  EXPECT_FALSE(s.ranClassification) << "nothing changed";
  r.setTransferFunction(tf);  // the viewer hands over the same function every frame
  renderWith(r, c, RenderMode::Preview, 16, 16, true, 0, &s);
  EXPECT_FALSE(s.ranClassification) << "same function set again";
  std::vector<ControlPoint> recoloured = tf.points();
  for (auto& p : recoloured) p.g = 0.1;
  r.setTransferFunction(TransferFunction(recoloured));
  renderWith(r, c, RenderMode::Preview, 16, 16, true, 0, &s);
  EXPECT_FALSE(s.ranClassification) << "only colours changed";
  r.setTransferFunction(tf.shifted(150));
  renderWith(r, c, RenderMode::Preview, 16, 16, true, 0, &s);
  EXPECT_TRUE(s.ranClassification) << "the opacity ramp moved";
}

TEST(Classification, BrickDistancesKeepAOneCellMargin) {
  auto vol = makeVolume({40, 40, 40}, {1, 1, 1}, -1000);
  // One opaque voxel at (25, 20, 20) makes cells x 24..25, y and z 19..20 non-space. With the
  // one-cell margin, bricks (of 4 cells) x 5..6 and y, z 4..5 are occupied: brick x 5 (cells 20..23)
  // holds no non-space cell itself, but cell 24 is within one cell of it.
  vol->hu[vol->index(25, 20, 20)] = 100;
  TransferLut lut;
  lut.build(TransferFunction::colonoscopyPreset(), 0.5);
  CellGrid cells;
  cells.classify(*vol, lut, 2);
  EXPECT_EQ(cells.cellCount() - cells.spaceCells(), 8u);
  EXPECT_TRUE(cells.isSpace(23, 20, 20));
  EXPECT_FALSE(cells.isSpace(24, 20, 20));
  EXPECT_EQ(cells.brickDistance(6, 5, 5), 0);
  EXPECT_EQ(cells.brickDistance(5, 5, 5), 0) << "margin cell 24 is non-space";
  EXPECT_EQ(cells.brickDistance(4, 5, 5), 1);
  EXPECT_EQ(cells.brickDistance(0, 0, 0), 5);  // Chebyshev distance to brick (5, 4, 4)
  EXPECT_EQ(cells.brickDistance(9, 9, 9), 4);  // to (6, 5, 5)
  EXPECT_EQ(cells.brickDistance(9, 0, 9), 4);  // to (6, 4, 5)
}

}  // namespace
}  // namespace corridor::test
