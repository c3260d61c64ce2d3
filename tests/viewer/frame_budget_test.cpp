// The frame budget on an injected clock: a simulated renderer whose cost grows with the rendered area
// advances the clock by each picture's cost; the budget must settle on the target rate, and never go
// below its minimum scale when even that is too slow.
#include "ui/frame_budget.h"

#include <gtest/gtest.h>

#include <algorithm>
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

// Flight methods with their own cost per unit area and own error; the upscaling error of a picture at
// scale s against the full-size still is kUp * (1 / s - 1), so halving it costs kUp / s more.
struct SimulatedMethods {
  double clockS = 50.0, fixedMs = 2, uiMs = 4, kUp = 40;
  double areaMs[3] = {80, 40, 25};  // full, refined, reprojected
  double mse[3] = {0, 6, 3};
  std::vector<FlightMethod> chosen;
  void fly(FrameBudget& budget, int pictures) {
    for (int i = 0; i < pictures; ++i) {
      const FlightChoice c = budget.choice();
      chosen.push_back(c.method);
      const int m = int(c.method);
      const double renderMs = fixedMs + areaMs[m] * c.scale * c.scale;
      clockS += (renderMs + uiMs) / 1000.0;
      budget.notePicture(FlightMeasure{c.method, c.scale, renderMs, m == 0 ? 0.0 : mse[m], kUp / c.scale});
    }
  }
  int count(FlightMethod m, size_t fromPicture) const {
    return int(std::count(chosen.begin() + std::ptrdiff_t(fromPicture), chosen.end(), m));
  }
};

TEST(FrameBudget, ChoosesTheMethodWithTheLeastErrorForTheTimeItHas) {
  SimulatedMethods sim;
  FrameBudget budget([&] { return sim.clockS; });
  budget.settings.methods = {FlightMethod::Full, FlightMethod::Refined, FlightMethod::Reprojected};
  budget.settings.exploreEvery = 12;
  sim.fly(budget, 60);
  // At 33 pictures/s (30 ms, 24 of them for rendering): full reaches s = 0.55 (upscaling error 33),
  // refined 0.77 (12 + 6), reprojected 0.98 (1 + 3): reprojection wins, the others are only explored.
  const std::vector<FlightMethod> first(sim.chosen.begin(), sim.chosen.begin() + 3);
  EXPECT_EQ(first, budget.settings.methods) << "each method is measured first";
  EXPECT_EQ(budget.choice().method, FlightMethod::Reprojected);
  EXPECT_GE(sim.count(FlightMethod::Reprojected, 20), 34);
  EXPECT_GE(sim.count(FlightMethod::Full, 20), 1) << "explored now and then";
  EXPECT_GE(sim.count(FlightMethod::Refined, 20), 1);
  EXPECT_LT(budget.predictedMse(FlightMethod::Reprojected), budget.predictedMse(FlightMethod::Refined));
  EXPECT_LT(budget.predictedMse(FlightMethod::Refined), budget.predictedMse(FlightMethod::Full));

  // Reprojection's measured error grows (a fast turn: little of the last picture is reusable well):
  // 50 levels^2 is more than full casting's upscaling error, so full or refined takes over.
  sim.mse[2] = 50;
  const size_t from = sim.chosen.size();
  sim.fly(budget, 60);
  EXPECT_NE(budget.choice().method, FlightMethod::Reprojected);
  EXPECT_LE(sim.count(FlightMethod::Reprojected, from + 20), 6);
  EXPECT_EQ(budget.choice().method, FlightMethod::Refined) << "18 beats 33 and 51";

  // Still the rate holds: every method is sized by its own cost.
  const double rate = budget.picturesPerS();
  EXPECT_GE(rate, 30.0);
  EXPECT_LE(rate, 36.0);
}

TEST(FrameBudget, OneMethodIsAlwaysThatMethod) {
  SimulatedMethods sim;
  FrameBudget budget([&] { return sim.clockS; });
  budget.settings.methods = {FlightMethod::Reprojected};
  sim.fly(budget, 30);
  EXPECT_EQ(sim.count(FlightMethod::Reprojected, 0), 30);
  std::vector<FlightMethod> parsed;
  EXPECT_TRUE(parseFlightMethods("full,reprojected", parsed));
  EXPECT_EQ(parsed, (std::vector<FlightMethod>{FlightMethod::Full, FlightMethod::Reprojected}));
  EXPECT_FALSE(parseFlightMethods("full,,refined", parsed));
  EXPECT_FALSE(parseFlightMethods("full,full", parsed));
  EXPECT_FALSE(parseFlightMethods("", parsed));
}

}  // namespace
}  // namespace corridor::ui
