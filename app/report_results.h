#pragma once
// The numbers `corridor report` measures, as plain data: filled by the sweep (report_sweep.h), read by
// the writers (report_writers.h). Times are median ms per frame over the views, errors are medians
// over the views against basic casting (every step sampled), lengths are world mm.
#include <string>
#include <vector>

namespace corridor::app {

// One method at one enlargement point of one projection.
struct ReportPoint {
  double enlargementTarget = 0;  // the factor asked for (--enlargements)
  double enlargement = 0;        // the median factor measured over the views
  int size = 0;                  // image side, px (square images)
  std::string method;            // "basic", "exact", "oracle" or a corridor variant's name
  double medianMs = 0;
  double psnrDb = 0;                  // 99 where the image equals basic (infinite PSNR)
  double pixelsDifferingPct = 0;      // pixels differing from basic by more than 2/255, %
  double depthErrorMm = 0;            // mean absolute first-hit depth error, mm
  double raysTraversingSpacePct = 0;  // rays that searched empty space (FrameStats), %
};

// The enlargement sweep in one projection; points in measurement order (per target: basic, then methods).
struct ProjectionSweep {
  std::string projection;  // "perspective" or "parallel"
  std::vector<ReportPoint> points;
};

// Exact mode at one step against a reference at a much smaller step.
struct StepPoint {
  double stepMm = 0;
  double medianMs = 0;
  double rmse = 0;           // 8-bit RMSE against the reference image
  double psnrDb = 0;         // 20 log10(255 / rmse)
  double observedOrder = 0;  // log2(rmse at the previous, doubled step / rmse here); 0 for the first step
};

struct ReportResults {
  std::string scene, machine, build;
  int views = 0;                     // views along the path per measurement point
  double voxelMm = 0;                // cube root of the voxel volume
  std::vector<std::string> methods;  // every method measured, in plot order: basic, exact, oracle, variants
  std::vector<ProjectionSweep> projections;
  double referenceStepMm = 0;
  std::vector<StepPoint> stepConvergence;  // in the order measured (step halving)
  std::vector<std::string> notes;          // problems met while writing (e.g. gnuplot missing)
};

}  // namespace corridor::app
