#pragma once
// Test helper: two renders of the same view are the same frame — colour bytes, first-hit depth (inf
// equal to inf) and every per-frame counter.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "renderer/frame_stats.h"
#include "renderer/image.h"

namespace corridor::test {

inline void expectSameFrame(const Image& a, const FrameStats& sa, const Image& b, const FrameStats& sb,
                            const std::string& what) {
  EXPECT_EQ(a.rgba, b.rgba) << what;
  ASSERT_EQ(a.depth.size(), b.depth.size()) << what;
  for (size_t i = 0; i < a.depth.size(); ++i)
    if (!(a.depth[i] == b.depth[i] || (std::isinf(a.depth[i]) && std::isinf(b.depth[i])))) {
      ADD_FAILURE() << what << ": depth differs at pixel " << i;
      break;
    }
  EXPECT_EQ(sa.samples, sb.samples) << what;
  EXPECT_EQ(sa.shadedSamples, sb.shadedSamples) << what;
  EXPECT_EQ(sa.colourLookups, sb.colourLookups) << what;
  EXPECT_EQ(sa.cellChecks, sb.cellChecks) << what;
  EXPECT_EQ(sa.brickLeaps, sb.brickLeaps) << what;
  EXPECT_EQ(sa.cellsProjected, sb.cellsProjected) << what;
  EXPECT_EQ(sa.raysTraversedSpace, sb.raysTraversedSpace) << what;
}

}  // namespace corridor::test
