#pragma once
// Image error between a test render and a reference (RGB only, 8-bit scale).
#include "renderer/image.h"

namespace corridor {

struct ImageError {
  double psnrDb = 0;              // 20 log10(255 / rmse); +infinity for identical images
  double rmse = 0;                // over RGB channels, in 0..255 units
  int maxAbsError = 0;            // largest channel difference, 0..255
  double pixelsDifferingPct = 0;  // share of pixels with some channel off by more than 2/255
  double depthMeanAbsMm = 0;      // first-hit depth error over pixels finite in both
  double depthMissPct = 0;        // pixels finite in exactly one of the two depth buffers
};

// Images must have equal size; throws std::invalid_argument otherwise.
ImageError compareImages(const Image& test, const Image& reference);

}  // namespace corridor
