#pragma once
// The viewer without a window: input handling, navigation and autopilot, Auto-mode timing, the ImGui
// panel, and the requests it hands the render worker. The GLFW window and the OSMesa screenshots both
// drive this one class and then draw what it says (frame_presenter), so they cannot drift apart.
// Time is passed in (seconds), so headless runs and tests are deterministic.
#include <deque>
#include <functional>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "renderer/camera.h"
#include "renderer/render_settings.h"
#include "renderer/transfer_function.h"
#include "renderer/volume.h"
#include "ui/auto_mode.h"
#include "ui/autopilot.h"
#include "ui/fly_camera.h"
#include "ui/input_events.h"
#include "ui/lumen_guard.h"
#include "ui/navigator.h"
#include "ui/reading_view.h"
#include "ui/render_worker.h"
#include "ui/scene_loader.h"
#include "ui/viewer_scene.h"

namespace corridor::ui {

struct ViewerConfig {
  ViewMode mode = ViewMode::Auto;
  double autoDelayS = 0.150;
  double renderScale = 0.5;               // render size = window size * scale ...
  int renderWidth = 0, renderHeight = 0;  // ... unless both are > 0
  RenderSettings render;                  // step, shading, threads; mode and size are set per frame
  bool showPanel = true;
  bool synchronous = false;    // wait for each requested frame (headless: deterministic images)
  bool freezeTimings = false;  // panel shows no wall-clock numbers (stable screenshot baselines)
  bool autopilotPlaying = false;
  std::string screenshotPrefix = "corridor-screenshot";
  double wallClearanceMm = LumenGuard::kDefaultClearanceMm;  // lumen guard, world mm
  // Loads started from the panel or by dropping a file: this request with the new path (lens,
  // clearance; preset and path file left to the automatic choice unless set here).
  SceneLoadRequest loadDefaults;
  std::function<void(const LoadProgressState&)> loadEcho;  // e.g. terminal progress; loading thread
  std::function<void(const std::string& line)> loadFinished;  // summary or error line; UI thread
  // The reading layout (ui/reading_view.h): slices beside the 3-D view, picking, findings, coverage.
  bool reading = false;
  ReadingOptions readingOptions;
};

// UI frame-rate and latency numbers gathered during a run (view --report).
struct ViewerReport {
  std::vector<double> flyingFrameS;     // UI frame durations while the camera moved
  std::vector<double> exactBusyFrameS;  // UI frame durations while an exact frame was being cast
  std::vector<double> stopToExactS;     // camera stopped -> complete exact frame of that view on screen
  std::vector<double> exactRenderMs, previewRenderMs;
  std::vector<double> loadingFrameS;  // UI frame durations while a scan was loading
  // On the UI clock of frame(nowS): when each loaded scene was swapped in, and when its first image
  // reached the screen; with the loader's own time for reading, centerline and classification.
  std::vector<double> sceneReadyAtS, firstImageAtS, loaderS;
  std::string summary() const;
};

class ViewerApp {
 public:
  ViewerApp(ViewerScene scene, ViewerConfig config);
  ~ViewerApp();
  ViewerApp(const ViewerApp&) = delete;
  ViewerApp& operator=(const ViewerApp&) = delete;

  // Queued and applied at the start of the next frame(); a button or key that changes twice is split
  // across frames so ImGui (which polls state) sees every click.
  void pushEvent(const InputEvent& event) { queued_.push_back(event); }
  // One UI frame at nowS: applies input, flies, builds the panel (ImGui::NewFrame .. ImGui::Render)
  // and submits the frame request. windowW/H are the framebuffer size in pixels.
  void frame(double nowS, int windowW, int windowH);

  // The finished render to show (image null before the first one).
  const FinishedFrame& shown() const { return shown_; }
  // Whether the presenter draws ImGui's output of the last frame() over the image (the panel, and
  // the slice views of the reading layout).
  bool panelVisible() const { return config_.showPanel || (reading_ && reading_->slicesVisible()); }
  // Where the presenter letterboxes the image (window pixels, top-left origin): the whole window, or
  // the 3-D view of the reading layout; and the slice images the ImGui windows draw.
  const WindowRect& viewArea() const { return viewArea_; }
  const std::vector<OverlayTexture>* overlayTextures() const { return reading_ ? &reading_->textures() : nullptr; }
  const ReadingView* reading() const { return reading_.get(); }
  ReadingView* reading() { return reading_.get(); }
  bool quitRequested() const { return reading_ && reading_->quitRequested(); }
  // Screenshot button: true once per click; withPanel says whether to grab the composed window.
  bool takeScreenshotRequest(bool& withPanel);
  std::string nextScreenshotPath();
  void setStatus(const std::string& text) { status_ = text; }
  const std::string& status() const { return status_; }

  // Opens another scan off the UI thread (progress in the panel and the overlay). The current scene
  // stays on screen and flyable until the new one is ready; when loading fails, its one-line error
  // goes to the panel and the current scene stays. A load already running is cancelled first.
  void startLoading(SceneLoadRequest request);
  void requestLoad(const std::string& path);  // config.loadDefaults with this path
  bool loading() const { return loader_ != nullptr; }
  LoadProgressState loadProgress() const;
  const std::string& lastLoadError() const { return loadError_; }
  const ViewerScene& scene() const { return scene_; }

  // For tests and the command line.
  const Pose& pose() const { return camera_.pose(); }
  ViewMode mode() const { return config_.mode; }
  const Autopilot& autopilot() const { return autopilot_; }
  const Navigator& navigator() const { return navigator_; }
  const ViewerReport& report() const { return report_; }
  RenderWorker& worker() { return *worker_; }
  FrameRequest currentRequest(double nowS, int windowW, int windowH) const;
  // The image on screen is the final one for the current view: it matches the request at nowS and,
  // in Auto mode, is the exact frame.
  bool settled(double nowS) const;

 private:
  void applyInput();
  void pollLoader(double nowS);
  void adoptScene(LoadedScene loaded, double nowS);
  void drawVolumeSection();
  void drawLoadState();
  void handleEvent(const InputEvent& e);
  void handleViewerKey(int key);
  void drawPanel();
  void drawModeOverlay(int windowW, int windowH);
  // Camera and lens at scene_.startCamera, the autopilot at the nearest point of the path.
  void placeAtSceneStart();
  // Puts frame on screen under the next serial.
  void show(FinishedFrame frame);
  void goHome();
  void jumpToArc(double s);
  TransferFunction currentTf() const;
  float panelWidth() const;
  ReadingFrame readingFrame(double nowS) const;

  ViewerScene scene_;
  ViewerConfig config_;
  std::unique_ptr<RenderWorker> worker_;  // null until the first scene is loaded
  std::unique_ptr<SceneLoader> loader_;   // the load in progress, if any
  bool loadedSceneAutopilot_ = false;     // the scene being loaded flies its centerline at once
  std::string loadError_;
  char loadPathInput_[1024] = {};
  FlyCamera camera_;
  Camera lens_;
  Navigator navigator_;
  Autopilot autopilot_;
  AutoModeSwitch autoSwitch_;
  LumenGuard guard_;
  std::shared_ptr<const CellGrid> guardCells_;
  std::deque<InputEvent> queued_;
  FinishedFrame shown_;  // its serial counts frames shown (across render workers), for the presenter
  uint64_t workerSerial_ = 0;
  bool awaitingFirstImage_ = false;
  std::optional<FrameRequest> lastLook_;  // last request with its mode ignored: detects changes for Auto
  ViewerReport report_;

  int tfChoice_ = 0;  // 0 scene, 1 colonoscopy, 2 bronchoscopy
  float tfShiftHu_ = 0;
  double lastNowS_ = -1;
  bool steeredLastFrame_ = false;
  bool awaitingExactAfterStop_ = false;
  bool screenshotRequested_ = false, screenshotWithPanel_ = true;
  int screenshotCount_ = 0;
  std::string status_;
  std::deque<float> frameMsHistory_;
  double fpsAccumS_ = 0, fps_ = 0;
  int fpsFrames_ = 0;
  double lastPreviewMs_ = 0, lastExactMs_ = 0;
  int windowW_ = 0, windowH_ = 0;
  std::unique_ptr<ReadingView> reading_;  // config_.reading
  WindowRect viewArea_;                   // of the 3-D image in the window
};

}  // namespace corridor::ui
