#pragma once
// The measurements behind `corridor report`: the enlargement sweep (through image size at fixed views)
// for every method in both projections, and the exact method's step convergence. Prints one progress
// line per measured point; writes no files.
#include <vector>

#include "app/report_results.h"
#include "app/scene.h"
#include "renderer/renderer.h"

namespace corridor::app {

struct ReportSweepOptions {
  int views = 6;    // views spread along the path
  int threads = 0;  // worker threads, 0 = all
  double parallelWidthMm = 30.0;
  std::vector<double> enlargements{1, 2, 4, 7, 10, 14};
  bool stepOnly = false;  // only the step convergence (no enlargement sweep)
};

// `renderer` must hold the scene's volume and transfer function, prepared; the scene's path needs at
// least 8 waypoints.
ReportResults runReportSweep(Renderer& renderer, const Scene& scene, const ReportSweepOptions& options);

}  // namespace corridor::app
