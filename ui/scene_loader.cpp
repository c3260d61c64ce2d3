#include "ui/scene_loader.h"

#include <chrono>
#include <sstream>
#include <stdexcept>

#include "io/lumen/air_regions.h"
#include "io/scene/centerline_follower.h"

namespace corridor::ui {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double nowS() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

std::string knownAbout(const Scene& scene) {
  const Volume& v = *scene.volume;
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(2);
  out << (scene.phantom ? std::string("built-in phantom") : scene.report.format) << " " << v.dims.x << "x"
      << v.dims.y << "x" << v.dims.z << ", " << v.spacing.x << " x " << v.spacing.y << " x " << v.spacing.z
      << " mm";
  if (!scene.report.seriesUid.empty()) {
    out << ", series " << scene.report.seriesUid;
    if (scene.report.seriesInDirectory > 1) out << " (of " << scene.report.seriesInDirectory << ")";
  }
  return out.str();
}

using Publish = std::function<void(std::unique_ptr<SceneHandover>)>;

// The opener's stages, in its order, with the classification the renderer needs between the look and
// the camera. Returns the last handover (after the path and trim stages).
std::unique_ptr<SceneHandover> runStages(const SceneRequest& request,
                                         const std::function<void(const LoadProgressState&)>& progress,
                                         const std::atomic<bool>* cancel, const Publish& publishScene,
                                         const Publish& publishCleansing) {
  // Shares of the overall fraction: reading, classification and gradients, cleansing, then the path.
  constexpr double kRead = 0.5, kClassified = 0.65, kCleansed = 0.75;
  std::string known;
  auto report = [&](const char* stage, double fraction) {
    if (cancel && *cancel) throw LoadCancelled{};
    if (progress) progress(LoadProgressState{stage, fraction, known});
  };

  // 1. read
  report("reading", 0.0);
  Scene scene = readScene(request, [&](double f) { report("reading", kRead * f); });
  known = knownAbout(scene);
  auto first = std::make_unique<SceneHandover>();
  for (const std::string& note : scene.report.notes) first->notes.push_back(scene.name + ": " + note);
  report("classifying", kRead);

  // 2. look, and the render worker's classification for it
  const auto start = Clock::now();
  chooseSceneLook(scene, request);
  first->worker = std::make_unique<RenderWorker>(scene.volume, scene.tf, /*deferGradients=*/true);
  std::shared_ptr<const CellGrid> cells = first->worker->cells();
  first->classifyS = secondsSince(start);

  // 3. camera: the first image can be drawn
  placeSceneCamera(scene, request);
  first->pathPending = request.findPath && CenterlinePath(scene.path).empty();
  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(1);
  line << "Loaded " << known << " (read " << scene.readS << " s, classified " << first->classifyS << " s)";
  if (!request.pathFile.empty())
    line << ", path " << CenterlinePath(scene.path).length() << " mm from " << request.pathFile;
  else if (scene.phantom)
    line << ", path " << CenterlinePath(scene.path).length() << " mm (the phantom's centerline)";
  else if (scene.gas.found)
    line << ", camera in the largest gas region (" << scene.gas.regionMl << " ml)";
  first->summary = line.str();
  first->scene = scene;
  report("cleansing", kClassified);
  publishScene(std::move(first));

  // 4. cleansing, and a worker for the cleansed volume
  auto cleansing = std::make_unique<SceneHandover>();
  StageControl cleanseControl;
  cleanseControl.cancel = cancel;
  cleanseControl.progress = [&](double f) {
    report("cleansing", kClassified + (kCleansed - kClassified) * f);
  };
  try {
    cleanseScene(scene, request, cleanseControl);
  } catch (const SearchCancelled&) {
    throw LoadCancelled{};
  }
  if (scene.cleansed) {
    cleansing->worker = std::make_unique<RenderWorker>(scene.cleansed, scene.tf, /*deferGradients=*/true);
    cells = cleansing->worker->cells();
  }
  cleansing->summary = cleansingSummary(scene.cleansing);
  cleansing->scene = scene;
  publishCleansing(std::move(cleansing));

  // 4. the path every flight takes, on the rendered volume; 5. the trim to its space cells
  auto out = std::make_unique<SceneHandover>();
  const bool findPath = request.findPath && CenterlinePath(scene.path).empty();
  report(findPath ? "centerline" : "cleansing", findPath ? kCleansed : 1.0);
  StageControl pathControl;
  pathControl.cancel = cancel;
  pathControl.progress = [&](double f) { report("centerline", kCleansed + (1.0 - kCleansed) * f); };
  try {
    findScenePath(scene, request, pathControl);
  } catch (const SearchCancelled&) {
    throw LoadCancelled{};
  }
  trimScenePath(scene, request, *cells);
  if (!scene.pathError.empty()) out->notes.push_back("no centerline: " + scene.pathError);
  for (const std::string& note : scene.notes) out->notes.push_back(note);
  std::ostringstream summary;
  summary.setf(std::ios::fixed);
  summary.precision(1);
  if (findPath) {
    summary << "centerline ";
    if (scene.flight && !CenterlinePath(scene.path).empty()) {
      const CenterlinePath flown(scene.path, scene.pathGaps);
      summary << scene.flight->foundLengthMm << " mm, " << flown.flownLength() << " mm of it flown";
      if (!flown.gaps().empty()) summary << " (" << flown.gaps().size() << " gaps jumped)";
      summary << "; " << scene.flight->rule;
      const std::string landmarks = landmarkSummary(*scene.flight);
      if (!landmarks.empty()) summary << "; " << landmarks;
    } else {
      summary << "none";
    }
    summary << " (" << scene.pathS << " s, in the background)";
  } else if (scene.trimmedMm > 0) {
    summary << "path trimmed to the lumen: " << scene.trimmedMm << " mm of its ends lie in tissue";
  }
  out->summary = summary.str();
  out->scene = std::move(scene);
  report(findPath ? "centerline" : "cleansing", 1.0);
  return out;
}

}  // namespace

SceneLoader::SceneLoader(SceneRequest request, std::function<void(const LoadProgressState&)> echo)
    : request_(std::move(request)), echo_(std::move(echo)), startS_(nowS()) {
  progress_.stage = "reading";
  thread_ = std::thread([this] {
    std::unique_ptr<SceneHandover> path;
    std::string error;
    const std::string what =
        request_.volumePath.empty() ? std::string("built-in phantom") : request_.volumePath;
    try {
      path = runStages(
          request_,
          [this](const LoadProgressState& p) {
            {
              std::lock_guard lock(mutex_);
              progress_ = p;
            }
            if (echo_) echo_(p);
          },
          &cancel_,
          [this](std::unique_ptr<SceneHandover> scene) {
            std::lock_guard lock(mutex_);
            scene_ = std::move(scene);
            sceneReady_ = true;
          },
          [this](std::unique_ptr<SceneHandover> cleansing) {
            std::lock_guard lock(mutex_);
            cleansing_ = std::move(cleansing);
          });
    } catch (const LoadCancelled&) {
      error = what + ": loading cancelled";
    } catch (const std::exception& e) {
      error = e.what();
    } catch (...) {
      error = what + ": unknown error while loading";
    }
    std::lock_guard lock(mutex_);
    path_ = std::move(path);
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

bool SceneLoader::sceneReady() const {
  std::lock_guard lock(mutex_);
  return sceneReady_ && scene_;
}

std::unique_ptr<SceneHandover> SceneLoader::takeScene() {
  std::lock_guard lock(mutex_);
  return std::move(scene_);
}

std::unique_ptr<SceneHandover> SceneLoader::takePath() {
  std::lock_guard lock(mutex_);
  return std::move(path_);
}

bool SceneLoader::cleansingReady() const {
  std::lock_guard lock(mutex_);
  return cleansing_ != nullptr;
}

std::unique_ptr<SceneHandover> SceneLoader::takeCleansing() {
  std::lock_guard lock(mutex_);
  return std::move(cleansing_);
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
