// Basic casting against closed forms, and the scene where the corridor cannot err.
#include <gtest/gtest.h>

#include "renderer/image_metrics.h"
#include "test_scenes.h"

namespace corridor::test {
namespace {

// A uniform slab of thickness L mm seen straight on: transmittance must follow Beer-Lambert,
// exp(-mu L) with mu = -ln(1 - opacity per mm), for any step.
TEST(Compositing, UniformSlabFollowsBeerLambert) {
  const double opacityPerMm = 0.08;
  const double mu = -std::log(1.0 - opacityPerMm);
  for (int thicknessVoxels : {3, 10, 25}) {
    for (double step : {0.05, 0.25, 1.0}) {
      auto vol = makeVolume({8, 8, thicknessVoxels + 1}, {1, 1, 1}, 0);
      Renderer r;
      r.setVolume(vol);
      r.setTransferFunction(TransferFunction({{-100, opacityPerMm, 1, 1, 1}, {100, opacityPerMm, 1, 1, 1}}));
      RenderSettings s;
      s.mode = RenderMode::Basic;
      s.width = s.height = 4;
      s.shading = false;
      s.stepMm = step;
      s.opacityCutoff = 1.01;  // no early termination: the whole slab counts
      Camera c = parallelLookAt({3.5, 3.5, -5}, {3.5, 3.5, 10}, 2.0);
      Image img;
      FrameStats st;
      r.render(c, s, img, st);
      // Samples sit at k * step over [0, L]; the integrated length is the n - 1 segments between them.
      double L = double(thicknessVoxels);
      double n = std::floor(L / step + 1e-9) + 1;
      double expectedAlpha = 1.0 - std::exp(-mu * (n - 1) * step);
      double got = img.rgba[0] / 255.0;  // white emission over black: value = accumulated alpha
      EXPECT_NEAR(got, expectedAlpha, 1.0 / 255.0 + 1e-3) << "L=" << L << " step=" << step;
      // And the step-independent limit exp(-mu L) within one step's worth of absorption.
      EXPECT_NEAR(got, 1.0 - std::exp(-mu * L), mu * step + 2.0 / 255.0) << "L=" << L << " step=" << step;
    }
  }
}

TEST(Compositing, OpacityCorrectionConvergesAsTheStepShrinks) {
  auto vol = makeVolume({6, 6, 12}, {1, 1, 1}, 0);
  Renderer r;
  r.setVolume(vol);
  r.setTransferFunction(TransferFunction({{-100, 0.3, 1, 1, 1}, {100, 0.3, 1, 1, 1}}));
  Camera c = parallelLookAt({2.5, 2.5, -5}, {2.5, 2.5, 10}, 2.0);
  // White emission over black along 11 mm of constant opacity 0.3 per mm.
  const double mu = -std::log(1.0 - 0.3);
  const double limit = 1.0 - std::exp(-mu * 11.0);
  double previous = -1;
  for (double step : {2.0, 1.0, 0.5, 0.1, 0.01, 0.001}) {
    RenderSettings s;
    s.mode = RenderMode::Basic;
    s.width = s.height = 2;
    s.shading = false;
    s.stepMm = step;
    s.opacityCutoff = 1.01;
    Image img;
    FrameStats st;
    r.render(c, s, img, st);
    double v = img.rgba[0] / 255.0;
    // The error against the step-independent limit shrinks with the step (within a byte's rounding)
    // and stays within one step's worth of absorption.
    double error = std::fabs(v - limit);
    EXPECT_LE(error, mu * step + 2.0 / 255.0) << "step " << step;
    if (previous >= 0) {
      EXPECT_LE(error, previous + 1.0 / 255.0) << "step " << step;
    }
    previous = error;
  }
}

// A flat opaque wall facing a parallel camera: every ray of a footprint really does reach the
// projected cell first, so preview must equal basic exactly, under either start rule.
TEST(Corridor, FlatWallFacingParallelCameraIsExact) {
  auto vol = makeVolume({40, 40, 40}, {1, 1, 1}, -1000);
  for (int z = 25; z < 40; ++z)
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x) vol->hu[vol->index(x, y, z)] = 40;
  Renderer r;
  r.setVolume(vol);
  r.setTransferFunction(TransferFunction::colonoscopyPreset());
  Camera c = parallelLookAt({19.5, 19.5, -10}, {19.5, 19.5, 30}, 30.0);
  Image basic = renderWith(r, c, RenderMode::Basic, 96, 96);
  // The paper's rule and own entry, with single cells; own entry also with 3x3x3 blocks.
  for (auto [rule, block] :
       {std::pair{CorridorStart::OwnEntry, 1}, std::pair{CorridorStart::ReuseDistance, 1},
        std::pair{CorridorStart::OwnEntry, 3}}) {
    RenderSettings s;
    s.mode = RenderMode::Preview;
    s.width = s.height = 96;
    s.corridor.start = rule;
    s.corridor.blockCells = block;
    Image preview;
    FrameStats st;
    r.render(c, s, preview, st);
    EXPECT_EQ(preview.rgba, basic.rgba) << "block " << block;
    EXPECT_GT(st.cellsProjected, 0u);
    EXPECT_LT(st.spaceTraversalShare(), 0.2) << "footprints should cover most pixels";
    EXPECT_EQ(st.footprintTemplates, 1u) << "parallel projection builds one template per view";
  }
}

TEST(Stages, OnlyWhatTheSceneNeedsRuns) {
  auto vol = makeRandomBlobs(4, {30, 30, 30}, {1, 1, 1});
  Renderer r;
  r.setVolume(vol);
  r.setTransferFunction(TransferFunction::colonoscopyPreset());
  Camera persp = perspectiveLookAt({15, -20, 15}, {15, 15, 15});
  FrameStats s;
  renderWith(r, persp, RenderMode::Preview, 48, 48, false, 0, &s);
  EXPECT_FALSE(s.ranGradients) << "shading off: no gradients";
  EXPECT_EQ(s.shadedSamples, 0u);
  EXPECT_EQ(s.footprintTemplates, 0u) << "perspective: outlines per cell, no template";
  EXPECT_TRUE(s.ranCorridor);
  renderWith(r, persp, RenderMode::Preview, 48, 48, true, 0, &s);
  EXPECT_TRUE(s.ranGradients);
  renderWith(r, persp, RenderMode::Exact, 48, 48, true, 0, &s);
  EXPECT_FALSE(s.ranCorridor);
  EXPECT_EQ(s.cellsProjected, 0u);

  EXPECT_FALSE(s.ranGradientBuild) << "the gradient volume is built once per volume";

  // All-opaque volume: no space cells anywhere, so no corridor machinery at all; and rays stop at
  // the opaque first hit, so no colour is looked up for the 60 mm of tissue behind it.
  auto solid = makeVolume({10, 10, 60}, {1, 1, 1}, 100);
  r.setVolume(solid);
  renderWith(r, perspectiveLookAt({5, 5, -10}, {5, 5, 5}, 30), RenderMode::Preview, 32, 32, true, 0, &s);
  EXPECT_FALSE(s.ranCorridor);
  EXPECT_EQ(s.cellsProjected, 0u);
  EXPECT_TRUE(s.ranGradientBuild) << "new volume, shading on";
  EXPECT_LE(s.colourLookups, 3 * s.raysHitVolume)
      << "opacity 1 per mm at a 0.5 mm step stops within 3 samples";
  renderWith(r, perspectiveLookAt({5, 5, -10}, {5, 5, 5}, 30), RenderMode::Preview, 32, 32, false, 0, &s);
  EXPECT_FALSE(s.ranGradientBuild);
  EXPECT_FALSE(s.ranGradients);
}

}  // namespace
}  // namespace corridor::test
