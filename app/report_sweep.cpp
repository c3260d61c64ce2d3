#include "app/report_sweep.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "app/method_comparison.h"

namespace corridor::app {
namespace {

struct Variant {
  std::string name, label;
  CorridorSettings corridor;
};

std::vector<Variant> corridorVariants() {
  std::vector<Variant> v;
  v.push_back({"paper", "paper: reuse the first ray's distance", {CorridorStart::ReuseDistance, 0.0, 0}});
  v.push_back({"paper_guard_1", "paper, 1 voxel earlier", {CorridorStart::ReuseDistance, 1.0, 0}});
  v.push_back({"own_entry", "own entry into the projected cell", {CorridorStart::OwnEntry, 0.0, 0}});
  v.push_back({"guard_1", "own entry, 1 voxel earlier (default)", {CorridorStart::OwnEntry, 1.0, 0}});
  v.push_back({"guard_3", "own entry, 3 voxels earlier", {CorridorStart::OwnEntry, 3.0, 0}});
  v.push_back({"edge_recheck", "own entry, outline edge re-cast (1 px)", {CorridorStart::OwnEntry, 0.0, 1}});
  v.push_back(
      {"block_3", "own entry into the 3x3x3 block, 1 voxel earlier", {CorridorStart::OwnEntry, 1.0, 0, 3}});
  return v;
}

// The follower's settled views at the centres of `count` equal arcs of the path, which stop
// kViewEndMarginMm before its end.
std::vector<Camera> viewsAlongPath(const CenterlinePath& path, int count) {
  const double span = std::max(0.0, path.length() - kViewEndMarginMm);
  std::vector<double> arcs;
  for (int v = 0; v < count; ++v) arcs.push_back((double(v) + 0.5) * span / double(count));
  return settledCameras(path, arcs, ViewOptions{});
}

// Methods measured against basic at one image size: exact, oracle, then every corridor variant.
std::vector<Method> methodsAt(const RenderSettings& base, const std::vector<Variant>& variants) {
  std::vector<Method> methods;
  for (RenderMode m : {RenderMode::Exact, RenderMode::Oracle}) {
    Method mm{toString(m), base};
    mm.settings.mode = m;
    methods.push_back(mm);
  }
  for (const Variant& v : variants) {
    Method mm{v.name, base};
    mm.settings.mode = RenderMode::Preview;
    mm.settings.corridor = v.corridor;
    methods.push_back(mm);
  }
  return methods;
}

ReportPoint summarise(double target, int size, const std::string& method,
                      const std::vector<MethodResult>& runs) {
  std::vector<double> ms, psnr, diff, depth, space, ef;
  for (const MethodResult& r : runs) {
    ms.push_back(r.ms);
    psnr.push_back(std::isfinite(r.error.psnrDb) ? r.error.psnrDb : 99.0);
    diff.push_back(r.error.pixelsDifferingPct);
    depth.push_back(r.error.depthMeanAbsMm);
    space.push_back(100.0 * r.stats.spaceTraversalShare());
    ef.push_back(r.stats.enlargementFactor);
  }
  return {target,       median(ef),   size,          method,       median(ms),
          median(psnr), median(diff), median(depth), median(space)};
}

// Median enlargement factor of the views at the default 256 px, exact mode.
double enlargementAt256(Renderer& renderer, const std::vector<Camera>& views, int threads) {
  std::vector<double> ef;
  for (const Camera& c : views) {
    RenderSettings s;
    s.mode = RenderMode::Exact;
    s.threads = threads;
    Image img;
    FrameStats st;
    renderer.render(c, s, img, st);
    ef.push_back(st.enlargementFactor);
  }
  return median(ef);
}

ProjectionSweep sweepProjection(Renderer& renderer, const std::string& projection,
                                const std::vector<Camera>& views, const std::vector<Variant>& variants,
                                double voxelMm, const ReportSweepOptions& o) {
  ProjectionSweep sweep{projection, {}};
  // Image size per target: perspective from the median enlargement at 256 px; parallel exactly.
  const double efAt256 = projection == "perspective" ? enlargementAt256(renderer, views, o.threads) : 1.0;
  for (double target : o.enlargements) {
    int size = projection == "perspective" ? int(std::lround(256.0 * target / efAt256))
                                           : int(std::lround(target * o.parallelWidthMm / voxelMm));
    size = std::clamp(size, 8, 2048);
    RenderSettings base;
    base.width = base.height = size;
    base.threads = o.threads;
    const std::vector<Method> methods = methodsAt(base, variants);
    std::vector<std::vector<MethodResult>> perMethod(methods.size() + 1);  // [0] is basic
    for (const Camera& view : views) {
      Camera c = view;
      if (projection == "parallel") {
        c.projection = Projection::Parallel;
        c.viewWidthMm = o.parallelWidthMm;
      }
      ViewComparison cmp = compareMethods(renderer, c, base, methods);
      perMethod[0].push_back(cmp.basic);
      for (size_t m = 0; m < methods.size(); ++m) perMethod[m + 1].push_back(cmp.methods[m]);
    }
    sweep.points.push_back(summarise(target, size, "basic", perMethod[0]));
    for (size_t m = 0; m < methods.size(); ++m)
      sweep.points.push_back(summarise(target, size, methods[m].name, perMethod[m + 1]));
    std::cout << projection << " enlargement " << target << " (" << size << "x" << size << ") measured\n";
  }
  return sweep;
}

// Exact method: discretisation error against run time as the step shrinks, against exact at step/16.
void sweepStep(Renderer& renderer, const std::vector<Camera>& views, int threads, ReportResults& results) {
  const double baseStep = renderer.effectiveStepMm(RenderSettings{});
  const std::vector<double> factors{8, 4, 2, 1, 0.5};
  RenderSettings ref;
  ref.mode = RenderMode::Exact;
  ref.width = ref.height = 192;
  ref.threads = threads;
  ref.stepMm = baseStep / 16.0;
  std::vector<Image> refs;
  for (const Camera& c : views) {
    Image img;
    FrameStats st;
    renderer.render(c, ref, img, st);
    refs.push_back(img);
  }
  results.referenceStepMm = ref.stepMm;
  double previousRmse = -1;
  for (double f : factors) {
    RenderSettings s = ref;
    s.stepMm = baseStep * f;
    std::vector<double> ms, rmse;
    for (size_t v = 0; v < views.size(); ++v) {
      Image img;
      FrameStats st;
      renderer.render(views[v], s, img, st);
      ms.push_back(st.ms);
      rmse.push_back(compareImages(img, refs[v]).rmse);
    }
    double e = median(rmse);
    double order = previousRmse > 0 && e > 0 ? std::log2(previousRmse / e) : 0.0;
    results.stepConvergence.push_back(
        {s.stepMm, median(ms), e, 20 * std::log10(255.0 / std::max(e, 1e-9)), order});
    previousRmse = e;
  }
}

}  // namespace

ReportResults runReportSweep(Renderer& renderer, const Scene& scene, const ReportSweepOptions& o) {
  const Volume& vol = *scene.volume;
  ReportResults results;
  results.scene = scene.name;
  results.machine = machineDescription(o.threads);
  results.build = buildType();
  results.views = o.views;
  results.voxelMm = std::cbrt(vol.spacing.x * vol.spacing.y * vol.spacing.z);
  const std::vector<Variant> variants = corridorVariants();
  results.methods = {"basic", "exact", "oracle"};
  for (const Variant& v : variants) results.methods.push_back(v.name);

  const std::vector<Camera> views = viewsAlongPath(flightPathOf(scene), o.views);
  if (!o.stepOnly)
    for (const std::string projection : {"perspective", "parallel"})
      results.projections.push_back(
          sweepProjection(renderer, projection, views, variants, results.voxelMm, o));
  sweepStep(renderer, views, o.threads, results);
  return results;
}

}  // namespace corridor::app
