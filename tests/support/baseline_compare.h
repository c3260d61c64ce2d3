#pragma once
// One way to compare a rendered image with a checked-in baseline PNG, for every test suite.
//
// Metric: a pixel "differs" when any of its R, G, B channels differs from the baseline by more than
// channelTolerance (alpha is ignored: baselines are stored with alpha 255). The comparison passes when
//   sizes match, share of differing pixels <= maxDifferingShare, and PSNR over RGB >= minPsnrDb
// (PSNR is +inf for identical images). On failure the actual image and a diff image (differing pixels
// red, others a dimmed grey copy of the baseline) are written to failureDir and their paths printed in
// the message. With CORRIDOR_UPDATE_BASELINES=1 in the environment the baseline is (re)written from the
// actual image instead and the comparison passes.
#include <cstdint>
#include <string>

#include "renderer/image.h"

namespace corridor::test {

struct BaselineTolerance {
  int channelTolerance = 2;        // 0..255
  double maxDifferingShare = 0.0;  // fraction of pixels, 0..1
  double minPsnrDb = 40.0;
};

struct BaselineResult {
  bool passed = false;
  bool baselineWritten = false;  // CORRIDOR_UPDATE_BASELINES=1
  double differingShare = 0;
  double psnrDb = 0;
  std::string actualPath, diffPath;  // set on failure
  std::string message;               // one line for the test log
};

// failureDir "": $CORRIDOR_BASELINE_FAILURE_DIR, else "baseline-failures" under the working directory
// (ctest runs tests in the build tree, so failures land next to the build).
BaselineResult compareWithBaseline(const uint8_t* rgba, int width, int height,
                                   const std::string& baselinePath, const BaselineTolerance& tolerance = {},
                                   const std::string& failureDir = "");
inline BaselineResult compareWithBaseline(const Image& image, const std::string& baselinePath,
                                          const BaselineTolerance& tolerance = {},
                                          const std::string& failureDir = "") {
  return compareWithBaseline(image.rgba.data(), image.width, image.height, baselinePath, tolerance,
                             failureDir);
}

}  // namespace corridor::test
