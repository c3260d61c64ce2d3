// The pre-integrated segment table (TransferLut::segments): its entries against closed forms and a
// finely integrated reference, its zeros where the transfer function is zero, and cell classification
// staying conservative for segments (no segment between two space cells has any opacity).
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>

#include "renderer/cell_grid.h"
#include "renderer/ray_kernels.h"
#include "test_scenes.h"

namespace corridor::test {
namespace {

constexpr int kNodes = TransferLut::kSegmentNodes;

double nodeHu(const TransferLut& lut, int i) {
  return lut.segmentLoHu + double(i) * (double(lut.segmentHiHu) - double(lut.segmentLoHu)) / (kNodes - 1);
}

const TransferLut::Entry& node(const TransferLut& lut, int front, int back) {
  return lut.segments[size_t(front) * kNodes + size_t(back)];
}

// Opacity zero except on random windows (some 1 HU wide), random colours: zeros and visible runs in any mix.
TransferFunction randomWindows(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<ControlPoint> pts{{-1500, 0, 0, 0, 0}};
  double at = -1200;
  for (int w = 0, n = 1 + int(rng() % 3); w < n; ++w) {
    at += 20 + 400 * u(rng);
    const double width = rng() % 4 == 0 ? 1.0 : 5 + 200 * u(rng);
    pts.push_back({at, 0, u(rng), u(rng), u(rng)});
    pts.push_back({at + width * 0.5, 0.1 + 0.9 * u(rng), u(rng), u(rng), u(rng)});
    pts.push_back({at + width, 0, u(rng), u(rng), u(rng)});
    at += width;
  }
  pts.push_back({at + 100, rng() % 2 ? 0.0 : u(rng), u(rng), u(rng), u(rng)});
  return TransferFunction(pts);
}

TEST(SegmentTable, SpansTheNonConstantPartOfTheFunction) {
  TransferLut lut;
  lut.build(TransferFunction::colonoscopyPreset(), 0.35);
  const auto t0 = std::chrono::steady_clock::now();
  lut.build(TransferFunction::colonoscopyPreset(), 0.35, 1);
  std::cout << "colon preset tables built in "
            << std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()
            << " ms on one thread\n";
  EXPECT_EQ(lut.segmentLoHu, -1024.f);
  EXPECT_EQ(lut.segmentHiHu, 400.f);
  ASSERT_EQ(lut.segments.size(), size_t(kNodes) * kNodes);
  // Leading and trailing equal points are dropped: the function is constant there.
  lut.build(
      TransferFunction({{-3000, 0, 0, 0, 0}, {-900, 0, 0, 0, 0}, {-100, 1, 1, 1, 1}, {3000, 1, 1, 1, 1}}),
      0.5);
  EXPECT_EQ(lut.segmentLoHu, -900.f);
  EXPECT_EQ(lut.segmentHiHu, -100.f);
  EXPECT_GE(double(lut.classifyMarginHu), 800.0 / (kNodes - 1)) << "the margin covers one node spacing";
  // The last node is reached exactly, never passed: its weight stays within [0, 1].
  EXPECT_LE((lut.segmentHiHu - lut.segmentLoHu) * lut.segmentNodesPerHu, float(kNodes - 1));
}

// A segment of constant value: opacity 1 - exp(-extinction step) = 1 - (1 - opacity)^step at whole HU,
// colour weighted by it.
TEST(SegmentTable, ConstantSegmentsFollowTheOpacityCorrection) {
  const TransferFunction tf = TransferFunction::colonoscopyPreset();
  for (double step : {0.1, 0.35, 1.0}) {
    TransferLut lut;
    lut.build(tf, step);
    for (int i : {0, 50, 60, 100, 150, 200, 255}) {
      const double hu = nodeHu(lut, i);
      // The table's extinction and colour are sampled at whole HU and linear in between.
      const double lo = std::floor(hu), t = hu - lo;
      auto extinction = [&tf](double h) { return -std::log1p(-std::min(tf.opacityAt(h), 1.0 - 1e-6)); };
      const double mu = extinction(lo) + t * (extinction(lo + 1) - extinction(lo));
      const double alpha = 1.0 - std::exp(-mu * step);
      const TransferLut::Entry& e = node(lut, i, i);
      EXPECT_NEAR(e.alpha, alpha, 2e-5) << "step " << step << " HU " << hu;
      const auto c0 = tf.colourAt(lo), c1 = tf.colourAt(lo + 1);
      EXPECT_NEAR(e.red, alpha * (c0[0] + t * (c1[0] - c0[0])), 2e-5) << "step " << step << " HU " << hu;
      EXPECT_NEAR(e.blue, alpha * (c0[2] + t * (c1[2] - c0[2])), 2e-5) << "step " << step << " HU " << hu;
    }
  }
}

// Entries against the integral composited from 20000 pieces at their midpoints (the table takes the
// transmittance exactly and at least 16 pieces for the colour).
TEST(SegmentTable, EntriesMatchAFinelyIntegratedReference) {
  std::mt19937 rng(5);
  std::vector<TransferFunction> tfs{TransferFunction::colonoscopyPreset(),
                                    TransferFunction::bronchoscopyPreset()};
  for (int i = 0; i < 3; ++i) tfs.push_back(randomWindows(rng));
  double worst = 0;
  for (size_t t = 0; t < tfs.size(); ++t) {
    const TransferFunction& tf = tfs[t];
    const double tolerance = 1e-3;
    for (double step : {0.35, 1.2}) {
      TransferLut lut;
      lut.build(tf, step);
      for (int pair = 0; pair < 40; ++pair) {
        const int a = int(rng() % kNodes), b = pair < 8 ? a : int(rng() % kNodes);
        const TransferLut::Entry ref =
            TransferLut::integrateSegment(tf, nodeHu(lut, a), nodeHu(lut, b), step, 20000);
        const TransferLut::Entry& e = node(lut, a, b);
        const float got[4] = {e.alpha, e.red, e.green, e.blue},
                    want[4] = {ref.alpha, ref.red, ref.green, ref.blue};
        for (int ch = 0; ch < 4; ++ch) {
          EXPECT_NEAR(got[ch], want[ch], tolerance)
              << "function " << t << " nodes " << a << "," << b << " channel " << ch << " step " << step;
          worst = std::max(worst, double(std::fabs(got[ch] - want[ch])));
        }
        EXPECT_LE(e.red, e.alpha);
        EXPECT_EQ(e.alpha, node(lut, b, a).alpha) << "opacity does not depend on the direction";
      }
    }
  }
  std::cout << "largest table error against the 20000-piece integral: " << worst << "\n";
}

// Front to back: a segment from air into the wall is darker than the same segment leaving it, because
// the far part is seen through the near part.
TEST(SegmentTable, ColourDependsOnTheDirection) {
  const TransferFunction tf({{-1000, 0, 0, 0, 0}, {-500, 0.9, 1, 0, 0}, {0, 0.9, 0, 0, 1}});
  const TransferLut::Entry in = TransferLut::integrateSegment(tf, -500, 0, 2.0, 4000);
  const TransferLut::Entry out = TransferLut::integrateSegment(tf, 0, -500, 2.0, 4000);
  EXPECT_FLOAT_EQ(in.alpha, out.alpha);
  EXPECT_GT(in.red, out.red + 0.1);
  EXPECT_GT(out.blue, in.blue + 0.1);
}

// Node pairs whose whole value span is transparent are exactly zero, and those reaching a visible
// whole HU value are not.
TEST(SegmentTable, ZeroExactlyWhereTheFunctionIsZero) {
  std::mt19937 rng(3);
  size_t zeros = 0, visible = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const TransferFunction tf = randomWindows(rng);
    TransferLut lut;
    lut.build(tf, 0.35);
    for (int pair = 0; pair < 4000; ++pair) {
      const int a = int(rng() % kNodes);
      const int b = pair % 2 ? int(rng() % kNodes) : std::min(kNodes - 1, a + int(rng() % 7));
      const double lo = std::min(nodeHu(lut, a), nodeHu(lut, b)),
                   hi = std::max(nodeHu(lut, a), nodeHu(lut, b));
      // The table's function is linear between whole HU: zero over [lo, hi] when zero at every whole HU
      // from floor(lo) to ceil(hi).
      bool transparent = true;
      for (double h = std::floor(lo); h <= std::ceil(hi) && transparent; h += 1)
        transparent = tf.opacityAt(h) == 0;
      const TransferLut::Entry& e = node(lut, a, b);
      if (transparent) {
        ++zeros;
        EXPECT_EQ(e.alpha, 0.f);
        EXPECT_EQ(e.red + e.green + e.blue, 0.f);
      } else if (lo != hi) {
        ++visible;
        // Interior visible values show where the table's 64 pieces are under 1 HU long.
        bool interior = false;
        if (hi - lo > 64) continue;
        for (double h = std::ceil(lo + 1); h <= std::floor(hi - 1) && !interior; h += 1)
          interior = tf.opacityAt(h) > 0;
        if (interior) {
          EXPECT_GT(e.alpha, 0.f) << "nodes " << a << "," << b;
        }
      }
    }
  }
  EXPECT_GT(zeros, 1000u);
  EXPECT_GT(visible, 1000u);
}

// Two consecutive samples in space cells (cells that share a voxel, as consecutive samples at a step
// under one voxel do) give a segment of exactly zero opacity and colour: the skipping kernel may drop it.
TEST(SegmentTable, SegmentsBetweenSpaceCellsAreTransparent) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(0, 1), offset(-0.99f, 0.99f);
  size_t checked = 0, nonSpace = 0;
  for (int trial = 0; trial < 12; ++trial) {
    auto vol = trial % 2 ? makeRandomBlobs(uint32_t(trial), {20, 18, 16}, {0.8, 0.8, 1.0})
                         : makeVolume({12, 11, 10}, {1, 1, 1}, 0);
    if (trial % 2 == 0) {
      std::uniform_int_distribution<int> value(-1300, 600);
      for (auto& v : vol->hu) v = int16_t(value(rng));
    }
    const TransferFunction tf = randomWindows(rng);
    TransferLut lut;
    lut.build(tf, 0.35);
    CellGrid cells;
    cells.classify(*vol, lut, 1);
    const kernels::Grid g = kernels::makeGrid(*vol, cells, lut, nullptr);
    const glm::ivec3 cd = cells.cellDims();
    for (int pair = 0; pair < 20000; ++pair) {
      const float x = u(rng) * float(vol->dims.x - 1), y = u(rng) * float(vol->dims.y - 1),
                  z = u(rng) * float(vol->dims.z - 1);
      const kernels::Loc a = kernels::locate(g, x, y, z);
      const kernels::Loc b = kernels::locate(g, x + offset(rng), y + offset(rng), z + offset(rng));
      ASSERT_LE(std::abs(a.ix - b.ix), 1);
      ASSERT_LT(a.ix, cd.x);
      if (!cells.isSpace(a.ix, a.iy, a.iz) || !cells.isSpace(b.ix, b.iy, b.iz)) {
        ++nonSpace;
        continue;
      }
      ++checked;
      const kernels::F4 s = kernels::segmentSample(g, kernels::trilinear(g, a), kernels::trilinear(g, b));
      ASSERT_EQ(s[0], 0.f) << "segment between space cells has opacity; trial " << trial;
      ASSERT_EQ(s[1] + s[2] + s[3], 0.f) << "segment between space cells has colour; trial " << trial;
    }
  }
  EXPECT_GT(checked, 20000u);
  EXPECT_GT(nonSpace, 20000u);
}

// The space ranges classification uses are conservative: any two values of one range, as floats
// anywhere in it, read only zero nodes (the kernels' own lookup), and each range lies in a transparent
// run. Random windows, and the presets moved by random shifts as the viewer's window/level moves them.
TEST(SegmentTable, SpaceRangesReadOnlyZeroNodes) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> u(0, 1);
  size_t checked = 0, ranges = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const double shift = std::uniform_real_distribution<double>(-300, 300)(rng);
    const TransferFunction tf = trial % 3 == 0   ? TransferFunction::colonoscopyPreset().shifted(shift)
                                : trial % 3 == 1 ? TransferFunction::bronchoscopyPreset().shifted(shift)
                                                 : randomWindows(rng);
    TransferLut lut;
    lut.build(tf, trial % 2 ? 0.35 : 0.8);
    CellGrid cells;
    const Volume none;
    const kernels::Grid g = kernels::makeGrid(none, cells, lut, nullptr);
    ASSERT_FALSE(lut.spaceRanges.empty()) << "these functions have transparent runs";
    for (size_t r = 0; r < lut.spaceRanges.size(); ++r) {
      const auto [first, last] = lut.spaceRanges[r];
      ++ranges;
      ASSERT_LE(first, last);
      if (r > 0) {
        ASSERT_GT(first, lut.spaceRanges[r - 1].second) << "ranges are sorted and disjoint";
      }
      ASSERT_TRUE(lut.transparentOver(first, last)) << "[" << first << "," << last << "]";
      // Near the range's ends, where the nodes turn visible, and anywhere in it.
      const float lo = float(first), hi = float(last);
      for (int pair = 0; pair < 3000; ++pair) {
        auto pick = [&] {
          const int where = int(rng() % 4);
          const float span = std::min(hi - lo, 20.f);
          return where == 0   ? std::min(hi, lo + span * u(rng))
                 : where == 1 ? std::max(lo, hi - span * u(rng))
                 : where == 2 ? (rng() % 2 ? lo : hi)
                              : lo + (hi - lo) * u(rng);
        };
        const float a = pick(), b = pick();
        ++checked;
        const kernels::F4 s = kernels::segmentSample(g, a, b);
        ASSERT_EQ(s[0], 0.f) << "pair " << a << "," << b << " in [" << first << "," << last << "], trial "
                             << trial;
        ASSERT_EQ(s[1] + s[2] + s[3], 0.f) << "pair " << a << "," << b;
      }
    }
  }
  EXPECT_GT(ranges, 24u);
  EXPECT_GT(checked, 70000u);
  // The presets' air range now ends at the last value whose nodes are zero, within one node spacing of
  // the first visible value: wider than the uniform margin, which stopped one spacing + 1 HU short of it.
  for (const TransferFunction& tf :
       {TransferFunction::colonoscopyPreset(), TransferFunction::bronchoscopyPreset()}) {
    TransferLut lut;
    lut.build(tf, 0.35);
    ASSERT_FALSE(lut.spaceRanges.empty());
    int firstVisible = -1024;
    while (tf.opacityAt(firstVisible) == 0) ++firstVisible;
    std::cout << "air range ends at " << lut.spaceRanges.front().second << " HU, first visible "
              << firstVisible << " HU, uniform margin " << lut.classifyMarginHu << " HU\n";
    EXPECT_GT(lut.spaceRanges.front().second, firstVisible - 1 - lut.classifyMarginHu);
    EXPECT_LT(lut.spaceRanges.front().second, firstVisible);
  }
}

// Below segmentClearBelowHu the kernels skip the lookup: every pair there must read zero from the table.
TEST(SegmentTable, NothingBelowTheClearValueIsVisible) {
  std::mt19937 rng(23);
  size_t checked = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const TransferFunction tf = trial == 0 ? TransferFunction::colonoscopyPreset() : randomWindows(rng);
    TransferLut lut;
    lut.build(tf, 0.35);
    ASSERT_TRUE(std::isfinite(lut.segmentClearBelowHu)) << "these functions start transparent";
    CellGrid cells;
    const Volume none;
    const kernels::Grid g = kernels::makeGrid(none, cells, lut, nullptr);
    std::uniform_real_distribution<float> below(lut.segmentLoHu - 200.f, lut.segmentClearBelowHu);
    for (int pair = 0; pair < 5000; ++pair) {
      float a = below(rng), b = below(rng);
      if (!(std::max(a, b) < lut.segmentClearBelowHu)) continue;
      ++checked;
      const kernels::F4 s = kernels::segmentSample(g, a, b);
      ASSERT_EQ(s[0], 0.f) << "pair " << a << "," << b << " below " << lut.segmentClearBelowHu;
    }
  }
  EXPECT_GT(checked, 30000u);
}

}  // namespace
}  // namespace corridor::test
