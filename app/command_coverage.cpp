// corridor coverage VOLUME [--path FILE | --segment N] [--both-directions] [--fov DEG] [--size WxH]
// [--threads N] [--json FILE]: flies the centerline (or the N-th gas segment's, as `corridor segments` lists
// them) as the viewer's autopilot does and reports the share of the colon wall seen and the largest unseen
// patches (ui/reading/wall_coverage.h).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/cli_validators.h"
#include "app/commands.h"
#include "app/scene.h"
#include "io/durable_file.h"
#include "io/lumen/gas_segments.h"
#include "io/lumen/lumen_centerline.h"
#include "io/scene/phantom_truth.h"
#include "renderer/renderer.h"
#include "ui/reading/coverage_flight.h"
#include "ui/reading/wall_coverage.h"

namespace corridor::app {
namespace {

nlohmann::json vec(const glm::dvec3& p) {
  return nlohmann::json::array({p.x, p.y, p.z});
}

// The centerline of gas segment `number` (1 = the largest), found as `corridor segments` finds them.
std::vector<glm::dvec3> segmentPath(const Scene& scene, int number) {
  if (number < 1)
    throw std::runtime_error(
        "--segment: " + std::to_string(number) +
        " is not a segment number (1 is the largest, as `corridor segments` lists them)");
  std::cerr << "corridor: finding the gas segments\n";
  const GasSegmentOptions options;
  const std::vector<GasSegment> segments = findGasSegments(*scene.volume, options);
  if (size_t(number) > segments.size()) {
    std::ostringstream text;
    text << "--segment: " << number << " is not a gas segment of " << scene.name << " (it has "
         << segments.size() << " over " << options.minMl << " ml; `corridor segments` lists them)";
    throw std::runtime_error(text.str());
  }
  const GasSegment& segment = segments[size_t(number - 1)];
  std::cerr << "corridor: segment " << number << ": " << std::fixed << std::setprecision(1)
            << segment.volumeMl << " ml, " << segment.lengthMm << " mm; computing its centerline\n";
  return segmentCenterline(*scene.volume, segment, options).points;
}

// The polyps of NAME.truth.json beside VOLUME (`corridor phantom colon --tagged-fluid` writes it);
// none when there is no such file or it holds no polyps.
std::vector<Polyp> polypsOfTruthBeside(const std::string& volumePath) {
  std::ifstream in(truthPathBeside(volumePath));
  std::vector<Polyp> out;
  if (!in) return out;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const nlohmann::json& p : j.at("polyps")) {
      Polyp polyp;
      const nlohmann::json& c = p.at("centre");
      polyp.centre = glm::dvec3(c.at(0).get<double>(), c.at(1).get<double>(), c.at(2).get<double>());
      polyp.diameterMm = p.at("diameter_mm").get<double>();
      polyp.submerged = p.value("submerged", false);
      out.push_back(polyp);
    }
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "corridor: note: " << truthPathBeside(volumePath) << ": not read (" << e.what() << ")\n";
    out.clear();
  }
  return out;
}

}  // namespace

void addCoverageCommand(CLI::App& app) {
  struct Options {
    SceneOptions scene;
    bool bothDirections = false;
    double fovDeg = kFlightFovDeg, frameSpacingMm = 2.0,
           maxAngleDeg = reading::CoverageSettings{}.maxViewAngleDeg;
    std::string size = "256x256", json;  // read at every other pixel, as the viewer reads its frames
    int patches = 5;
    int threads = 0;  // render threads, 0 = all; the result does not depend on it
    int segment = 0;
    bool segmentGiven = false;  // false: the scene's path or the automatic centerline
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "coverage", "Fly the centerline as the autopilot does and report the share of the colon wall seen");
  addSceneOptions(*cmd, o->scene);
  cmd->add_option_function<int>(
         "--segment",
         [o](const int& n) {
           o->segment = n;
           o->segmentGiven = true;
         },
         "Fly the centerline of this gas segment (1 = the largest, as `corridor segments` lists them)")
      ->excludes("--path");
  cmd->add_flag("--both-directions", o->bothDirections,
                "Fly to the end and back (seen_pct_forward is the first leg)");
  cmd->add_option("--fov", o->fovDeg, "Vertical field of view, degrees")->check(finiteIn(1.0, 179.0));
  cmd->add_option("--size", o->size, "Frame size WxH (first hits are counted per pixel)")
      ->check(sizeFields(2, 2048));
  cmd->add_option("--frame-spacing", o->frameSpacingMm, "mm of travel between frames")
      ->check(finiteIn(0.1, 50.0));
  cmd->add_option("--max-angle", o->maxAngleDeg,
                  "Largest angle between the wall normal and the view that counts, degrees")
      ->check(finiteIn(1.0, 89.9));
  cmd->add_option("--patches", o->patches, "How many of the largest unseen patches to list")
      ->check(CLI::Range(0, 1000));
  cmd->add_option("--threads", o->threads, "Render threads (0 = all; the result is the same for any count)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--json", o->json, "Write the result as JSON to this file");
  cmd->callback([o] {
    const std::vector<int> wh = parseSize(o->size, 2, 2048);
    using Clock = std::chrono::steady_clock;
    // The path the viewer's autopilot flies, by the one opener: the scene's (the phantom's own, a --path
    // file), else the whole colon's, each trimmed to space cells (trimScenePath), as the viewer opens it; or
    // a gas segment's when asked, untrimmed, as the viewer's segment list flies it.
    Scene scene = loadScene(o->scene, nullptr, /*flight=*/!o->segmentGiven);
    auto t0 = Clock::now();
    Renderer renderer;
    renderer.setVolume(scene.volume);
    renderer.setTransferFunction(scene.tf);
    renderer.prepare(o->threads);
    if (o->segmentGiven) {
      scene.path = segmentPath(scene, o->segment);
      scene.pathGaps.clear();
      scene.flight.reset();
    }
    FlightPath flown;
    if (scene.flight) flown = *scene.flight;
    flown.points = scene.path;
    flown.gaps = scene.pathGaps;
    const std::vector<glm::dvec3>& path = flown.points;
    const CenterlinePath flightPath(path, flown.gaps);
    reading::CoverageSettings coverageSettings;
    coverageSettings.maxViewAngleDeg = o->maxAngleDeg;
    reading::WallCoverage coverage(*scene.volume, renderer.cells(), path, coverageSettings);
    if (coverage.wallCells() == 0)
      throw std::runtime_error(
          "coverage: the path does not run through space cells of the transfer function (no wall)");
    reading::CoverageFlightSettings flight;
    flight.fovDeg = o->fovDeg;
    flight.width = wh[0];
    flight.height = wh[1];
    flight.frameSpacingMm = o->frameSpacingMm;
    flight.bothDirections = o->bothDirections;
    flight.threads = o->threads;
    const bool terminal = isatty(fileno(stderr));
    const reading::CoverageFlightResult r =
        reading::flyForCoverage(renderer, coverage, flightPath, flight, [terminal](double f) {
          if (terminal) std::cerr << "\rflying: " << int(f * 100) << "%" << std::flush;
        });
    if (terminal) std::cerr << "\r\033[K";
    for (const PathGap& g : flightPath.gaps())
      std::cerr << "corridor: note: jumped a gap of " << std::fixed << std::setprecision(1) << g.lengthMm()
                << " mm at " << g.fromMm << " mm along the path (collapsed or fluid-filled, not flown)"
                << (o->bothDirections ? ", both ways" : "") << "\n";
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    const std::vector<reading::UnseenPatch> patches = coverage.unseenPatches(size_t(o->patches));
    const std::optional<Camera> next = coverage.nextUnseenView();

    std::cout << std::fixed << std::setprecision(1) << "coverage of " << scene.name;
    if (o->segmentGiven) std::cout << " segment " << o->segment;
    std::cout << ": path " << r.pathLengthMm << " mm " << (o->bothDirections ? "both directions" : "forward")
              << ", " << r.frames << " frames " << wh[0] << "x" << wh[1] << " fov " << o->fovDeg
              << ", view angle <= " << o->maxAngleDeg << " deg\n"
              << "wall " << coverage.wallCells() << " cells, " << coverage.wallAreaMm2() << " mm2; seen "
              << coverage.seenCells() << " cells, seen_pct " << std::setprecision(2) << 100.0 * r.seenShare;
    if (o->bothDirections) std::cout << " (seen_pct_forward " << 100.0 * r.seenShareForward << ")";
    std::cout << std::setprecision(1) << " in " << seconds << " s\n";
    for (size_t i = 0; i < patches.size(); ++i)
      std::cout << "unseen patch " << i + 1 << ": " << patches[i].areaMm2 << " mm2 at "
                << formatMm(patches[i].centreMm) << "\n";
    if (next)
      std::cout << "next unseen view: camera " << formatMm(next->position) << " looking "
                << formatMm(next->forward) << "\n";

    if (!o->json.empty()) {
      nlohmann::json j = {{"volume", scene.name},
                          {"segment", o->segmentGiven ? o->segment : 0},
                          {"path_length_mm", r.pathLengthMm},
                          {"both_directions", o->bothDirections},
                          {"frames", r.frames},
                          {"size", {wh[0], wh[1]}},
                          {"fov_deg", o->fovDeg},
                          {"frame_spacing_mm", o->frameSpacingMm},
                          {"max_view_angle_deg", o->maxAngleDeg},
                          {"wall_cells", coverage.wallCells()},
                          {"wall_area_mm2", coverage.wallAreaMm2()},
                          {"seen_cells", coverage.seenCells()},
                          {"seen_area_mm2", coverage.seenAreaMm2()},
                          {"seen_pct", 100.0 * r.seenShare},
                          {"seconds", seconds}};
      if (o->bothDirections) j["seen_pct_forward"] = 100.0 * r.seenShareForward;
      nlohmann::json list = nlohmann::json::array();
      for (const reading::UnseenPatch& p : patches)
        list.push_back({{"area_mm2", p.areaMm2},
                        {"centre", vec(p.centreMm)},
                        {"normal", vec(p.normal)},
                        {"cells", p.cells}});
      j["unseen_patches"] = list;
      j["segments_flown"] = flown.colon ? flown.colon->segments.size() : size_t(1);
      j["cleansed_ml"] = scene.cleansing.detected ? scene.cleansing.cleansedMl : 0.0;
      nlohmann::json gaps = nlohmann::json::array();
      for (const PathGap& g : flightPath.gaps()) gaps.push_back(g.lengthMm());
      j["gaps_mm"] = gaps;
      j["path_rule"] = flown.rule.empty() ? std::string(o->segmentGiven ? "gas segment" : "path of the scene")
                                          : flown.rule;
      if (flown.colon) {
        nlohmann::json marks = nlohmann::json::array();
        for (const ColonLandmark& l : flown.colon->landmarks)
          marks.push_back(
              {{"name", landmarkName(l.kind)}, {"arc_mm", l.arcMm}, {"position", vec(l.positionMm)}});
        j["landmarks"] = marks;
      }
      // The phantom's polyps: its own, or those of the truth written beside a phantom's file.
      std::vector<Polyp> truth = scene.polyps;
      if (!scene.phantom) truth = polypsOfTruthBeside(o->scene.request.volumePath);
      if (scene.phantom || !truth.empty()) {
        nlohmann::json polyps = nlohmann::json::array();
        for (const Polyp& p : truth) {
          const reading::WallCoverage::RegionCount c = coverage.wallWithin(p.centre, 0.5 * p.diameterMm);
          polyps.push_back({{"centre", vec(p.centre)},
                            {"diameter_mm", p.diameterMm},
                            {"submerged", p.submerged},
                            {"wall_cells", c.wallCells},
                            {"seen_cells", c.seenCells},
                            {"seen", reading::polypSeen(c)}});
        }
        j["polyps"] = polyps;
      }
      if (next) j["next_unseen_view"] = {{"position", vec(next->position)}, {"forward", vec(next->forward)}};
      writeFileDurably(o->json, j.dump(2) + "\n");
    }
  });
}

}  // namespace corridor::app
