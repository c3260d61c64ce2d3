#pragma once
// Opening a scan for the viewer off the UI thread: read the volume (io/loadVolume), find its lumen
// centerline when no path file is given (io/findLumenCenterline, automatic seed), choose the
// transfer function, and build the render worker (classification) for it. The window keeps drawing
// meanwhile and swaps the finished scene in at once, so the old volume stays usable until then and
// stays loaded when the new one fails.
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "io/lumen_centerline.h"
#include "renderer/camera.h"
#include "ui/lumen_guard.h"
#include "ui/render_worker.h"
#include "ui/viewer_scene.h"

namespace corridor::ui {

struct SceneLoadRequest {
  std::string volumePath;  // DICOM directory or volume file (see io/volume_io.h)
  std::string seriesUid;   // DICOM: series to load; empty: the largest
  std::string tfPath;      // transfer-function file; empty: a preset
  std::string preset;      // "colon" | "bronchus"; empty: chosen by choosePreset()
  std::string pathFile;    // centerline file (world mm); empty: computed with an automatic seed
  Camera lens;             // projection and field of view of the start camera
  std::optional<Camera> startCamera;  // user's --camera/--look; none: at the start of the centerline
  // The autopilot path is trimmed to where the camera keeps this clearance.
  double wallClearanceMm = LumenGuard::kDefaultClearanceMm;
};

// The stages and their share of the overall fraction.
struct LoadProgressState {
  std::string stage;  // "reading", "centerline", "classifying"
  double fraction = 0;  // overall, 0..1
};

struct LoadedScene {
  ViewerScene scene;
  std::unique_ptr<RenderWorker> worker;  // classified for scene.tf, ready to render
  std::vector<std::string> notes;        // from the loader; why there is no centerline
  double readS = 0, centerlineS = 0, classifyS = 0;  // wall-clock seconds per stage
  std::string summary;                   // one line: what was loaded, size, times
};

// Which preset a scan gets when the user chose none. The airway rule: a lumen whose centerline ends
// within 5 mm of the superior face of the scan (largest world z; +z is superior in both DICOM LPS
// and NIfTI RAS) is the trachea leaving the chest toward the neck, so "bronchus"; a colon is closed
// inside the abdomen, so everything else is "colon". `why` gets one line for the panel.
std::string choosePreset(const Volume& volume, const std::vector<glm::dvec3>& path, std::string* why = nullptr);

// The autopilot flies only where the camera keeps its wall clearance: a computed centerline loses the
// ends whose distance to the lumen wall (the centerline's own distance transform, true mm) is below
// clearanceMm, e.g. a bronchus tip narrower than that, so a flight ends looking down the lumen rather
// than into its end wall; any path then loses the ends that lie outside the space cells of the
// classification (a path file drawn for another threshold). Both return the path unchanged when
// fewer than 2 points would remain.
std::vector<glm::dvec3> trimToWallDistance(const Centerline& centerline, double clearanceMm);
std::vector<glm::dvec3> trimToFreeSpace(const std::vector<glm::dvec3>& path, const LumenGuard& guard);

// The whole job on the calling thread. progress may be empty; `cancel` (may be null) stops it at the
// next progress report by throwing LoadCancelled. Other failures throw std::runtime_error with one
// line naming the file and the problem.
struct LoadCancelled {};
LoadedScene loadViewerScene(const SceneLoadRequest& request,
                            const std::function<void(const LoadProgressState&)>& progress = {},
                            const std::atomic<bool>* cancel = nullptr);

// loadViewerScene on its own thread. The UI polls progress() every frame and takes the result once
// finished(). echo (may be empty) also gets every progress report, on the loading thread.
class SceneLoader {
 public:
  SceneLoader(SceneLoadRequest request, std::function<void(const LoadProgressState&)> echo = {});
  ~SceneLoader();  // cancels and joins
  SceneLoader(const SceneLoader&) = delete;
  SceneLoader& operator=(const SceneLoader&) = delete;

  const std::string& path() const { return request_.volumePath; }
  LoadProgressState progress() const;
  bool finished() const { return finished_; }
  // After finished(): the scene, or null with error() set. The scene can be taken once.
  std::unique_ptr<LoadedScene> takeScene();
  std::string error() const;
  double elapsedS() const;  // since the loader started (until finished)

 private:
  SceneLoadRequest request_;
  std::function<void(const LoadProgressState&)> echo_;
  mutable std::mutex mutex_;
  LoadProgressState progress_;
  std::unique_ptr<LoadedScene> scene_;
  std::string error_;
  std::atomic<bool> cancel_{false}, finished_{false};
  double startS_ = 0, endS_ = 0;
  std::thread thread_;
};

}  // namespace corridor::ui
