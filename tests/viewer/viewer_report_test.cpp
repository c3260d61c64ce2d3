// The report's picture timing: each flight picture's interval, render, worker idle, pickup, request age
// and window draw are reported as medians, in the summary and under the JSON keys scripts read.
#include "ui/viewer_report.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace corridor::ui {
namespace {

double numberAfter(const std::string& json, const std::string& key) {
  size_t at = json.find("\"" + key + "\": ");
  EXPECT_NE(at, std::string::npos) << key << " missing in\n" << json;
  return at == std::string::npos ? -1.0 : std::atof(json.c_str() + at + key.size() + 4);
}

TEST(ViewerReport, FlightPictureTimingsAreReportedAsMedians) {
  ViewerReport report;
  report.flyingFrameS = {0.02, 0.02, 0.02};
  report.flyingIntervalMs = {30, 50, 40};
  report.flyingRenderMs = {20, 28, 24, 26};  // even count: the mean of the middle two
  report.flyingWorkerIdleMs = {0, 9, 1};
  report.flyingPickupMs = {3, 4, 100};
  report.flyingRequestWaitMs = {2, 2, 7};
  report.flyingPresentMs = {11, 13, 12};
  report.flyingPresentCpuMs = {5, 9, 6};
  report.flyingWorkerCpuMs = {8, 12, 10};
  report.flyingSamplesPerRay = {14.5, 22.0, 13.0};
  std::string json = report.json();
  EXPECT_DOUBLE_EQ(numberAfter(json, "interval_ms_median"), 40.0);
  EXPECT_DOUBLE_EQ(numberAfter(json, "render_ms_median"), 25.0);
  EXPECT_DOUBLE_EQ(numberAfter(json, "worker_idle_ms_median"), 1.0);
  EXPECT_DOUBLE_EQ(numberAfter(json, "pickup_ms_median"), 4.0);
  EXPECT_DOUBLE_EQ(numberAfter(json, "request_age_ms_median"), 2.0);
  EXPECT_DOUBLE_EQ(numberAfter(json, "present_ms_median"), 12.0);
  EXPECT_DOUBLE_EQ(numberAfter(json, "present_cpu_ms_median"), 6.0);
  EXPECT_DOUBLE_EQ(numberAfter(json, "render_worker_cpu_ms_median"), 10.0);
  EXPECT_DOUBLE_EQ(numberAfter(json, "samples_per_ray_median"), 14.5);
  std::string summary = report.summary();
  EXPECT_NE(summary.find("interval 40.0 ms = render 25.0 ms + worker idle 1.0 ms"), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("worker thread CPU 10.0 ms of 25.0 ms; 14.5 samples per ray"), std::string::npos)
      << summary;
}

}  // namespace
}  // namespace corridor::ui
