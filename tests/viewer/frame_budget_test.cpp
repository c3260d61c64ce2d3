// The frame budget on an injected clock: a simulated renderer whose cost grows with the rendered area
// advances the clock by each picture's cost; the budget must settle on the target rate, and never go
// below its minimum scale when even that is too slow.
#include "ui/frame_budget.h"

#include <gtest/gtest.h>

#include <cmath>

namespace corridor::ui {
namespace {

// A renderer that takes fixedMs + areaMs * scale^2 per picture, and a UI that adds uiMs before the
// picture is on screen. Returns the pictures per second over the last `measured` pictures.
struct SimulatedFlight {
  double fixedMs = 2, areaMs = 80, uiMs = 4;
  double clockS = 100.0;
  std::vector<double> scales;

  double fly(FrameBudget& budget, int pictures, int measured) {
    double startS = 0;
    for (int i = 0; i < pictures; ++i) {
      if (i == pictures - measured) startS = clockS;
      double s = budget.scale();
      scales.push_back(s);
      double renderMs = fixedMs + areaMs * s * s;
      clockS += (renderMs + uiMs) / 1000.0;
      budget.notePicture(s, renderMs);
    }
    return measured / (clockS - startS);
  }
};

TEST(FrameBudget, ConvergesToTheTargetRate) {
  SimulatedFlight sim;
  FrameBudget budget([&] { return sim.clockS; });
  budget.settings.targetPicturesPerS = 30;
  double rate = sim.fly(budget, 60, 20);
  // Held at the target (the 10 % headroom puts it a little above), not far above it: the resolution
  // is the best the budget allows.
  EXPECT_GE(rate, 30.0);
  EXPECT_LE(rate, 36.0);
  EXPECT_NEAR(budget.picturesPerS(), rate, 0.5);
  // The solution of 6 + 80 s^2 = 1000 / 33: s = 0.55.
  EXPECT_NEAR(budget.scale(), std::sqrt((1000.0 / 33.0 - 6.0) / 80.0), 0.02);
}

TEST(FrameBudget, FollowsACostChangeAndRaisesTheScaleWhenItGetsCheaper) {
  SimulatedFlight sim;
  FrameBudget budget([&] { return sim.clockS; });
  sim.fly(budget, 40, 10);
  double before = budget.scale();
  sim.areaMs = 40;  // e.g. the view turned from a long lumen to a near wall
  double rate = sim.fly(budget, 40, 10);
  EXPECT_GT(budget.scale(), 1.3 * before);  // 0.55 -> 0.78
  EXPECT_GE(rate, 30.0);
  EXPECT_LE(rate, 36.0);
}

TEST(FrameBudget, NeverBelowTheMinimumScaleNorAboveTheMaximum) {
  SimulatedFlight slow;
  slow.fixedMs = 60;  // slower than the target at any size
  FrameBudget budget([&] { return slow.clockS; });
  budget.settings.minScale = 0.2;
  slow.fly(budget, 30, 10);
  for (double s : slow.scales) EXPECT_GE(s, 0.2);
  EXPECT_NEAR(budget.scale(), 0.2, 1e-6);

  SimulatedFlight fast;
  fast.areaMs = 1;
  FrameBudget cheap([&] { return fast.clockS; });
  cheap.settings.maxScale = 0.8;
  fast.fly(cheap, 30, 10);
  for (double s : fast.scales) EXPECT_LE(s, 0.8);
  EXPECT_NEAR(cheap.scale(), 0.8, 1e-6);
}

TEST(FrameBudget, AStopDoesNotCountAsASlowInterval) {
  SimulatedFlight sim;
  FrameBudget budget([&] { return sim.clockS; });
  sim.fly(budget, 40, 10);
  double flying = budget.scale();
  budget.noteStopped();
  sim.clockS += 5.0;  // the camera stood still for 5 s
  sim.fly(budget, 1, 1);
  EXPECT_NEAR(budget.scale(), flying, 0.02);
}

}  // namespace
}  // namespace corridor::ui
