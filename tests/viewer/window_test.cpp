// The real GLFW window (GLX under Xvfb): a few seconds of autopilot started with the Space key, then
// the grabbed window frame must show the colon. Skips where xvfb-run is not installed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/png_image.h"

namespace {

TEST(ViewerWindow, AutopilotUnderXvfbShowsTheColon) {
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "xvfb-run is not installed (apt-get install xvfb xauth): the real window is not tested";
  std::ofstream("window_script.txt") << "0.2 key_press SPACE\n";
  std::filesystem::remove("window_grab.png");
  std::string command = std::string("xvfb-run -a -s '-screen 0 640x480x24' ") + CORRIDOR_EXE +
                        " view --dims 125x75x100 --window 320x240 --script window_script.txt --seconds 3"
                        " --grab window_grab.png --report > window_report.txt 2>&1";
  int status = std::system(command.c_str());
  std::ifstream reportFile("window_report.txt");
  std::string report((std::istreambuf_iterator<char>(reportFile)), {});
  ASSERT_EQ(status, 0) << command << "\n" << report;
  std::printf("%s", report.c_str());
  corridor::Rgba8Image grab = corridor::readPng("window_grab.png");
  ASSERT_EQ(grab.width, 320);
  ASSERT_EQ(grab.height, 240);
  // Right of the panel the rendered colon fills the window: mucosa is pink-red (red channel leads),
  // and it is not a flat colour.
  size_t pink = 0, total = 0;
  double sum = 0, sumSq = 0;
  for (int y = 0; y < grab.height; ++y)
    for (int x = 200; x < grab.width; ++x) {
      const uint8_t* p = &grab.rgba[(size_t(y) * size_t(grab.width) + size_t(x)) * 4];
      ++total;
      pink += p[0] > 60 && p[0] > p[1] + 15 && p[0] > p[2] + 15;
      double lum = 0.3 * p[0] + 0.59 * p[1] + 0.11 * p[2];
      sum += lum;
      sumSq += lum * lum;
    }
  double mean = sum / double(total), variance = sumSq / double(total) - mean * mean;
  EXPECT_GT(double(pink) / double(total), 0.3) << "the grab does not show the colon";
  EXPECT_GT(variance, 20.0) << "the grab is flat (blank window?)";
}

// The real window loop sleeps when nothing changes (glfwWaitEventsTimeout): once the still of the
// default view is on screen it draws almost nothing (it wakes every 0.5 s at most, and draws only when
// something changed), not the 120 frames per second it is paced to; and --report --json writes the
// numbers scripts read.
TEST(ViewerWindow, TheLoopSleepsWhenNothingChanges) {
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "xvfb-run is not installed (apt-get install xvfb xauth): the real window is not tested";
  std::filesystem::remove("idle_report.json");
  std::string command =
      std::string("xvfb-run -a -s '-screen 0 640x480x24' ") + CORRIDOR_EXE +
      " view --dims 125x75x100 --window 320x240 --seconds 4 --report --json idle_report.json"
      " > idle_report.txt 2>&1";
  int status = std::system(command.c_str());
  std::ifstream textFile("idle_report.txt");
  std::string text((std::istreambuf_iterator<char>(textFile)), {});
  ASSERT_EQ(status, 0) << command << "\n" << text;
  std::ifstream jsonFile("idle_report.json");
  std::string json((std::istreambuf_iterator<char>(jsonFile)), {});
  std::printf("%s", json.c_str());
  auto numberAfter = [&](const std::string& key) {
    size_t at = json.find(key);
    EXPECT_NE(at, std::string::npos) << key << " missing in\n" << json;
    return at == std::string::npos ? -1.0 : std::atof(json.c_str() + at + key.size());
  };
  for (const char* key :
       {"\"pictures_per_s\": ", "\"preview_scale_median\": ", "\"stop_to_sharp_ms_median\": ",
        "\"stop_to_sharp_ms_max\": ", "\"read_s\": ", "\"first_image_s\": ", "\"autopilot_s\": ",
        "\"render_ms_median\": ", "\"worker_idle_ms_median\": ", "\"present_ms_median\": "})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  double idleFps = numberAfter("\"idle\": {\"ui_fps\": ");
  size_t secondsAt = json.find("\"seconds\": ", json.find("\"idle\""));
  double idleS = secondsAt == std::string::npos ? 0 : std::atof(json.c_str() + secondsAt + 11);
  EXPECT_GT(idleS, 1.5) << "the default view did not settle within 4 s";
  EXPECT_LT(idleFps, 10.0) << "the loop kept drawing an unchanged screen";
  EXPECT_NE(json.find("\"autopilot_s\": null"), std::string::npos) << "nobody started the autopilot";
}

}  // namespace
