#include "app/method_comparison.h"

#include <algorithm>
#include <fstream>
#include <thread>

namespace corridor::app {

ViewComparison compareMethods(Renderer& renderer, const Camera& camera, const RenderSettings& basicSettings,
                              const std::vector<Method>& methods) {
  ViewComparison out;
  Image basic, image;
  RenderSettings b = basicSettings;
  b.mode = RenderMode::Basic;
  renderer.render(camera, b, basic, out.basic.stats);
  out.basic.ms = out.basic.stats.ms;
  for (const Method& m : methods) {
    MethodResult r;
    if (m.settings.mode == RenderMode::Oracle)
      renderer.renderOracle(camera, m.settings, image, r.stats, &basic);
    else
      renderer.render(camera, m.settings, image, r.stats);
    r.ms = r.stats.ms;
    r.error = compareImages(image, basic);
    out.methods.push_back(r);
  }
  return out;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  double pos = p * double(v.size() - 1);
  size_t i = size_t(pos);
  double f = pos - double(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

std::string machineDescription(int threads) {
  std::ifstream cpu("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  int used = threads > 0 ? threads : int(std::thread::hardware_concurrency());
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads, " +
         std::to_string(used) + " used";
}

}  // namespace corridor::app

namespace corridor::app {

const char* buildType() {
#ifdef NDEBUG
  return "Release";
#else
  return "Debug";
#endif
}

}  // namespace corridor::app
