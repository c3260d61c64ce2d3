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
//
// Image tests check with EXPECT_MATCHES_BASELINE(picture, baselinePath[, tolerance]): `picture` is
// anything with width, height and rgba (the renderer's Image, io's Rgba8Image).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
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

// Window screenshots (the viewer and reading layouts drawn through OSMesa): the renderer and Mesa's
// llvmpipe are deterministic, so any real change shows far above it; it only absorbs last-bit rounding
// between Mesa builds.
inline BaselineTolerance screenshotTolerance() {
  BaselineTolerance t;
  t.channelTolerance = 2;
  t.maxDifferingShare = 0.002;
  t.minPsnrDb = 40.0;
  return t;
}

// The comparison as a gtest assertion result; its one-line message is printed to the test log either
// way (differing share and PSNR on success; the actual and diff PNGs on failure).
template <class Picture>
::testing::AssertionResult matchesBaseline(const Picture& picture, const std::string& baselinePath,
                                           const BaselineTolerance& tolerance = {}) {
  const BaselineResult r =
      compareWithBaseline(picture.rgba.data(), picture.width, picture.height, baselinePath, tolerance);
  std::printf("%s\n", r.message.c_str());
  if (r.passed) return ::testing::AssertionSuccess() << r.message;
  return ::testing::AssertionFailure() << r.message;
}

}  // namespace corridor::test

// EXPECT_MATCHES_BASELINE(picture, baselinePath[, tolerance]): the one baseline check of every image test.
#define EXPECT_MATCHES_BASELINE(picture, ...) \
  EXPECT_TRUE(::corridor::test::matchesBaseline(picture, __VA_ARGS__))
