#include "ui/scene_loader.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "io/lumen_centerline.h"
#include "io/path_file.h"
#include "io/volume_io.h"
#include "ui/autopilot.h"
#include "ui/lumen_guard.h"

namespace corridor::ui {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double nowS() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

// Shares of the overall fraction, from the chest CT: reading and the centerline take about the
// same time, classification (cells and gradients) a little less.
constexpr double kReadEnd = 0.45, kCenterlineEnd = 0.8;

Camera cameraAtPathStart(const std::vector<glm::dvec3>& path, const Camera& lens) {
  Autopilot pilot{CenterlinePath(path)};
  // Anterior up (-y in LPS) when the path runs head-to-foot, as a bronchoscopist holds the scope;
  // otherwise +z up, as for the colon.
  glm::dvec3 along = pilot.path().at(std::min(10.0, pilot.path().length())) - pilot.path().at(0);
  bool vertical = glm::length(along) > 0 && std::abs(glm::normalize(along).z) > 0.8;
  Pose start = pilot.poseAt(0, 1, vertical ? glm::dvec3(0, -1, 0) : glm::dvec3(0, 0, 1));
  Camera c = lens;
  c.position = start.position;
  c.forward = start.forward;
  c.up = start.up;
  return c;
}

Camera cameraAtVolumeCentre(const Volume& volume, const Camera& lens) {
  Camera c = lens;
  c.position = 0.5 * (volume.worldMin() + volume.worldMax());
  c.forward = glm::dvec3(0, 1, 0);
  c.up = glm::dvec3(0, 0, 1);
  return c;
}

// The path without its leading and trailing points that fail keep; unchanged when fewer than 2 remain.
template <typename Keep>
std::vector<glm::dvec3> trimEnds(const std::vector<glm::dvec3>& path, Keep keep) {
  size_t first = 0, last = path.size();
  while (first < last && !keep(first)) ++first;
  while (last > first && !keep(last - 1)) --last;
  if (last - first < 2) return path;
  return std::vector<glm::dvec3>(path.begin() + std::ptrdiff_t(first), path.begin() + std::ptrdiff_t(last));
}

}  // namespace

std::string choosePreset(const Volume& volume, const std::vector<glm::dvec3>& path, std::string* why) {
  constexpr double kNearFaceMm = 5.0;
  double top = volume.worldMax().z;
  bool airway = path.size() >= 2 && (top - path.front().z < kNearFaceMm || top - path.back().z < kNearFaceMm);
  if (why)
    *why = airway ? "bronchoscopy preset: the lumen leaves the top of the scan (an airway)"
                  : "colonoscopy preset: the lumen is closed inside the scan";
  return airway ? "bronchus" : "colon";
}

std::vector<glm::dvec3> trimToWallDistance(const Centerline& centerline, double clearanceMm) {
  const std::vector<glm::dvec3>& path = centerline.points;
  if (centerline.wallDistanceMm.size() != path.size()) return path;
  return trimEnds(path, [&](size_t i) { return centerline.wallDistanceMm[i] >= clearanceMm; });
}

std::vector<glm::dvec3> trimToFreeSpace(const std::vector<glm::dvec3>& path, const LumenGuard& guard) {
  return trimEnds(path, [&](size_t i) { return guard.isFree(path[i]); });
}

LoadedScene loadViewerScene(const SceneLoadRequest& request,
                            const std::function<void(const LoadProgressState&)>& progress,
                            const std::atomic<bool>* cancel) {
  auto report = [&](const char* stage, double fraction) {
    if (cancel && *cancel) throw LoadCancelled{};
    if (progress) progress(LoadProgressState{stage, fraction});
  };
  if (request.volumePath.empty()) throw std::runtime_error("no volume path given");
  LoadedScene out;
  ViewerScene& scene = out.scene;
  scene.name = request.volumePath;

  auto start = Clock::now();
  report("reading", 0.0);
  LoadReport loadReport;
  LoadOptions load;
  load.seriesUid = request.seriesUid;
  load.progress = [&](double f) { report("reading", kReadEnd * f); };
  double fullLengthMm = 0;
  auto volume = std::make_shared<Volume>(loadVolume(request.volumePath, &loadReport, load));
  out.readS = secondsSince(start);
  for (const std::string& note : loadReport.notes) out.notes.push_back(request.volumePath + ": " + note);
  scene.volume = volume;

  start = Clock::now();
  report("centerline", kReadEnd);
  if (!request.pathFile.empty()) {
    scene.path = loadPath(request.pathFile);
    fullLengthMm = CenterlinePath(scene.path).length();
  } else {
    CenterlineOptions centerline;
    centerline.progress = [&](double f) { report("centerline", kReadEnd + (kCenterlineEnd - kReadEnd) * f); };
    try {
      Centerline found = findLumenCenterline(*volume, centerline);
      fullLengthMm = found.lengthMm;
      scene.path = trimToWallDistance(found, request.wallClearanceMm);
    } catch (const std::runtime_error& e) {
      // A scan without a usable lumen is still worth looking at: free flight from its centre.
      out.notes.push_back(std::string("no centerline: ") + e.what());
    }
  }
  out.centerlineS = secondsSince(start);

  if (!request.tfPath.empty()) {
    scene.tf = TransferFunction::load(request.tfPath);
    scene.tfNote = "transfer function from " + request.tfPath;
  } else {
    std::string preset = request.preset;
    if (preset.empty()) preset = choosePreset(*volume, scene.path, &scene.tfNote);
    else scene.tfNote = preset + " preset (chosen by the user)";
    scene.tf = TransferFunction::presetNamed(preset);
  }

  start = Clock::now();
  report("classifying", kCenterlineEnd);
  // The worker classifies and builds the per-volume gradients (about 1 s on the chest CT) here, on this
  // thread, not in the way of the first frame the user sees.
  out.worker = std::make_unique<RenderWorker>(volume, scene.tf);
  out.classifyS = secondsSince(start);

  if (scene.path.size() >= 2)
    scene.path = trimToFreeSpace(scene.path, LumenGuard(volume, out.worker->cells(), 0.0));
  double flownLengthMm = CenterlinePath(scene.path).length();
  if (request.startCamera) scene.startCamera = *request.startCamera;
  else if (scene.path.size() >= 2) scene.startCamera = cameraAtPathStart(scene.path, request.lens);
  else scene.startCamera = cameraAtVolumeCentre(*volume, request.lens);
  report("classifying", 1.0);

  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(1);
  line << "Loaded " << loadReport.format << " " << volume->dims.x << "x" << volume->dims.y << "x" << volume->dims.z
       << " (" << out.readS << " s), centerline ";
  if (scene.path.size() >= 2) line << fullLengthMm << " mm, " << flownLengthMm << " mm of it flown ";
  else line << "none ";
  line << "(" << out.centerlineS << " s), classified (" << out.classifyS << " s)";
  out.summary = line.str();
  return out;
}

SceneLoader::SceneLoader(SceneLoadRequest request, std::function<void(const LoadProgressState&)> echo)
    : request_(std::move(request)), echo_(std::move(echo)), startS_(nowS()) {
  progress_.stage = "reading";
  thread_ = std::thread([this] {
    std::unique_ptr<LoadedScene> scene;
    std::string error;
    try {
      scene = std::make_unique<LoadedScene>(loadViewerScene(
          request_,
          [this](const LoadProgressState& p) {
            {
              std::lock_guard lock(mutex_);
              progress_ = p;
            }
            if (echo_) echo_(p);
          },
          &cancel_));
    } catch (const LoadCancelled&) {
      error = request_.volumePath + ": loading cancelled";
    } catch (const std::exception& e) {
      error = e.what();
    } catch (...) {
      error = request_.volumePath + ": unknown error while loading";
    }
    std::lock_guard lock(mutex_);
    scene_ = std::move(scene);
    error_ = std::move(error);
    endS_ = nowS();
    finished_ = true;
  });
}

SceneLoader::~SceneLoader() {
  cancel_ = true;
  thread_.join();
}

LoadProgressState SceneLoader::progress() const {
  std::lock_guard lock(mutex_);
  return progress_;
}

std::unique_ptr<LoadedScene> SceneLoader::takeScene() {
  std::lock_guard lock(mutex_);
  return std::move(scene_);
}

std::string SceneLoader::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

double SceneLoader::elapsedS() const {
  std::lock_guard lock(mutex_);
  return (finished_ ? endS_ : nowS()) - startS_;
}

}  // namespace corridor::ui
