// corridor bench: flies along a path rendering every frame with each method; medians and ratios
// against basic casting measured in the same run.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <glm/geometric.hpp>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "app/cli_validators.h"
#include "app/commands.h"
#include "app/frame_report.h"
#include "app/method_comparison.h"
#include "app/scene.h"
#include "io/durable_file.h"
#include "io/vtk_reference_caster.h"
#include "renderer/image_metrics.h"
#include "renderer/packet_target.h"
#include "renderer/renderer.h"

namespace corridor::app {
namespace {

// bench --only: one method along the cameras, with what each frame cost per ray and per sample.
void benchOneMethod(Renderer& renderer, const std::vector<Camera>& cameras, const RenderSettings& base,
                    const std::string& name, bool reuse) {
  RenderSettings s = base;
  s.mode = name == "basic"     ? RenderMode::Basic
           : name == "exact"   ? RenderMode::Exact
           : name == "preview" ? RenderMode::Preview
                               : RenderMode::Oracle;
  s.corridor.reuseHints = s.mode == RenderMode::Preview && reuse;
  Image image;
  std::vector<double> ms, cpuMs, samplesPerRay, checksPerRay, nsPerSample;
  // Process CPU time per frame: on a shared machine it varies less than the wall time.
  auto cpuNowMs = [] {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
  };
  FrameStats total;
  for (size_t f = 0; f <= cameras.size(); ++f) {
    const Camera& camera = cameras[f == 0 ? 0 : f - 1];  // frame 0 warms up, not measured
    FrameStats st;
    const double cpu0 = cpuNowMs();
    if (s.mode == RenderMode::Oracle)
      renderer.renderOracle(camera, s, image, st, nullptr);
    else
      renderer.render(camera, s, image, st);
    if (f == 0) continue;
    cpuMs.push_back(cpuNowMs() - cpu0);
    ms.push_back(st.ms);
    samplesPerRay.push_back(st.samplesPerRay());
    checksPerRay.push_back(st.raysCast ? double(st.cellChecks) / double(st.raysCast) : 0.0);
    nsPerSample.push_back(st.samples ? 1e6 * st.ms / double(st.samples) : 0.0);
    total.addCounters(st);
  }
  std::cout << std::fixed << std::setprecision(2) << "bench --only " << name << ": " << ms.size()
            << " frames " << s.width << "x" << s.height << ", median " << median(ms) << " ms, p90 "
            << percentile(ms, 0.9) << " ms, CPU " << median(cpuMs) << " ms; per ray (median frame) "
            << median(samplesPerRay) << " samples, " << median(checksPerRay) << " cell checks; "
            << median(nsPerSample) << " ns of frame time per sample; totals " << total.samples << " samples, "
            << total.cellChecks << " checks, " << total.brickLeaps << " leaps, " << total.colourLookups
            << " composited\n";
}

}  // namespace

void addBenchCommand(CLI::App& app) {
  struct Options {
    SceneOptions scene;
    ViewOptions view;
    int frames = 60, threads = 0, stride = 0;
    double advanceMm = 2.0;
    std::string jsonPath;
    bool vtk = false;
    bool scalar = false;
    bool pairBricks = false;
    std::string reuse = "off";
    std::string only;
    std::string simd = "best";
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("bench", "Fly along a path and compare basic, exact, preview and oracle casting");
  addSceneOptions(*cmd, o->scene);
  addViewOptions(*cmd, o->view);
  cmd->add_option("--frames", o->frames, "Frames to render (each with every method)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--advance", o->advanceMm, "mm the camera moves per frame with --camera/--look")
      ->check(finiteIn(-1000.0, 1000.0));
  cmd->add_option("--threads", o->threads, "Worker threads (0 = all)")->check(threadCount());
  cmd->add_option(
         "--stride", o->stride,
         "With a path: frames at every Nth waypoint from its start, in sequence (0 = spread over the path)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--json", o->jsonPath, "Write the results as JSON");
  cmd->add_flag(
      "--scalar", o->scalar,
      "Also render exact, preview and oracle on the scalar kernels (no SIMD packets), paired per frame");
  cmd->add_flag("--pair-bricks", o->pairBricks,
                "Also render every method with the other sample layout (--bricks), paired per frame");
  cmd->add_option(
         "--reuse", o->reuse,
         "Preview reuses the previous preview frame's first hits as start hints (frames in sequence)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--only", o->only,
                  "Render only this method along the path (for profiling): time and per-sample counters, no "
                  "comparison with basic (oracle still renders basic for its depths)")
      ->check(CLI::IsMember({"basic", "exact", "preview", "oracle"}));
  cmd->add_option("--simd", o->simd,
                  "Run the ray packets on this instruction set: best, AVX3 (or AVX512), AVX2, SSE4, SCALAR "
                  "(as this build has them)");
  cmd->add_flag("--vtk", o->vtk, "Also time VTK's CPU ray caster on the same views (needs X: xvfb-run -a)");
  cmd->callback([o] {
    RenderSettings settings = settingsFromOptions(o->view);  // refuse absurd sizes before loading
    if (!kernels::selectPacketTarget(o->simd.c_str()))
      throw std::runtime_error("--simd " + o->simd + ": not an instruction set this build and CPU run");
    // A scan without --path (and no --camera/--look) flies the path every flight takes.
    const bool posed = o->view.camera.size() == 3 && o->view.look.size() == 3;
    Scene scene = loadScene(o->scene, &o->view, /*flight=*/!posed);
    Renderer renderer;
    renderer.setVolume(scene.volume);
    renderer.setTransferFunction(scene.tf);
    settings = boundFrameWork(settings, renderer, std::cerr);
    settings.threads = o->threads;
    double classifyMs = renderer.prepare(o->threads);
    const double sampleBricksMs =
        settings.brickedSamples || o->pairBricks ? renderer.prepareSampleBricks(o->threads) : 0.0;

    // Camera per frame: along the path, or straight ahead from --camera/--look.
    std::vector<Camera> cameras;
    if (posed) {
      const Camera start = scene.startCamera;
      for (int f = 0; f < o->frames; ++f) {
        cameras.push_back(start);
        cameras.back().position += glm::normalize(start.forward) * (o->advanceMm * f);
      }
    } else {
      if (o->stride > 0) {
        // The follower's settled view at every stride-th waypoint from the path's start: a fly-through
        // at stride waypoints per frame, stopping 12 mm before the end so the last view looks down the lumen.
        const CenterlinePath path = flightPathOf(scene);
        std::vector<double> arcs;
        double arc = 0;
        for (size_t i = 0; i < scene.path.size() && int(arcs.size()) < o->frames; ++i) {
          if (i > 0) arc += glm::length(scene.path[i] - scene.path[i - 1]);
          if (arc > path.length() - kViewEndMarginMm) break;
          if (i % size_t(o->stride) == 0) arcs.push_back(arc);
        }
        if (!path.empty()) cameras = settledCameras(path, arcs, o->view);
      } else {
        cameras = flightCameras(flightPathOf(scene), o->frames, o->view);  // the viewer's autopilot flight
      }
      if (cameras.empty()) throw std::runtime_error("bench needs --path or --camera/--look");
    }

    if (!o->only.empty()) {
      benchOneMethod(renderer, cameras, settings, o->only, o->reuse == "on");
      return;
    }

    struct Series {
      std::vector<double> ms, psnr, rmse, differing, spacePct, hintedPct, basicPct, hintMs, samplesPerRay,
          footprint, cells, depthErr;
      int maxAbs = 0;
      void add(const MethodResult& r) {
        ms.push_back(r.ms);
        psnr.push_back(std::isfinite(r.error.psnrDb) ? r.error.psnrDb : 99.0);
        rmse.push_back(r.error.rmse);
        differing.push_back(r.error.pixelsDifferingPct);
        maxAbs = std::max(maxAbs, r.error.maxAbsError);
        spacePct.push_back(100.0 * r.stats.spaceTraversalShare());
        hintedPct.push_back(100.0 * r.stats.hintedShare());
        basicPct.push_back(
            r.stats.raysCast ? 100.0 * double(r.stats.raysIntegratedBasic) / double(r.stats.raysCast) : 0.0);
        hintMs.push_back(r.stats.hintBuildMs);
        samplesPerRay.push_back(r.stats.samplesPerRay());
        footprint.push_back(r.stats.meanFootprintPx());
        cells.push_back(double(r.stats.cellsProjected));
        depthErr.push_back(r.error.depthMeanAbsMm);
      }
    };
    Series basic, exact, preview, oracle;
    Series scalarSeries[3];  // --scalar: exact, preview, oracle without packets
    Series layoutSeries[4];  // --pair-bricks: basic, exact, preview, oracle with the other sample layout
    std::vector<double> enlargement;
    std::vector<Method> methods;
    for (bool packets : {true, false}) {
      if (!packets && !o->scalar) break;
      for (RenderMode mode : {RenderMode::Exact, RenderMode::Preview, RenderMode::Oracle}) {
        Method m{toString(mode), settings};
        m.settings.mode = mode;
        m.settings.packets = packets;
        m.settings.corridor.reuseHints = mode == RenderMode::Preview && o->reuse == "on";
        methods.push_back(m);
      }
    }
    const size_t firstLayoutMethod = methods.size();
    if (o->pairBricks)
      for (RenderMode mode :
           {RenderMode::Basic, RenderMode::Exact, RenderMode::Preview, RenderMode::Oracle}) {
        Method m{toString(mode), settings};
        m.settings.mode = mode;
        m.settings.brickedSamples = !settings.brickedSamples;
        m.settings.corridor.reuseHints = mode == RenderMode::Preview && o->reuse == "on";
        methods.push_back(m);
      }
    compareMethods(renderer, cameras.front(), settings, methods);  // warm-up, not measured
    for (const Camera& camera : cameras) {
      ViewComparison v = compareMethods(renderer, camera, settings, methods);
      basic.add(v.basic);
      enlargement.push_back(v.basic.stats.enlargementFactor);
      exact.add(v.methods[0]);
      preview.add(v.methods[1]);
      oracle.add(v.methods[2]);
      for (size_t i = 3; i < firstLayoutMethod; ++i) scalarSeries[i - 3].add(v.methods[i]);
      for (size_t i = firstLayoutMethod; i < v.methods.size(); ++i)
        layoutSeries[i - firstLayoutMethod].add(v.methods[i]);
    }

    nlohmann::json j;
    j["scene"] = scene.name;
    j["frames"] = int(cameras.size());
    j["stride"] = o->stride;
    j["width"] = settings.width;
    j["height"] = settings.height;
    j["projection"] = o->view.parallelWidthMm > 0 ? "parallel" : "perspective";
    if (o->view.parallelWidthMm > 0)
      j["view_width_mm"] = o->view.parallelWidthMm;
    else
      j["fov_deg"] = o->view.fovDeg;
    j["step_mm"] = renderer.effectiveStepMm(settings);
    j["threads"] = o->threads > 0 ? o->threads : int(std::thread::hardware_concurrency());
    j["machine"] = machineDescription(o->threads);
    j["build"] = buildType();
    j["simd"] =
        std::string(kernels::packetTargetName()) + ", " + std::to_string(kernels::packetWidth()) + " lanes";
    j["classify_ms"] = classifyMs;
    j["sample_bricks_ms"] = sampleBricksMs;
    j["enlargement_factor"] = median(enlargement);
    j["basic"] = {{"median_ms", median(basic.ms)},
                  {"p90_ms", percentile(basic.ms, 0.9)},
                  {"samples_per_ray", median(basic.samplesPerRay)}};
    j["exact"] = {{"median_ms", median(exact.ms)},
                  {"p90_ms", percentile(exact.ms, 0.9)},
                  {"max_abs_error", exact.maxAbs},
                  {"samples_per_ray", median(exact.samplesPerRay)}};
    j["preview"] = {{"median_ms", median(preview.ms)},
                    {"p90_ms", percentile(preview.ms, 0.9)},
                    {"psnr_db", median(preview.psnr)},
                    {"psnr_db_min", *std::min_element(preview.psnr.begin(), preview.psnr.end())},
                    {"rmse", median(preview.rmse)},
                    {"max_abs_error", preview.maxAbs},
                    {"pixels_differing_pct", median(preview.differing)},
                    {"depth_error_mm", median(preview.depthErr)},
                    {"rays_traversing_space_pct", median(preview.spacePct)},
                    {"reuse_hints", o->reuse == "on"},
                    {"rays_hinted_pct", median(preview.hintedPct)},
                    {"hint_build_ms", median(preview.hintMs)},
                    {"cells_projected", median(preview.cells)},
                    {"mean_footprint_px", median(preview.footprint)},
                    {"samples_per_ray", median(preview.samplesPerRay)}};
    j["oracle"] = {{"median_ms", median(oracle.ms)},
                   {"max_abs_error", oracle.maxAbs},
                   {"samples_per_ray", median(oracle.samplesPerRay)}};
    j["speedup"] = median(basic.ms) / median(preview.ms);
    j["exact_speedup"] = median(basic.ms) / median(exact.ms);
    j["preview_over_oracle"] = median(preview.ms) / median(oracle.ms);

    if (o->vtk) {
      VtkCasterTiming vtk =
          timeVtkFixedPointCaster(*scene.volume, scene.tf, cameras, settings.width, settings.height,
                                  renderer.effectiveStepMm(settings), settings.shading);
      if (vtk.available) {
        j["vtk_fixed_point"] = {{"median_ms", median(vtk.msPerFrame)},
                                {"p90_ms", percentile(vtk.msPerFrame, 0.9)}};
        j["exact_vs_vtk"] = median(vtk.msPerFrame) / median(exact.ms);
      } else {
        j["vtk_fixed_point"] = {{"unavailable", vtk.note}};
      }
    }
    std::cout << std::fixed << std::setprecision(2);
    std::cout << "bench: " << scene.name << ", " << cameras.size() << " frames " << settings.width << "x"
              << settings.height << " " << j["projection"].get<std::string>() << ", step "
              << j["step_mm"].get<double>() << " mm, enlargement " << j["enlargement_factor"].get<double>()
              << ", " << j["threads"].get<int>() << " threads, " << j["build"].get<std::string>()
              << ", packets " << j["simd"].get<std::string>() << "\n";
    std::cout << "setup: classification " << classifyMs << " ms, sample bricks ";
    if (settings.brickedSamples || o->pairBricks)
      std::cout << sampleBricksMs << " ms\n";
    else
      std::cout << "off\n";
    std::cout << "method    median ms   p90 ms  vs basic  samples/ray  PSNR dB  differing%  max err\n";
    auto row = [&](const char* name, const Series& s, bool errors) {
      std::cout << std::setw(8) << std::left << name << std::right << std::setw(11) << median(s.ms)
                << std::setw(9) << percentile(s.ms, 0.9) << std::setw(9) << median(basic.ms) / median(s.ms)
                << "x" << std::setw(12) << median(s.samplesPerRay);
      if (errors)
        std::cout << std::setw(9) << median(s.psnr) << std::setw(12) << median(s.differing) << std::setw(9)
                  << s.maxAbs;
      std::cout << "\n";
    };
    row("basic", basic, false);
    row("exact", exact, true);
    row("preview", preview, true);
    row("oracle", oracle, true);
    if (o->scalar) {
      const char* names[3] = {"exact", "preview", "oracle"};
      const Series* packetSeries[3] = {&exact, &preview, &oracle};
      nlohmann::json scalarJson;
      for (int i = 0; i < 3; ++i) {
        const std::string name = std::string(names[i]) + "/s";
        row(name.c_str(), scalarSeries[i], true);
        scalarJson[names[i]] = {
            {"median_ms", median(scalarSeries[i].ms)},
            {"max_abs_error", scalarSeries[i].maxAbs},
            {"packets_speedup", median(scalarSeries[i].ms) / median(packetSeries[i]->ms)}};
      }
      std::cout << "scalar kernels (/s) over packets: exact "
                << scalarJson["exact"]["packets_speedup"].get<double>() << "x, preview "
                << scalarJson["preview"]["packets_speedup"].get<double>() << "x, oracle "
                << scalarJson["oracle"]["packets_speedup"].get<double>() << "x\n";
      j["scalar_kernels"] = scalarJson;
    }
    if (o->pairBricks) {
      // Rows named after the other layout: "/b" bricked samples, "/l" the linear Volume::hu.
      const char* names[4] = {"basic", "exact", "preview", "oracle"};
      const Series* mainSeries[4] = {&basic, &exact, &preview, &oracle};
      const char* suffix = settings.brickedSamples ? "/l" : "/b";
      nlohmann::json layoutJson;
      for (int i = 0; i < 4; ++i) {
        row((std::string(names[i]) + suffix).c_str(), layoutSeries[i], true);
        std::vector<double> ratios;  // per frame: both layouts rendered the same view back to back
        for (size_t f = 0; f < layoutSeries[i].ms.size(); ++f)
          ratios.push_back(layoutSeries[i].ms[f] / mainSeries[i]->ms[f]);
        layoutJson[names[i]] = {{"median_ms", median(layoutSeries[i].ms)},
                                {"max_abs_error", layoutSeries[i].maxAbs},
                                {"time_over_main", median(ratios)}};
      }
      std::cout << "other layout (" << suffix << ") time over --bricks "
                << (settings.brickedSamples ? "on" : "off") << ", median of per-frame ratios: basic "
                << layoutJson["basic"]["time_over_main"].get<double>() << ", exact "
                << layoutJson["exact"]["time_over_main"].get<double>() << ", preview "
                << layoutJson["preview"]["time_over_main"].get<double>() << ", oracle "
                << layoutJson["oracle"]["time_over_main"].get<double>() << "\n";
      j[settings.brickedSamples ? "linear_samples" : "bricked_samples"] = layoutJson;
    }
    std::cout << "preview: " << median(preview.spacePct) << "% of rays traversed space (paper: 17.72%), "
              << median(preview.cells) << " cells projected, " << median(preview.footprint)
              << " px per footprint; preview/oracle time " << j["preview_over_oracle"].get<double>() << "\n";
    j["exact_rays_integrated_basic_pct"] = median(exact.basicPct);
    j["preview_rays_integrated_basic_pct"] = median(preview.basicPct);
    j["oracle_rays_integrated_basic_pct"] = median(oracle.basicPct);
    std::cout << "rays integrated by basic where that takes less work than skipping: exact "
              << median(exact.basicPct) << "%, preview " << median(preview.basicPct) << "%, oracle "
              << median(oracle.basicPct) << "%\n";
    if (o->reuse == "on")
      std::cout << "preview: " << median(preview.hintedPct) << "% of rays started from a reused hint, "
                << median(preview.hintMs) << " ms to reproject the hints\n";
    if (j.contains("exact_vs_vtk"))
      std::cout << "VTK vtkFixedPointVolumeRayCastMapper: " << j["vtk_fixed_point"]["median_ms"].get<double>()
                << " ms median; exact is " << j["exact_vs_vtk"].get<double>() << "x as fast\n";
    else if (o->vtk)
      std::cout << "VTK caster: " << j["vtk_fixed_point"]["unavailable"].get<std::string>() << "\n";
    if (!o->jsonPath.empty()) {
      writeFileDurably(o->jsonPath, j.dump(2) + "\n");
    }
  });
}

}  // namespace corridor::app
