#pragma once
// Fewer rays while flying: reprojection of the previous flight picture through its first-hit depths.
// Forward flight is mostly a smooth expansion of the last picture, so most of a new picture's pixels can
// be taken from the last one instead of being cast again.
//
// How a new picture is made from the last one (the history):
//  1. Forward splat: every last pixel with a first hit is carried to its world point (its ray at its
//     first-hit depth) and projected into the new camera; the nearest point per new pixel is kept.
//  2. Backward search, per new pixel: starting from the splat that landed on it (or on a neighbour),
//     find the point (u, v) of the last picture whose bilinear first-hit point projects onto the new
//     pixel's centre (a few fixed-point steps). The pixel is reused, with the last picture's colour
//     interpolated bilinearly at (u, v) and the new depth of that point, when all of these hold:
//       - the search converged to within convergencePx of the pixel centre;
//       - the four last pixels it interpolates all hit, and their depths agree within
//         depthToleranceMm + depthToleranceRel * depth (no interpolation across a silhouette);
//       - no splat within one pixel lies in front of the point by more than that tolerance (not
//         occluded in the new view);
//       - its age (one more than the oldest of the four) is at most maxAge.
//  3. Every other pixel is cast as Renderer::render casts it (RenderControl::pixelMask): disoccluded
//     pixels, pixels that left the last picture, rays that meet nothing, and a rolling refresh share:
//     each picture the 8x8 blocks with (bx + 3 * by + picture) % refreshPeriod == 0 are cast again.
//     Cast pixels are the mode's own rays (a preview ray still starts from the acceleration corridor).
//
// Contract: every pixel is either cast this picture (age 0, equal to render() of that ray) or reused
// with age <= maxAge (it was cast at most maxAge pictures ago and carried through at most maxAge
// reprojections). Reused colours are the view of the same first-hit point from at most maxAge
// pictures before: their error is the view dependence of shading over that motion plus the blur of
// repeated bilinear resampling; measuredReuseMse (below) measures it on every picture from the
// refreshed pixels. Exact and basic pictures are never made this way by the viewer (they are defined ray
// by ray); renderReprojected itself refuses them (it casts them in full).
#include <cstdint>
#include <vector>

#include "renderer/camera.h"
#include "renderer/image.h"
#include "renderer/renderer.h"
#include "renderer/transfer_function.h"

namespace corridor {

struct ReprojectionSettings {
  int maxAge = 4;                 // pictures a reused pixel may be past its cast, >= 1
  int refreshPeriod = 4;          // rolling refresh: a block is cast again every this many pictures; 0: none
  double depthToleranceMm = 1.0;  // neighbouring first-hit depths that agree within this (+ relative) ...
  double depthToleranceRel = 0.03;  // ... share of the depth are one surface
  double convergencePx = 0.3;       // the reused point lands within this many new pixels of the pixel centre
  // Shaded pictures: re-light a reused colour for the new view direction (the renderer's headlight,
  // with the surface normal from the volume's HU gradient at the first-hit point; see reprojection.cpp).
  bool relight = true;
  bool operator==(const ReprojectionSettings&) const = default;
};

// The last picture, kept for the next: what it showed, from where, and each pixel's age.
struct ReprojectionHistory {
  bool valid = false;
  Camera camera;
  RenderSettings settings;  // width and height are the picture's; the rest must match to reuse it
  TransferFunction tf;
  Image image;
  std::vector<uint8_t> age;  // per pixel: pictures since it was cast (0: cast for this picture)
  uint64_t picture = 0;      // pictures made through this history (the rolling refresh's phase)
  void clear() { valid = false; }
};

struct ReprojectionStats {
  FrameStats cast;  // the renderer's frame of the cast pixels (rays, counters, ms)
  int pixels = 0;
  int reused = 0;     // taken from the last picture
  int invalid = 0;    // cast: no valid point in the last picture (disoccluded, outside it, no hit)
  int aged = 0;       // cast: valid but older than maxAge
  int refreshed = 0;  // cast: the rolling refresh share (of them, `checked` had a valid reprojection)
  bool full = false;  // no usable history: the whole picture was cast
  // Error of reuse measured on this picture: the refreshed pixels that could have been reused, their
  // reprojected colour against the cast one (sum of squared differences over RGB, 0..255 levels).
  uint64_t checked = 0;
  double checkedSquaredError = 0;
  double warpMs = 0;  // splat, search and mask
  double ms = 0;      // the whole picture
  double reusedShare() const { return pixels ? double(reused) / double(pixels) : 0; }
  // Mean squared error per channel of a reused pixel (levels^2), -1 when nothing was checked.
  double measuredReuseMse() const { return checked ? checkedSquaredError / (3.0 * double(checked)) : -1; }
};

// The warp alone (steps 1 and 2): fills out (frame's size) with reused pixels, age with their ages
// (255 where cast) and castMask with 1 for every pixel to cast (steps 2 and 3, the refresh included),
// and counts them in stats. threads <= 0: all hardware threads. volume: for relight (none: not relit).
void reprojectHistory(const ReprojectionHistory& history, const CameraFrame& frame,
                      const ReprojectionSettings& reproject, Image& out, std::vector<uint8_t>& age,
                      std::vector<uint8_t>& castMask, ReprojectionStats& stats, int threads = 0,
                      const Volume* volume = nullptr);

// One picture of camera and settings (the full size) made from history as described above into out, and
// history replaced by it. When history is not usable (none, another mode, step, shading or transfer
// function, a jump that leaves fewer than a tenth of the pixels valid) or settings.mode is not Preview,
// the whole picture is cast (stats.full). Returns false when control cancelled it (history is then kept).
bool renderReprojected(Renderer& renderer, const Camera& camera, const RenderSettings& settings,
                       const ReprojectionSettings& reproject, ReprojectionHistory& history, Image& out,
                       ReprojectionStats& stats, const RenderControl& control = {});

// history becomes the picture `image` cast in full (every pixel age 0) of camera and settings, e.g. a
// flight picture made another way, so that the next reprojected picture starts from it.
void keepAsHistory(const Camera& camera, const RenderSettings& settings, const TransferFunction& tf,
                   const Image& image, ReprojectionHistory& history);

}  // namespace corridor
