#pragma once
// Fewer rays for nearly the same picture: adaptive image-space refinement of a frame. A coarse pass casts
// the frame at half its width and height; it is upsampled bilinearly to the full size (the texture filter
// a window applies, GL_LINEAR at texel centres); then every tile whose neighbouring coarse pixels differ
// by more than a threshold, in some colour channel or in first-hit depth (or one hits and one misses), is
// cast again at full size, ray for ray as render() casts it. Smooth regions keep the interpolation.
//
// Contract: pixels of refined tiles equal render() at the full size bit for bit (colour and depth);
// other pixels are interpolated from coarse pixels whose neighbours all differ by at most the thresholds,
// so away from features narrower than two coarse pixels their error stays within those thresholds.
// Exact and basic frames are never refined by the viewer (their images are defined ray by ray).
#include "renderer/renderer.h"

namespace corridor {

struct RefineSettings {
  int colourThreshold = 8;        // largest channel difference (0..255) between neighbouring coarse pixels
  double depthThresholdMm = 3.0;  // largest first-hit depth difference between them, world mm
  int tilePx = 16;                // refinement tiles, full-size pixels (the fine pass's tile size)
  // Error check: of the tiles left interpolated, those with (tile index + checkPhase) % checkEvery == 0
  // are cast too, and their interpolated pixels compared with the cast ones (RefinedFrameStats::checked);
  // 0: none. A viewer advances checkPhase every picture so the checks sweep the picture.
  int checkEvery = 0;
  int checkPhase = 0;
};

struct RefinedFrameStats {
  FrameStats coarse, fine;               // the two passes
  int tilesRefined = 0, tilesTotal = 0;  // tilesRefined excludes the checked tiles
  int tilesChecked = 0;
  // The checked tiles' pixels: interpolated against cast, the sum of squared RGB differences (levels).
  uint64_t checkedPixels = 0;
  double checkedSquaredError = 0;
  // Mean squared error per channel of an interpolated pixel (levels^2), -1 when nothing was checked.
  double measuredInterpolationMse() const {
    return checkedPixels ? checkedSquaredError / (3.0 * double(checkedPixels)) : -1;
  }
  double ms = 0;  // both passes, the upsampling and the tile choice
  uint64_t raysCast() const { return coarse.raysCast + fine.raysCast; }
};

// Renders settings (width x height: the full size) refined as described above into out. Returns false
// when control cancelled it. settings.tileSize is ignored (the coarse pass keeps the renderer's default,
// the fine pass uses refine.tilePx).
bool renderRefined(Renderer& renderer, const Camera& camera, const RenderSettings& settings,
                   const RefineSettings& refine, Image& out, RefinedFrameStats& stats,
                   const RenderControl& control = {});

// The tiles (refine.tilePx at the full size, raster order, 1 = refine) that renderRefined casts again for
// this coarse frame (half the full size, rounded up).
std::vector<uint8_t> tilesToRefine(const Image& coarse, int width, int height, const RefineSettings& refine);

// coarse upsampled bilinearly to width x height (texel centres, clamped at the edges; depth: the nearest
// coarse pixel's).
void upsampleBilinear(const Image& coarse, int width, int height, Image& out);

}  // namespace corridor
