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

}  // namespace
