#pragma once
// The viewer's scene opener on its own thread: the one opener's stages (io/scene/scene_source.h) run one
// by one on one Scene, with the render worker's classification between them, so the window keeps
// drawing and the first image appears before the path is found:
//   read -> look -> classification (a RenderWorker) -> camera          handed over: the scene (takeScene)
//   -> cleansing (and a worker for the cleansed volume)                 handed over: takeCleansing
//   -> path -> trim (on the rendered volume's cells)                    handed over: takePath
// Each handover is the Scene as far as the stages got. The old volume stays usable until the new one is
// ready and stays loaded when loading fails.
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "io/scene/scene_source.h"
#include "ui/render_worker.h"
#include "ui/viewer_scene.h"

namespace corridor::ui {

// The stages and their share of the overall fraction.
struct LoadProgressState {
  std::string stage;    // "reading", "classifying", "cleansing", "centerline"
  double fraction = 0;  // overall, 0..1
  std::string known;    // what is known about the scan so far (format, size, spacing, series); may be empty
};

// One handover of the loader: the scene after a stage, the render worker classified for it (the scene's
// volume after the camera stage; the cleansed volume after cleansing, when there was tagged fluid;
// none after the path), and what to tell the reader.
struct SceneHandover {
  ViewerScene scene;
  std::unique_ptr<RenderWorker> worker;
  bool pathPending = false;        // after the camera stage: the path stage follows (takePath)
  std::string summary;             // one line: what was loaded, sizes, times; or the cleansing; or the path
  std::vector<std::string> notes;  // reader's notes, why there is no path, what a later stage changed
  double classifyS = 0;            // after the camera stage: the worker's classification, seconds
};

// Thrown from a progress report when the load is cancelled (the loader thread stops there).
struct LoadCancelled {};

// The job on its own thread. The UI polls progress() every frame; echo (may be empty) also gets every
// progress report, on the loading thread.
class SceneLoader {
 public:
  SceneLoader(SceneRequest request, std::function<void(const LoadProgressState&)> echo = {});
  ~SceneLoader();  // cancels and joins
  SceneLoader(const SceneLoader&) = delete;
  SceneLoader& operator=(const SceneLoader&) = delete;

  const std::string& path() const { return request_.volumePath; }
  const SceneRequest& request() const { return request_; }
  LoadProgressState progress() const;
  bool finished() const { return finished_; }
  // The scene after the camera stage can be taken (before or after finished()); once.
  bool sceneReady() const;
  // That scene, or null (not ready yet, taken already, or failed: error() set after finished()).
  std::unique_ptr<SceneHandover> takeScene();
  // After finished(): the scene after the path and trim stages, of a scene handed over with
  // pathPending; once.
  std::unique_ptr<SceneHandover> takePath();
  // The scene after the cleansing stage, once it is done (before the path); once.
  bool cleansingReady() const;
  std::unique_ptr<SceneHandover> takeCleansing();
  std::string error() const;
  double elapsedS() const;  // since the loader started (until finished)

 private:
  SceneRequest request_;
  std::function<void(const LoadProgressState&)> echo_;
  mutable std::mutex mutex_;
  LoadProgressState progress_;
  std::unique_ptr<SceneHandover> scene_, cleansing_, path_;
  bool sceneReady_ = false;
  std::string error_;
  std::atomic<bool> cancel_{false}, finished_{false};
  double startS_ = 0, endS_ = 0;
  std::thread thread_;
};

}  // namespace corridor::ui
