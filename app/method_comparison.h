#pragma once
// Renders one view with basic casting and then with each method under test, timing every render and
// measuring each method's error against the basic image. Shared by bench and report.
#include <string>
#include <vector>

#include "io/median.h"
#include "renderer/image_metrics.h"
#include "renderer/renderer.h"

namespace corridor::app {

struct Method {
  std::string name;
  RenderSettings settings;  // mode Oracle starts from the view's basic frame (Renderer::renderOracle)
};

struct MethodResult {
  double ms = 0;
  ImageError error;
  FrameStats stats;
};

struct ViewComparison {
  MethodResult basic;                 // error fields zero
  std::vector<MethodResult> methods;  // in the order given
};

ViewComparison compareMethods(Renderer& renderer, const Camera& camera, const RenderSettings& basicSettings,
                              const std::vector<Method>& methods);

double percentile(std::vector<double> values, double p);

// "Intel(R) Xeon(R) ..., 2 threads" from /proc/cpuinfo and the thread count used.
std::string machineDescription(int threads);
// "Release" or "Debug": benchmarks report which build produced them.
const char* buildType();

}  // namespace corridor::app
