#include "renderer/image_metrics.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace corridor {

ImageError compareImages(const Image& test, const Image& reference) {
  if (test.width != reference.width || test.height != reference.height)
    throw std::invalid_argument("compareImages: image sizes differ");
  ImageError e;
  const size_t n = test.pixelCount();
  if (n == 0) return e;
  double sq = 0, depthSum = 0;
  size_t differing = 0, depthCount = 0, depthMiss = 0;
  for (size_t i = 0; i < n; ++i) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      int d = std::abs(int(test.rgba[i * 4 + c]) - int(reference.rgba[i * 4 + c]));
      sq += double(d) * d;
      worst = std::max(worst, d);
    }
    e.maxAbsError = std::max(e.maxAbsError, worst);
    differing += worst > 2;
    if (i < test.depth.size() && i < reference.depth.size()) {
      bool a = std::isfinite(test.depth[i]), b = std::isfinite(reference.depth[i]);
      if (a && b) {
        depthSum += std::fabs(double(test.depth[i]) - double(reference.depth[i]));
        ++depthCount;
      } else if (a != b) {
        ++depthMiss;
      }
    }
  }
  e.rmse = std::sqrt(sq / double(n * 3));
  e.psnrDb = e.rmse > 0 ? 20.0 * std::log10(255.0 / e.rmse) : std::numeric_limits<double>::infinity();
  e.pixelsDifferingPct = 100.0 * double(differing) / double(n);
  e.depthMeanAbsMm = depthCount ? depthSum / double(depthCount) : 0;
  e.depthMissPct = 100.0 * double(depthMiss) / double(n);
  return e;
}

}  // namespace corridor
