#include "renderer/refined_frame.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>

namespace corridor {

void upsampleBilinear(const Image& coarse, int width, int height, Image& out) {
  if (out.width != width || out.height != height || out.rgba.size() != size_t(width) * size_t(height) * 4)
    out.resize(width, height);
  const int cw = coarse.width, ch = coarse.height;
  if (cw <= 0 || ch <= 0) return;
  const double kx = double(cw) / width, ky = double(ch) / height;
  for (int y = 0; y < height; ++y) {
    const double sv = (y + 0.5) * ky - 0.5;
    const int y0 = int(std::floor(sv));
    const float b = float(sv - y0);
    const int ya = std::clamp(y0, 0, ch - 1), yb = std::clamp(y0 + 1, 0, ch - 1);
    const int yn = std::clamp(int((y + 0.5) * ky), 0, ch - 1);
    for (int x = 0; x < width; ++x) {
      const double su = (x + 0.5) * kx - 0.5;
      const int x0 = int(std::floor(su));
      const float a = float(su - x0);
      const int xa = std::clamp(x0, 0, cw - 1), xb = std::clamp(x0 + 1, 0, cw - 1);
      const uint8_t* p00 = &coarse.rgba[(size_t(ya) * size_t(cw) + size_t(xa)) * 4];
      const uint8_t* p10 = &coarse.rgba[(size_t(ya) * size_t(cw) + size_t(xb)) * 4];
      const uint8_t* p01 = &coarse.rgba[(size_t(yb) * size_t(cw) + size_t(xa)) * 4];
      const uint8_t* p11 = &coarse.rgba[(size_t(yb) * size_t(cw) + size_t(xb)) * 4];
      uint8_t* o = &out.rgba[(size_t(y) * size_t(width) + size_t(x)) * 4];
      for (int c = 0; c < 3; ++c) {
        const float top = (1 - a) * p00[c] + a * p10[c], bottom = (1 - a) * p01[c] + a * p11[c];
        o[c] = uint8_t(std::clamp(int(std::lround((1 - b) * top + b * bottom)), 0, 255));
      }
      o[3] = 255;
      const int xn = std::clamp(int((x + 0.5) * kx), 0, cw - 1);
      out.depth[size_t(y) * size_t(width) + size_t(x)] = coarse.depth[size_t(yn) * size_t(cw) + size_t(xn)];
    }
  }
}

namespace {

bool differ(const Image& im, size_t i, size_t j, const RefineSettings& r) {
  const float di = im.depth[i], dj = im.depth[j];
  if (std::isfinite(di) != std::isfinite(dj)) return true;
  if (std::isfinite(di) && std::fabs(double(di) - double(dj)) > r.depthThresholdMm) return true;
  for (int c = 0; c < 3; ++c)
    if (std::abs(int(im.rgba[i * 4 + size_t(c)]) - int(im.rgba[j * 4 + size_t(c)])) > r.colourThreshold)
      return true;
  return false;
}

int coarseSize(int full) {
  return std::max(1, (full + 1) / 2);
}

}  // namespace

std::vector<uint8_t> tilesToRefine(const Image& coarse, int width, int height, const RefineSettings& refine) {
  const int t = std::max(2, refine.tilePx);
  const int tilesX = (width + t - 1) / t, tilesY = (height + t - 1) / t;
  std::vector<uint8_t> mask(size_t(tilesX) * size_t(tilesY), 0);
  const int cw = coarse.width, ch = coarse.height;
  if (cw <= 0 || ch <= 0) return mask;
  // A coarse pixel's "edge" flag: it differs from its right or lower neighbour.
  std::vector<uint8_t> edge(size_t(cw) * size_t(ch), 0);
  for (int y = 0; y < ch; ++y)
    for (int x = 0; x < cw; ++x) {
      const size_t i = size_t(y) * size_t(cw) + size_t(x);
      if (x + 1 < cw && differ(coarse, i, i + 1, refine)) edge[i] = edge[i + 1] = 1;
      if (y + 1 < ch && differ(coarse, i, i + size_t(cw), refine)) edge[i] = edge[i + size_t(cw)] = 1;
    }
  const double kx = double(cw) / width, ky = double(ch) / height;
  for (int ty = 0; ty < tilesY; ++ty)
    for (int tx = 0; tx < tilesX; ++tx) {
      // The coarse pixels the tile's interpolation reads (one more on each side).
      const int x0 = std::max(0, int(std::floor(tx * t * kx)) - 1);
      const int x1 = std::min(cw - 1, int(std::ceil(std::min(width, (tx + 1) * t) * kx)));
      const int y0 = std::max(0, int(std::floor(ty * t * ky)) - 1);
      const int y1 = std::min(ch - 1, int(std::ceil(std::min(height, (ty + 1) * t) * ky)));
      bool any = false;
      for (int y = y0; y <= y1 && !any; ++y)
        for (int x = x0; x <= x1 && !any; ++x) any = edge[size_t(y) * size_t(cw) + size_t(x)] != 0;
      mask[size_t(ty) * size_t(tilesX) + size_t(tx)] = any;
    }
  return mask;
}

bool renderRefined(Renderer& renderer, const Camera& camera, const RenderSettings& settings,
                   const RefineSettings& refine, Image& out, RefinedFrameStats& stats,
                   const RenderControl& control) {
  const auto t0 = std::chrono::steady_clock::now();
  stats = RefinedFrameStats{};
  RenderSettings coarseSettings = settings;
  coarseSettings.width = coarseSize(settings.width);
  coarseSettings.height = coarseSize(settings.height);
  coarseSettings.tileSize = RenderSettings{}.tileSize;
  Image coarse;
  RenderControl coarseControl;
  coarseControl.cancel = control.cancel;
  if (!renderer.render(camera, coarseSettings, coarse, stats.coarse, nullptr, coarseControl)) return false;
  upsampleBilinear(coarse, settings.width, settings.height, out);
  std::vector<uint8_t> mask = tilesToRefine(coarse, settings.width, settings.height, refine);
  stats.tilesTotal = int(mask.size());
  stats.tilesRefined = int(std::count(mask.begin(), mask.end(), uint8_t(1)));
  const int t = std::max(2, refine.tilePx);
  const int tilesX = (settings.width + t - 1) / t;
  std::vector<std::pair<size_t, std::array<uint8_t, 3>>> checks;  // checked pixels' interpolated colour
  if (refine.checkEvery > 0)
    for (size_t i = 0; i < mask.size(); ++i) {
      if (mask[i] || (int(i) + refine.checkPhase) % refine.checkEvery != 0) continue;
      mask[i] = 2;
      ++stats.tilesChecked;
      const int tx = int(i) % tilesX, ty = int(i) / tilesX;
      for (int y = ty * t; y < std::min(settings.height, (ty + 1) * t); ++y)
        for (int x = tx * t; x < std::min(settings.width, (tx + 1) * t); ++x) {
          const size_t j = size_t(y) * size_t(settings.width) + size_t(x);
          checks.push_back({j, {out.rgba[j * 4], out.rgba[j * 4 + 1], out.rgba[j * 4 + 2]}});
        }
    }
  RenderSettings fineSettings = settings;
  fineSettings.tileSize = std::max(2, refine.tilePx);
  RenderControl fineControl = control;
  fineControl.tileMask = &mask;
  const bool complete = stats.tilesRefined + stats.tilesChecked == 0 ||
                        renderer.render(camera, fineSettings, out, stats.fine, nullptr, fineControl);
  for (const auto& [j, rgb] : checks)
    for (int c = 0; c < 3; ++c) {
      const double e = double(out.rgba[j * 4 + size_t(c)]) - double(rgb[size_t(c)]);
      stats.checkedSquaredError += e * e;
    }
  stats.checkedPixels = checks.size();
  stats.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return complete;
}

}  // namespace corridor
