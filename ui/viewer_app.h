#pragma once
// The viewer without a window: the frame loop and its state (navigation and autopilot, Auto-mode
// timing, the frame budget, the requests it hands the render worker). Input routing is in
// ui/input_routing, the ImGui panel in ui/viewer_panel.cpp, what the reading layout is handed and the
// view settings a session keeps in ui/viewer_reading_link.cpp; the report (ui/viewer_report) is written
// by ui/viewer_report_recorder. The GLFW window and the OSMesa screenshots both drive this one class and
// then draw what it says (frame_presenter), so they cannot drift apart. Time is passed in (seconds), so
// headless runs and tests are deterministic.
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
#include "ui/flight_quality.h"
#include "ui/flight_rates.h"
#include "ui/fly_camera.h"
#include "ui/frame_budget.h"
#include "ui/input_events.h"
#include "ui/input_routing.h"
#include "ui/lumen_guard.h"
#include "ui/navigator.h"
#include "ui/reading_view.h"
#include "ui/render_worker.h"
#include "ui/scene_loader.h"
#include "ui/viewer_report.h"
#include "ui/viewer_report_recorder.h"
#include "ui/viewer_scene.h"

namespace corridor::ui {

struct ViewerConfig {
  ViewMode mode = ViewMode::Auto;
  // Stillness before the still frame is cast (AutoModeSwitch's default, the viewer's only one).
  double autoDelayS = AutoModeSwitch().delayS;
  double renderScale = 1.0;               // still frame size = window size * scale ...
  int renderWidth = 0, renderHeight = 0;  // ... unless both are > 0
  // Flight frames: this share of the still's width and height when > 0; 0: the frame budget chooses
  // it per frame to hold budget.targetPicturesPerS.
  double movingScale = 0;
  // Preview flight frames refined (renderer/refined_frame.h) with this colour threshold; 0: cast in full.
  int flightRefineThreshold = 0;
  FrameBudgetSettings budget;
  RenderSettings render;  // step, shading, threads; mode and size are set per frame
  bool showPanel = true;
  bool synchronous = false;  // wait for each requested frame (headless: deterministic images)
  // The worker renders the next flight picture while the window draws the last one, at the camera
  // carried on from the newest request (RenderWorker::setFlightPrediction); never when synchronous.
  // Off by default: at load 10-13 on 2 cores it showed fewer pictures per second than without it
  // (docs/viewer.md); --flight-prediction turns it on.
  bool predictFlight = false;
  // The window draws the panel from a cached texture while flying (panelCacheable).
  bool cachePanel = true;
  // A progressive still's new tiles reach the window at most once per this interval (a complete frame
  // at once): each 1024x1024 present costs llvmpipe 10-16 ms of CPU that the still's tiles, being cast
  // on the same cores, wait for.
  double stillTilePresentIntervalS = 0.25;
  bool freezeTimings = false;  // panel shows no wall-clock numbers (stable screenshot baselines)
  bool autopilotPlaying = false;
  int progressiveTileLimitForTests = 0;  // see RenderWorker::setProgressiveTileLimitForTests
  std::string screenshotPrefix = "corridor-screenshot";
  // > 0: keep an evenly spread sample of about this many flight pictures as shown (flightPictures()),
  // to score against exact frames after the run (corridor view --report: flying.psnr_db_median).
  int flightPictureSample = 0;
  double wallClearanceMm = LumenGuard::kDefaultClearanceMm;  // lumen guard, world mm
  // Loads started from the panel or by dropping a file: this request with the new path (lens,
  // clearance; preset and path file left to the automatic choice unless set here).
  SceneRequest loadDefaults;
  std::function<void(const LoadProgressState&)> loadEcho;     // e.g. terminal progress; loading thread
  std::function<void(const std::string& line)> loadFinished;  // summary or error line; UI thread
  // The reading layout (ui/reading_view.h): slices beside the 3-D view, picking, findings, coverage.
  bool reading = false;
  ReadingOptions readingOptions;
};

class ViewerApp {
 public:
  ViewerApp(ViewerScene scene, ViewerConfig config);
  ~ViewerApp();
  ViewerApp(const ViewerApp&) = delete;
  ViewerApp& operator=(const ViewerApp&) = delete;

  // Camera motion (keys, autopilot) per frame covers at most this much time (see frame()).
  static constexpr double kMaxMotionStepS = 0.1;
  // Queued and applied at the start of the next frame(); a button or key that changes twice is split
  // across frames so ImGui (which polls state) sees every click.
  void pushEvent(const InputEvent& event) { input_.push(event); }
  // One UI frame at nowS: steps (input, the loader, the camera's motion), builds the panel
  // (ImGui::NewFrame .. ImGui::Render), submits the frame request and decides what to present.
  // windowW/H are the framebuffer size in pixels.
  void frame(double nowS, int windowW, int windowH);

  // The finished render to show (image null before the first one).
  const FinishedFrame& shown() const { return shown_; }
  // Whether the presenter draws ImGui's output of the last frame() over the image (the panel, and
  // the slice views of the reading layout).
  bool panelVisible() const { return config_.showPanel || (reading_ && reading_->slicesVisible()); }
  // Where the presenter letterboxes the image (window pixels, top-left origin): the whole window, or
  // the 3-D view of the reading layout; and the slice images the ImGui windows draw.
  const WindowRect& viewArea() const { return viewArea_; }
  const std::vector<OverlayTexture>* overlayTextures() const {
    return reading_ ? &reading_->textures() : nullptr;
  }
  const ReadingView* reading() const { return reading_.get(); }
  ReadingView* reading() { return reading_.get(); }
  bool quitRequested() const { return closeRequested_ || (reading_ && reading_->quitRequested()); }
  // The window's close button: asks as Ctrl+Q does when work is unsaved (canAsk), else writes the
  // autosave first (ReadingView::requestClose). Without the reading layout it quits at once.
  void requestClose(bool canAsk);
  // A reason the run cannot go on (a session of another scan, headless): one line, else "".
  std::string fatalError() const { return reading_ ? reading_->fatalError() : std::string(); }
  // The progressive still's tiles collected this frame, and whether to draw them over shown().
  const TileUpdate& tiles() const { return tiles_; }
  bool showTiles() const { return showTiles_; }
  // shown() is a reduced flight frame: upsample it smoothly.
  bool smoothUpsampling() const {
    return shown_.image && shown_.request.moving && shown_.request.scale < 1.0;
  }
  // Where the presenter places shown(): as the still of the current view when it is a reduced flight
  // frame (FramePresenter::Screen::placeW/H), else 0 x 0 (its own size).
  void shownPlacement(int& w, int& h) const;
  // Whether the next frame() would draw anything new: input is queued or held, the camera flies, a
  // render or a load is in progress, or Auto mode's still frame is due. The window loop sleeps
  // otherwise (until an event, a wake-up from the render worker, or the timeout).
  bool wantsRedraw(double nowS) const;
  // How long the window may sleep at nowS when wantsRedraw is false: while a load or a still is in
  // progress, until 0.1 s after the last frame (the loading bar, the still's tiles at 10 Hz: a
  // fresh 0.1 s after an early wake-up would leave up to 0.2 s between frames), else 0.5 s.
  double idleTimeoutS(double nowS) const;
  // Called from the render worker's thread whenever a frame or tile finishes (e.g. glfwPostEmptyEvent).
  void setWake(std::function<void()> wake);
  // After frame(): whether the window needs to draw and swap (something on screen changed, or the
  // panel is due a refresh). Whoever draws calls notePresented afterwards (the drawn tiles are then
  // dropped from tiles()); offscreen runs draw every frame.
  bool presentDue() const { return presentDue_; }
  // While flying or casting a still (no reading layout) the window may draw the panel from a cached texture
  // that is redrawn only when panelSerial changes: at 4 Hz, on input and when the window's size changes
  // (FramePresenter::Screen::cachePanel).
  bool panelCacheable() const { return panelCacheable_; }
  uint64_t panelSerial() const { return panelSerial_; }
  // drawMs, drawCpuMs: the draw and swap's wall time and the UI thread's CPU time over it, when
  // measured (the report's flying.present_ms, present_cpu_ms).
  void notePresented(double nowS, int windowW, int windowH, double drawMs = -1, double drawCpuMs = -1);
  // Screenshot button: true once per click; withPanel says whether to grab the composed window.
  bool takeScreenshotRequest(bool& withPanel);
  std::string nextScreenshotPath();
  void setStatus(const std::string& text) { status_ = text; }
  const std::string& status() const { return status_; }

  // Opens another scan off the UI thread (progress in the panel and the overlay). The current scene
  // stays on screen and flyable until the new one is ready; when loading fails, its one-line error
  // goes to the panel and the current scene stays. A load already running is cancelled first.
  void startLoading(SceneRequest request);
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
  const ViewerReport& report() const { return recorder_.report(); }
  ViewerReport& report() { return recorder_.report(); }
  // The sample of flight pictures shown while flying (config.flightPictureSample).
  const FlightPictureSample& flightPictures() const { return flightSample_; }
  RenderWorker& worker() { return *worker_; }
  FrameRequest currentRequest(double nowS, int windowW, int windowH) const;
  // The image on screen is the final one for the current view: it matches the request at nowS and,
  // in Auto mode, is the exact frame.
  bool settled(double nowS) const;
  // The still frame for the current view, whatever the phase.
  FrameRequest stillRequest(int windowW, int windowH) const;

 private:
  // A UI frame's time and what the input and the window did since the frame before.
  struct FrameTick {
    double nowS = 0, dt = 0;
    bool inputThisFrame = false;  // input in this frame or the few after it (ImGui shows it late)
    bool resized = false;         // since the last present
    bool steering = false;        // the user steers (keys or mouse) at the frame's start
  };
  // What submit() asked of the render worker and got back.
  struct FrameSent {
    FrameRequest request;
    bool moved = false;   // the image's look changed in this frame
    bool flying = false;  // Auto's stillness delay is not over
    bool newTiles = false, newFrame = false;
  };
  // The frame's four stages. step: the clock, input, the loader, the camera's motion (moveCamera);
  // buildUi: the panel and the overlays; submit: Auto's phase, the request to the worker and the
  // finished frame it returns; present: the tiles, the panel cache and whether the window draws.
  FrameTick step(double nowS, int windowW, int windowH);
  void moveCamera(FrameTick& tick);
  void buildUi(const FrameTick& tick);
  FrameSent submit(const FrameTick& tick);
  void present(const FrameTick& tick, const FrameSent& sent);
  // Whether ImGui's output is due on screen (castingStill: a still's tiles are being cast).
  bool uiPresentDue(const FrameTick& tick, bool castingStill) const;
  // The view settings as a reading session records them, and their restore (viewer_reading_link.cpp,
  // with readingFrame).
  ViewerPanelSettings panelSettings() const;
  void applyPanelSettings(const ViewerPanelSettings& restored);
  void pollLoader(double nowS);
  void adoptScene(SceneHandover loaded, double nowS);
  void adoptPath(SceneHandover loaded);
  // Electronic cleansing from the loader: with tagging, the cleansed volume is shown from now on.
  void adoptCleansing(SceneHandover loaded);
  // U and the panel's switch: the cleansed volume or the unsubtracted scan (when there is tagging).
  void toggleCleansing();
  // A centerline from the reading tools (a gas segment): the autopilot's path from now on.
  void flyReadingPath(PathChange change);
  void handleViewerKey(int key);
  // The panel and the on-screen label (viewer_panel.cpp).
  void drawPanel();
  void drawVolumeSection();
  void drawLoadState();
  void drawModeOverlay(int windowW, int windowH);
  std::string onScreenLabel() const;
  // A new picture is on screen: the report, the panel's render times, the frame budget, the flight sample.
  void notePictureShown(double nowS, bool flying);
  void adoptWorker(std::unique_ptr<RenderWorker> worker);
  // Camera and lens at scene_.startCamera, the autopilot at the nearest point of the path.
  void placeAtSceneStart();
  // The autopilot on scene_'s path (and its gaps) from now on, with the same settings; not playing,
  // at the path's start.
  void rebuildAutopilot();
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
  // Electronic cleansing: the worker and volume not on screen (the unsubtracted scan while the
  // cleansed one is shown, or the other way round); null without tagging.
  std::unique_ptr<RenderWorker> otherWorker_;
  std::shared_ptr<const Volume> otherVolume_;
  CleansingReport cleansing_;
  std::string cleansingLine_;  // the loader's one line, for the panel; empty before cleansing ran
  bool showingCleansed_ = false;
  std::unique_ptr<SceneLoader> loader_;  // the load in progress, if any
  bool loadedSceneAutopilot_ = false;    // the scene being loaded flies its centerline at once
  bool loaderSceneAdopted_ = false;
  Pose adoptedPose_;  // the camera when the loader's scene came in (has anyone flown since?)       // the
                      // loader's scene is on screen; its centerline may follow
  std::string loadError_;
  std::string loadStage_;  // the loader's stage, and when (UI clock) it began
  double loadStageStartS_ = 0;
  char loadPathInput_[1024] = {};
  FlyCamera camera_;
  Camera lens_;
  Navigator navigator_;
  Autopilot autopilot_;
  AutoModeSwitch autoSwitch_;
  FrameBudget budget_;
  TileUpdate tiles_;
  bool showTiles_ = false;
  bool stillPhase_ = false;
  std::function<void()> wake_;
  int framesAfterInput_ = 0;
  bool settledLastFrame_ = false;
  bool presentDue_ = true, showTilesBefore_ = false, lastFlying_ = false;
  double lastPresentS_ = -1;
  bool stillTilesPresented_ = false;  // some of the still's tiles were presented
  bool panelCacheable_ = false;
  uint64_t panelSerial_ = 0;
  // drawDataHash of this frame's ImGui output, of the one last presented and of the cached panel's.
  uint64_t uiHash_ = 0, presentedUiHash_ = 0, panelUiHash_ = 0;
  double panelDrawnS_ = -1;  // UI clock: the panel serial last changed
  FlightRates flightRates_;  // the camera's rates of change for the worker's flight prediction
  int presentedW_ = 0, presentedH_ = 0;
  struct LastRender {
    double ms = 0;
    int width = 0, height = 0;
  };
  LastRender lastRender_[4];  // by RenderMode
  LumenGuard guard_;
  std::shared_ptr<const CellGrid> guardCells_;
  InputRouter input_;
  FinishedFrame shown_;  // its serial counts frames shown (across render workers), for the presenter
  uint64_t workerSerial_ = 0;
  std::optional<FrameRequest> lastLook_;  // last request with its mode ignored: detects changes for Auto
  ViewerReportRecorder recorder_;
  FlightPictureSample flightSample_;

  int tfChoice_ = 0;  // 0 scene, 1 colonoscopy, 2 bronchoscopy
  float tfShiftHu_ = 0;
  double lastNowS_ = -1;
  bool steeredLastFrame_ = false;
  bool screenshotRequested_ = false, screenshotWithPanel_ = true;
  int screenshotCount_ = 0;
  std::string status_;
  std::deque<float> frameMsHistory_;
  double fpsAccumS_ = 0, fps_ = 0;
  int fpsFrames_ = 0;
  int windowW_ = 0, windowH_ = 0;
  std::unique_ptr<ReadingView> reading_;  // config_.reading
  bool closeRequested_ = false;           // requestClose without the reading layout
  WindowRect viewArea_;                   // of the 3-D image in the window
};

}  // namespace corridor::ui
