// The recorder turns the frame loop's moments into the report: a stop is measured from the change that
// ended the motion to the complete still on screen, a stop left before its still was complete is
// counted as unsharp, and flight pictures and presents land under the flying numbers.
#include "ui/viewer_report_recorder.h"

#include <gtest/gtest.h>

namespace corridor::ui {
namespace {

FinishedFrame stillFrame(double ms) {
  FinishedFrame f;
  f.stats.ms = ms;
  f.request.settings.mode = RenderMode::Exact;
  f.request.settings.width = 64;
  f.request.settings.height = 48;
  return f;
}

TEST(ViewerReportRecorder, AStopIsMeasuredFromTheLastChangeToTheCompleteStill) {
  ViewerReportRecorder r;
  r.noteLookChanged(1.0, false, true, false);  // the first image: no stop to measure yet
  r.noteLookChanged(2.0, false, false, false);
  r.noteStillRequested(2.02);
  const FinishedFrame still = stillFrame(80);
  r.noteStillProgress(2.05, 0.03, 2.0, false, true, false, still);  // first tiles
  r.noteStillProgress(2.10, 0.05, 2.0, true, false, true, still);   // complete
  r.noteStillProgress(2.20, 0.10, 2.0, true, false, true, still);   // after it: not measured again
  const ViewerReport& report = r.report();
  ASSERT_EQ(report.stopToSharpS.size(), 1u);
  EXPECT_NEAR(report.stopToSharpS[0], 0.10, 1e-12);
  ASSERT_EQ(report.stillRequestToSharpS.size(), 1u);
  EXPECT_NEAR(report.stillRequestToSharpS[0], 0.08, 1e-12);
  ASSERT_EQ(report.stopToFirstTilesS.size(), 1u);
  EXPECT_NEAR(report.stopToFirstTilesS[0], 0.05, 1e-12);
  EXPECT_EQ(report.stillPictures, 2);
  EXPECT_NEAR(report.stillUpdateS, 0.08, 1e-12);
  ASSERT_EQ(report.stillRenderMs.size(), 1u);
  EXPECT_EQ(report.stillRenderMs[0], 80.0);
  EXPECT_EQ(report.stopsLeftUnsharp, 0);
}

TEST(ViewerReportRecorder, MovingOnBeforeTheStillIsCompleteCountsAnUnsharpStop) {
  ViewerReportRecorder r;
  r.noteLookChanged(1.0, false, true, false);
  r.noteLookChanged(2.0, false, false, true);  // the autopilot moved it
  r.noteStillRequested(2.02);
  r.noteLookChanged(2.5, true, false, false);  // moving again in the still phase
  EXPECT_EQ(r.report().stopsLeftUnsharp, 1);
  EXPECT_TRUE(r.report().stopToSharpS.empty());
  ASSERT_TRUE(r.report().autopilotAtS);
  EXPECT_EQ(*r.report().autopilotAtS, 2.0);
  r.noteSceneReady(3.0, "a scan");  // a new scene: the stop in progress is not measured
  r.noteStillProgress(3.1, 0.1, 2.5, true, false, true, stillFrame(10));
  EXPECT_TRUE(r.report().stopToSharpS.empty());
  EXPECT_EQ(r.report().loaderLines, std::vector<std::string>{"a scan"});
}

TEST(ViewerReportRecorder, FlightPicturesAndPresentsAreFlyingNumbers) {
  ViewerReportRecorder r;
  FinishedFrame flight;
  flight.request.moving = true;
  flight.request.scale = 0.5;
  flight.request.settings.width = 32;
  flight.request.settings.height = 24;
  flight.stats.ms = 12;
  r.notePictureShown(1.0, flight, true);
  r.notePictureShown(1.04, flight, true);
  r.notePictureShown(1.2, flight, false);  // shown after the camera stopped: not a flying picture
  r.notePresented(true, false, 3.0, 2.0);
  r.notePresented(false, true, 4.0, 1.0);  // still phase, no stop awaited: nothing
  r.noteUiFrame(0.02, true, false, false);
  r.noteUiFrame(0.0, true, false, false);  // no time passed: not a frame
  const ViewerReport& report = r.report();
  EXPECT_EQ(report.flyingPictures, 2);
  ASSERT_EQ(report.flyingIntervalMs.size(), 1u);
  EXPECT_NEAR(report.flyingIntervalMs[0], 40.0, 1e-9);
  EXPECT_EQ(report.renderMs.at("preview 32x24").size(), 3u);
  ASSERT_TRUE(report.firstImageAtS);
  EXPECT_EQ(*report.firstImageAtS, 1.0);
  EXPECT_EQ(report.flyingPresents, 1);
  EXPECT_EQ(report.flyingPresentMs, std::vector<double>{3.0});
  EXPECT_TRUE(report.stillPresentCpuMs.empty());
  EXPECT_EQ(report.flyingFrameS, std::vector<double>{0.02});
}

}  // namespace
}  // namespace corridor::ui
