// The report's picture timing: each flight picture's interval, render, worker idle, pickup, request age
// and window draw are reported as medians, in the summary and under the JSON keys scripts read.
#include "ui/viewer_report.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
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

// What a still cost, from its request to it complete on screen: medians under the still's JSON keys
// and in the summary, and each stop's view as bench options, so `corridor bench` can cast the same
// views alone.
TEST(ViewerReport, StillCostsAreReportedAsMediansWithTheViews) {
  ViewerReport report;
  report.stopToSharpS = {0.3, 0.25, 0.28};
  report.stillRenderMs = {240, 260, 250};
  report.stillWorkerCpuMs = {120, 130, 125};
  report.stillStartWaitMs = {1, 3, 2};
  report.stillPickupMs = {0.5, 0.7, 0.6};
  report.stillRenderThreadsCpuMs = {470, 490, 480};
  report.stillRenderWaitMs = {10, 30, 20};
  report.stillLlvmpipeCpuMs = {30, 50, 40};
  report.stillUiCpuMs = {4, 6, 5};
  report.stillPresents = {2, 3, 2};
  report.stillPresentCpuMs = {1.0, 1.4, 1.2};
  report.stillViews.push_back(ViewerReport::StillView{{1, 2, 3}, {0, 1, 0}, {0, 0, 1}, 90});
  const std::string json = report.json();
  const std::string still = json.substr(json.find("\"still\""));
  EXPECT_DOUBLE_EQ(numberAfter(still, "render_ms_median"), 250.0);
  EXPECT_DOUBLE_EQ(numberAfter(still, "worker_cpu_ms_median"), 125.0);
  EXPECT_DOUBLE_EQ(numberAfter(still, "start_wait_ms_median"), 2.0);
  EXPECT_DOUBLE_EQ(numberAfter(still, "pickup_ms_median"), 0.6);
  EXPECT_DOUBLE_EQ(numberAfter(still, "render_threads_cpu_ms_median"), 480.0);
  EXPECT_DOUBLE_EQ(numberAfter(still, "render_threads_wait_ms_median"), 20.0);
  EXPECT_DOUBLE_EQ(numberAfter(still, "llvmpipe_cpu_ms_median"), 40.0);
  EXPECT_DOUBLE_EQ(numberAfter(still, "ui_cpu_ms_median"), 5.0);
  EXPECT_DOUBLE_EQ(numberAfter(still, "presents_median"), 2.0);
  EXPECT_DOUBLE_EQ(numberAfter(still, "present_cpu_ms_median"), 1.2);
  EXPECT_NE(
      still.find("\"views\": [{\"position\": [1.0000, 2.0000, 3.0000], \"forward\": [0.000000, 1.000000, "
                 "0.000000]"),
      std::string::npos)
      << still;
  const std::string summary = report.summary();
  EXPECT_NE(summary.find("--camera 1.0,2.0,3.0 --look 1.0,3.0,3.0 --up 0.0,0.0,1.0 --fov 90.0"),
            std::string::npos)
      << summary;
  // No stills: the keys say null, not 0.
  const std::string empty = ViewerReport{}.json();
  EXPECT_NE(empty.find("\"render_ms_median\": null", empty.find("\"still\"")), std::string::npos) << empty;
}

// The JSON is a document a parser reads back: the loader's lines whatever they hold (quotes, a
// backslash, a tab, a newline), the numbers, null where there is nothing to measure.
TEST(ViewerReport, JsonReadsBackWithTheLoaderLinesAsWritten) {
  ViewerReport report;
  report.loaderLines = {"read \"scan\" from C:\\data\tin 1.5 s\nnext"};
  report.renderMs["exact 64x48"] = {10, 30, 20};
  report.readDoneAtS = 0.25;
  const nlohmann::json j = nlohmann::json::parse(report.json());
  EXPECT_EQ(j.at("open").at("loader").at(0).get<std::string>(), report.loaderLines[0]);
  EXPECT_DOUBLE_EQ(j.at("render_ms").at("exact 64x48").at("median").get<double>(), 20.0);
  EXPECT_EQ(j.at("render_ms").at("exact 64x48").at("frames").get<int>(), 3);
  EXPECT_DOUBLE_EQ(j.at("open").at("read_s").get<double>(), 0.25);
  EXPECT_TRUE(j.at("open").at("first_image_s").is_null());
  EXPECT_TRUE(j.at("still").at("stop_to_sharp_ms_median").is_null());
}

}  // namespace
}  // namespace corridor::ui
