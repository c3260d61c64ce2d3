#include "io/scene/scene_source.h"

#include <chrono>
#include <glm/geometric.hpp>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "io/path_file.h"
#include "io/scene/centerline_follower.h"
#include "renderer/renderer.h"

namespace corridor {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string phantomName(const glm::ivec3& dims) {
  return "phantom colon " + std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" +
         std::to_string(dims.z);
}

// A path none of whose waypoints lies in the volume flies the camera through nothing: refused, naming the
// file.
void requireWaypointInside(const std::vector<glm::dvec3>& path, const Volume& volume,
                           const std::string& file) {
  const glm::dvec3 lo = volume.worldMin(), hi = volume.worldMax();
  for (const glm::dvec3& p : path)
    if (p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z) return;
  std::ostringstream text;
  text << std::fixed << std::setprecision(1) << file << ": none of its " << path.size()
       << " waypoints lies inside the volume (world mm " << lo.x << ".." << hi.x << ", " << lo.y << ".."
       << hi.y << ", " << lo.z << ".." << hi.z << ")";
  throw std::runtime_error(text.str());
}

// The transfer-function rule again on what the scene now knows; a change of preset is said in notes.
void decideLookAgain(Scene& scene) {
  if (scene.tfUserChosen) return;
  TransferChoice choice = chooseTransferFunction("", "", *scene.volume, scene.path, scene.gas);
  if (choice.preset != scene.preset)
    scene.notes.push_back("transfer function changed to the " + choice.preset + " preset (was " +
                          scene.preset + "): " + choice.reason);
  scene.tf = std::move(choice.tf);
  scene.tfNote = choice.reason;
  scene.preset = choice.preset;
}

double polylineLength(const std::vector<glm::dvec3>& p) {
  double l = 0;
  for (size_t i = 1; i < p.size(); ++i) l += glm::length(p[i] - p[i - 1]);
  return l;
}

}  // namespace

Scene readScene(const SceneRequest& request, const LoadProgress& progress) {
  Scene out;
  const auto start = Clock::now();
  if (request.volumePath.empty()) {
    ColonPhantom phantom = makeColonPhantom(request.phantom);
    out.path = std::move(phantom.centerline);
    out.polyps = std::move(phantom.polyps);
    out.volume = std::make_shared<Volume>(std::move(phantom.volume));
    out.phantom = true;
    out.name = phantomName(request.phantom.dims);
    out.report.frameSource = "built-in phantom (LPS)";  // patientFrame LPS, as initialised
    for (int a = 0; a < 3; ++a)
      out.report.storedAxes[size_t(a)] =
          patientDirection(PatientFrame::LPS, glm::dvec3(a == 0, a == 1, a == 2));
  } else {
    LoadOptions load;
    load.seriesUid = request.seriesUid;
    load.progress = progress;
    out.volume = std::make_shared<Volume>(loadVolume(request.volumePath, &out.report, load));
    out.name = request.volumePath;
    out.seriesUid = out.report.seriesUid;
  }
  out.readS = secondsSince(start);
  if (!request.pathFile.empty()) {
    out.path = loadPath(request.pathFile);
    requireWaypointInside(out.path, *out.volume, request.pathFile);
  }
  return out;
}

void chooseSceneLook(Scene& scene, const SceneRequest& request) {
  if (CenterlinePath(scene.path).empty()) scene.gas = findScanStart(*scene.volume);
  TransferChoice choice =
      chooseTransferFunction(request.tfPath, request.preset, *scene.volume, scene.path, scene.gas);
  scene.tf = std::move(choice.tf);
  scene.tfNote = choice.reason;
  scene.preset = choice.preset;
  scene.tfUserChosen = choice.userChosen;
}

void placeSceneCamera(Scene& scene, const SceneRequest& request) {
  const Volume& volume = *scene.volume;
  const ScanStart& gas = scene.gas;
  if (request.startPose) {
    scene.startCamera = Camera(*request.startPose, request.lens);
    scene.startReason = "camera from the command line";
  } else if (!CenterlinePath(scene.path).empty()) {
    scene.startCamera = Camera(startPoseOnPath(scene.path, request.up), request.lens);
    scene.startReason = "camera at the start of the path, looking along it";
  } else if (gas.found) {
    scene.startCamera = Camera(CameraPose{gas.position, gas.forward, gas.up}, request.lens);
    std::ostringstream s;
    s << std::fixed << std::setprecision(1) << "camera in the largest gas region (" << gas.regionMl << " ml)";
    scene.startReason = s.str();
  } else {
    scene.startCamera = Camera(
        CameraPose{0.5 * (volume.worldMin() + volume.worldMax()), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1)},
        request.lens);
    scene.startReason = "camera at the centre of the volume (no path and no gas region inside the scan)";
  }
}

void cleanseScene(Scene& scene, const SceneRequest& request, const StageControl& control) {
  if (!request.cleansing) {
    scene.cleansing = CleansingReport{};
    scene.cleansing.reason = "cleansing turned off (--no-cleansing)";
    return;
  }
  const auto start = Clock::now();
  CleansingOptions options;
  options.cancel = control.cancel;
  options.progress = control.progress;
  try {
    CleansingResult result = cleanseTaggedFluid(*scene.volume, options);
    scene.cleansing = result.report;
    if (result.cleansed) {
      scene.unsubtracted = scene.volume;
      scene.cleansed = std::move(result.cleansed);
      scene.cleansedMask = std::make_shared<const std::vector<uint8_t>>(std::move(result.mask));
      scene.volume = scene.cleansed;
    }
  } catch (const std::invalid_argument& e) {
    scene.cleansing = CleansingReport{};
    scene.cleansing.reason = std::string("cleansing failed: ") + e.what();
  }
  scene.cleansingS = secondsSince(start);
}

void findScenePath(Scene& scene, const SceneRequest& request, const StageControl& control) {
  if (!request.findPath || !CenterlinePath(scene.path).empty()) return;
  const auto start = Clock::now();
  FlightPathOptions options;
  options.frame = patientAxesOf(scene.report.patientFrame);
  options.wallClearanceMm = request.wallClearanceMm;
  options.progress = control.progress;
  options.cancel = control.cancel;
  try {
    FlightPath found = findFlightPath(*scene.volume, scene.gas, options);
    scene.path = found.points;
    scene.pathGaps = found.gaps;
    scene.wholeColonPath = found.colon.has_value();
    scene.flight = std::move(found);
  } catch (const std::runtime_error& e) {
    scene.pathError = e.what();
  }
  scene.pathS = secondsSince(start);
  if (CenterlinePath(scene.path).empty()) return;
  decideLookAgain(scene);
  if (!request.startPose) placeSceneCamera(scene, request);
}

void trimScenePath(Scene& scene, const SceneRequest& request, const CellGrid& cells) {
  if (CenterlinePath(scene.path).empty()) return;
  FlightPath path;
  if (scene.flight) path = *scene.flight;
  path.points = scene.path;
  path.gaps = scene.pathGaps;
  const double before = polylineLength(path.points);
  path = trimToSpaceCells(std::move(path), *scene.volume, cells);
  if (path.points.size() == scene.path.size()) return;
  scene.trimmedMm = before - polylineLength(path.points);
  scene.path = path.points;
  scene.pathGaps = path.gaps;
  if (scene.flight) scene.flight = std::move(path);
  decideLookAgain(scene);
  if (!request.startPose) placeSceneCamera(scene, request);
}

CellGrid classifyForTrim(std::shared_ptr<const Volume> volume, const TransferFunction& tf, int threads) {
  Renderer renderer;
  renderer.setVolume(std::move(volume));
  renderer.setTransferFunction(tf);
  renderer.prepare(threads);
  return renderer.cells();
}

Scene openScene(const SceneRequest& request, const SceneProgress& progress) {
  auto begins = [&](const char* stage, const Scene& scene) {
    if (progress.begins) progress.begins(stage, scene);
  };
  Scene scene = readScene(request, progress.reading);
  begins("look", scene);
  chooseSceneLook(scene, request);
  begins("camera", scene);
  placeSceneCamera(scene, request);
  begins("cleansing", scene);
  cleanseScene(scene, request);
  begins("path", scene);
  findScenePath(scene, request);
  if (request.findPath && CenterlinePath(scene.path).empty() && !scene.pathError.empty())
    throw std::runtime_error(scene.pathError);
  begins("trim", scene);
  if (!CenterlinePath(scene.path).empty())
    trimScenePath(scene, request, classifyForTrim(scene.volume, scene.tf));
  return scene;
}

}  // namespace corridor
