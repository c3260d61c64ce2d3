#include "ui/viewer_app.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ui/draw_data_hash.h"

namespace corridor::ui {

ViewerApp::ViewerApp(ViewerScene scene, ViewerConfig config)
    : scene_(std::move(scene)),
      config_(std::move(config)),
      autopilot_(CenterlinePath(scene_.path, scene_.pathGaps)),
      flightSample_(config_.flightPictureSample) {
  if (scene_.volume) adoptWorker(std::make_unique<RenderWorker>(scene_.volume, scene_.tf));
  if (scene_.volume) recorder_.noteVolumeRead(0.0);  // there before the window opened
  autoSwitch_.delayS = config_.autoDelayS;
  budget_.settings = config_.budget;
  placeAtSceneStart();
  autopilot_.setPlaying(config_.autopilotPlaying);
  if (config_.reading) {
    ReadingOptions reading = config_.readingOptions;
    reading.synchronous = reading.synchronous || config_.synchronous;
    reading_ = std::make_unique<ReadingView>(reading);
  }

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini: every run (and every screenshot) starts from the same layout
  ImGui::StyleColorsDark();
  InputRouter::mapImGuiKeys();
}

ViewerApp::~ViewerApp() {
  ImGui::DestroyContext();
}

bool ViewerApp::takeScreenshotRequest(bool& withPanel) {
  if (!screenshotRequested_) return false;
  screenshotRequested_ = false;
  withPanel = screenshotWithPanel_;
  return true;
}

std::string ViewerApp::nextScreenshotPath() {
  return config_.screenshotPrefix + "-" + std::to_string(++screenshotCount_) + ".png";
}

float ViewerApp::panelWidth() const {
  return config_.showPanel ? std::min(270.0f, float(windowW_) * 0.6f) : 0.0f;
}

TransferFunction ViewerApp::currentTf() const {
  TransferFunction base = tfChoice_ == 1   ? TransferFunction::colonoscopyPreset()
                          : tfChoice_ == 2 ? TransferFunction::bronchoscopyPreset()
                                           : scene_.tf;
  return tfShiftHu_ != 0 ? base.shifted(tfShiftHu_) : base;
}

FrameRequest ViewerApp::stillRequest(int windowW, int windowH) const {
  FrameRequest r;
  r.camera = camera_.toCamera(lens_);
  r.settings = config_.render;
  if (config_.renderWidth > 0 && config_.renderHeight > 0) {
    r.settings.width = config_.renderWidth;
    r.settings.height = config_.renderHeight;
  } else {
    r.settings.width = std::max(16, int(std::lround(windowW * config_.renderScale)));
    r.settings.height = std::max(16, int(std::lround(windowH * config_.renderScale)));
  }
  r.settings.mode = AutoModeSwitch::stillMode(config_.mode);
  r.tf = currentTf();
  r.progressive = r.settings.mode != RenderMode::Preview;
  return r;
}

FrameRequest ViewerApp::currentRequest(double nowS, int windowW, int windowH) const {
  FrameRequest r = stillRequest(windowW, windowH);
  if (autoSwitch_.stillEnough(nowS)) return r;
  // Flying: a reduced frame of the chosen mode (Auto: the preview), sized by the frame budget.
  double scale = config_.movingScale > 0 ? std::min(1.0, config_.movingScale) : budget_.scale();
  r.settings.mode = autoSwitch_.modeFor(config_.mode, nowS);
  r.settings.width = std::max(16, int(std::lround(r.settings.width * scale)));
  r.settings.height = std::max(16, int(std::lround(r.settings.height * scale)));
  r.moving = true;
  r.progressive = false;
  r.scale = scale;
  if (r.settings.mode == RenderMode::Preview) r.refineThreshold = config_.flightRefineThreshold;
  if (config_.flightRefineThreshold == 0) applyFlightChoice(r, budget_.choice(), config_.budget);
  return r;
}

bool ViewerApp::settled(double nowS) const {
  if (!shown_.image || (loader_ && !loaderSceneAdopted_)) return false;
  // The reading view has changes for the next frame, or the 3-D view's area changed since this one.
  if (reading_) {
    const WindowRect area = reading_->viewArea(windowW_, windowH_, panelWidth());
    if (reading_->changesPending() || area.x != viewArea_.x || area.y != viewArea_.y ||
        area.width != viewArea_.width || area.height != viewArea_.height)
      return false;
  }
  if (!autoSwitch_.stillEnough(nowS)) return false;
  FrameRequest now = currentRequest(nowS, viewArea_.width, viewArea_.height);
  return !shown_.request.moving && shown_.request.sameImageAs(now);
}

bool ViewerApp::wantsRedraw(double nowS) const {
  if (input_.pending() || framesAfterInput_ > 0) return true;
  if (loader_ && nowS - lastNowS_ >= 0.1) return true;  // the loading bar moves at 10 Hz
  if (navigator_.steering() || autopilot_.playing()) return true;
  if (reading_ && reading_->segmentWorkRunning() && nowS - lastNowS_ >= 0.1) return true;  // its result
  if (!worker_) return false;
  if (worker_->latest().serial != workerSerial_) return true;
  if (!autoSwitch_.stillEnough(nowS)) return true;  // the still is due when the delay is over
  // A still being cast: the worker wakes the loop when it is complete; its tiles are picked up 10 times
  // a second (idleTimeoutS), so the loop does not spin while the cores cast it.
  if (worker_->progress().busy) return nowS - lastNowS_ >= 0.1;
  return !settled(nowS);
}

double ViewerApp::idleTimeoutS(double nowS) const {
  const bool readingWork = reading_ && reading_->segmentWorkRunning();
  if (!(loader_ || readingWork || (worker_ && worker_->progress().busy))) return 0.5;
  return std::clamp(lastNowS_ + 0.1 - nowS, 0.001, 0.1);
}

void ViewerApp::notePresented(double nowS, int windowW, int windowH, double drawMs, double drawCpuMs) {
  tiles_.tiles.clear();  // uploaded into the tile sheet texture
  lastPresentS_ = nowS;
  presentedUiHash_ = uiHash_;
  presentedW_ = windowW;
  presentedH_ = windowH;
  recorder_.notePresented(lastFlying_, stillPhase_, drawMs, drawCpuMs);
}

void ViewerApp::shownPlacement(int& w, int& h) const {
  w = h = 0;
  if (!smoothUpsampling()) return;
  const FrameRequest still = stillRequest(viewArea_.width, viewArea_.height);
  w = still.settings.width;
  h = still.settings.height;
}

void ViewerApp::setWake(std::function<void()> wake) {
  wake_ = std::move(wake);
  if (worker_) worker_->setOnChange(wake_);
}

void ViewerApp::adoptWorker(std::unique_ptr<RenderWorker> worker) {
  worker_ = std::move(worker);
  if (!worker_) return;
  worker_->setProgressiveTileLimitForTests(config_.progressiveTileLimitForTests);
  worker_->setFlightPrediction(config_.predictFlight && !config_.synchronous);
  worker_->setOnChange(wake_);
  tiles_ = TileUpdate{};
}

void ViewerApp::handleViewerKey(int key) {
  if (key == keys::Space) {
    if (!autopilot_.playing()) autopilot_.resumeFrom(camera_.pose().position);
    autopilot_.togglePlaying();
  } else if (key == keys::Home) {
    goHome();
  } else if (key == 'B') {
    autopilot_.setDirection(-autopilot_.direction());
  } else if (key == keys::Tab) {
    config_.showPanel = !config_.showPanel;
  } else if (key == 'U') {
    toggleCleansing();
  }
}

void ViewerApp::adoptCleansing(SceneHandover loaded) {
  cleansing_ = loaded.scene.cleansing;
  cleansingLine_ = loaded.summary;
  char took[48];
  std::snprintf(took, sizeof took, " in %.1f s", loaded.scene.cleansingS);
  status_ += "\n" + loaded.summary + (cleansing_.detected ? took : "");
  if (config_.loadFinished) config_.loadFinished(loaded.summary + (cleansing_.detected ? took : ""));
  if (!loaded.scene.cleansed || !loaded.worker || !worker_) return;
  otherWorker_ = std::move(worker_);
  otherVolume_ = scene_.volume;
  scene_.unsubtracted = loaded.scene.unsubtracted;
  scene_.cleansedMask = loaded.scene.cleansedMask;
  scene_.cleansed = loaded.scene.cleansed;
  scene_.volume = loaded.scene.cleansed;
  adoptWorker(std::move(loaded.worker));
  showingCleansed_ = true;
  workerSerial_ = worker_->latest().serial;
  lastLook_.reset();
  recorder_.forgetStop();
}

void ViewerApp::toggleCleansing() {
  if (!otherWorker_ || !worker_) return;
  std::unique_ptr<RenderWorker> shown = std::move(otherWorker_);
  otherWorker_ = std::move(worker_);
  std::swap(scene_.volume, otherVolume_);
  adoptWorker(std::move(shown));
  showingCleansed_ = !showingCleansed_;
  workerSerial_ = worker_->latest().serial;
  lastLook_.reset();
  recorder_.forgetStop();
}

void ViewerApp::placeAtSceneStart() {
  camera_.setPose(scene_.startCamera.position, scene_.startCamera.forward, scene_.startCamera.up);
  lens_ = scene_.startCamera;
  autopilot_.setArcLength(autopilot_.path().nearestArcLength(camera_.pose().position));
}

void ViewerApp::rebuildAutopilot() {
  const AutopilotSettings settings = autopilot_.settings;
  autopilot_ = Autopilot(CenterlinePath(scene_.path, scene_.pathGaps));
  autopilot_.settings = settings;
}

void ViewerApp::goHome() {
  jumpToArc(0.0);
}

void ViewerApp::jumpToArc(double s) {
  if (autopilot_.path().empty()) {
    camera_.setPose(scene_.startCamera.position, scene_.startCamera.forward, scene_.startCamera.up);
    return;
  }
  autopilot_.setArcLength(s);
  camera_.setPose(autopilot_.poseAt(autopilot_.arcLength(), autopilot_.direction(), camera_.pose().up));
}

void ViewerApp::requestClose(bool canAsk) {
  framesAfterInput_ = 3;  // the question is drawn without waiting for other input
  if (reading_)
    reading_->requestClose(canAsk);
  else
    closeRequested_ = true;
}

void ViewerApp::frame(double nowS, int windowW, int windowH) {
  const FrameTick tick = step(nowS, windowW, windowH);
  buildUi(tick);
  if (!worker_) return;  // the first scan is still loading: only the panel and the overlay
  const FrameSent sent = submit(tick);
  present(tick, sent);
}

ViewerApp::FrameTick ViewerApp::step(double nowS, int windowW, int windowH) {
  FrameTick tick;
  tick.nowS = nowS;
  tick.dt = lastNowS_ < 0 ? 0.0 : std::max(0.0, nowS - lastNowS_);
  lastNowS_ = nowS;
  windowW_ = windowW;
  windowH_ = windowH;
  viewArea_ =
      reading_ ? reading_->viewArea(windowW, windowH, panelWidth()) : WindowRect{0, 0, windowW, windowH};
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(float(windowW), float(windowH));
  io.DeltaTime = tick.dt > 0 ? float(tick.dt) : 1.0f / 60.0f;
  // ImGui shows the effect of an event (hover, click) a frame or two later: keep drawing that long.
  if (input_.pending())
    framesAfterInput_ = 3;
  else if (framesAfterInput_ > 0)
    --framesAfterInput_;
  input_.applyFrameShare({&navigator_, reading_.get(), [this](int key) { handleViewerKey(key); },
                          [this] { requestClose(false); }});
  bool wasLoading = loader_ != nullptr;
  pollLoader(nowS);
  if (wasLoading) recorder_.noteLoadingFrame(tick.dt);
  if (tick.dt > 0) {  // UI frame rate, counted while loading too
    fpsAccumS_ += tick.dt;
    ++fpsFrames_;
    if (fpsAccumS_ >= 0.5) {
      fps_ = fpsFrames_ / fpsAccumS_;
      fpsAccumS_ = 0;
      fpsFrames_ = 0;
    }
  }
  tick.inputThisFrame = framesAfterInput_ > 0;
  tick.resized = windowW != presentedW_ || windowH != presentedH_;
  if (worker_) moveCamera(tick);
  return tick;
}

void ViewerApp::moveCamera(FrameTick& tick) {
  if (auto cells = worker_->cells(); cells != guardCells_) {
    guardCells_ = cells;
    guard_ = LumenGuard(scene_.volume, cells, config_.wallClearanceMm);
  }
  tick.steering = navigator_.steering();
  // The window loop sleeps while nothing changes, so the frame that applies a key press may come
  // seconds after the frame before it: motion takes at most kMaxMotionStepS of it, or a flight
  // would start with a jump of the whole sleep.
  const double motionDt = std::min(tick.dt, kMaxMotionStepS);
  navigator_.update(motionDt, camera_, guard_);
  if (autopilot_.playing() && !tick.steering) {
    // The user let go of the controls: the autopilot carries on from where they left the camera.
    if (steeredLastFrame_) autopilot_.resumeFrom(camera_.pose().position);
    camera_.setPose(autopilot_.update(motionDt, camera_.pose()));
  }
  steeredLastFrame_ = tick.steering;
  if (!reading_) return;
  if (std::optional<Camera> to = reading_->takeCameraMove()) {  // fly-to: a finding, a slice click
    camera_.setPose(to->position, to->forward, to->up);
    autopilot_.setPlaying(false);
    loadedSceneAutopilot_ = false;  // nor does a centerline arriving later fly it away
  }
  if (std::optional<ViewerPanelSettings> restored = reading_->takeRestoredPanel())  // --session
    applyPanelSettings(*restored);
  if (std::optional<PathChange> change = reading_->takePathChange()) flyReadingPath(std::move(*change));
}

void ViewerApp::buildUi(const FrameTick& tick) {
  ImGui::NewFrame();
  if (config_.showPanel) drawPanel();
  if (reading_ && worker_) reading_->draw(readingFrame(tick.nowS));
  drawModeOverlay(windowW_, windowH_);
  ImGui::Render();
  uiHash_ = drawDataHash(ImGui::GetDrawData());
  presentDue_ = uiPresentDue(tick, false);
}

ViewerApp::FrameSent ViewerApp::submit(const FrameTick& tick) {
  const double nowS = tick.nowS;
  // Only a motion that goes on (the autopilot, a held key or button, queued input) waits out the
  // stillness delay; once nothing can move the camera without a new event, the still is cast at once.
  // The first picture of a scene still comes from a quick reduced frame.
  bool mouseHeld = false;
  for (bool down : ImGui::GetIO().MouseDown) mouseHeld = mouseHeld || down;
  autoSwitch_.setMotionPossible(!shown_.image || input_.pendingMayChange() || navigator_.steering() ||
                                autopilot_.playing() || mouseHeld);
  // Anything that changes the image (camera, lens, transfer function, settings) restarts the stillness
  // delay; the look is the still frame's request with the mode ignored.
  FrameRequest look = stillRequest(viewArea_.width, viewArea_.height);
  look.settings.mode = RenderMode::Preview;
  FrameSent sent;
  sent.moved = !lastLook_ || !lastLook_->sameImageAs(look);
  if (sent.moved) {
    recorder_.noteLookChanged(nowS, stillPhase_, !lastLook_, autopilot_.playing() && !tick.steering);
    autoSwitch_.noteChange(nowS);
    lastLook_ = look;
  }
  sent.flying = !autoSwitch_.stillEnough(nowS);
  // A flight starts in this frame when the one before was still: its dt is the time the loop slept
  // before the input came (up to the whole still phase), not flying time.
  const bool flewBefore = lastFlying_;
  lastFlying_ = sent.flying;
  if (!sent.flying && !stillPhase_) {
    budget_.noteStopped();
    recorder_.noteStillRequested(nowS);
    stillTilesPresented_ = false;
  }
  stillPhase_ = !sent.flying;
  sent.request = currentRequest(nowS, viewArea_.width, viewArea_.height);
  flightRates_.stamp(sent.request, steadyNowS());
  WorkerProgress before = worker_->progress();
  worker_->submit(sent.request);
  if (config_.synchronous) worker_->waitIdle();
  recorder_.noteUiFrame(tick.dt, sent.flying && flewBefore, before.busy && before.mode == RenderMode::Exact,
                        settledLastFrame_);

  sent.newTiles = worker_->collectTiles(tiles_);
  FinishedFrame latest = worker_->latest();
  sent.newFrame = latest.serial != workerSerial_;
  if (sent.newFrame) {
    if (sent.flying) recorder_.noteRendered(int(latest.serial - workerSerial_));  // some may not be shown
    workerSerial_ = latest.serial;
    show(std::move(latest));
    notePictureShown(nowS, sent.flying);
  }
  return sent;
}

bool ViewerApp::uiPresentDue(const FrameTick& tick, bool castingStill) const {
  // Presenting (the GL draw and the buffer swap) costs far more CPU than a frame's logic, so the window
  // presents only what changed: a new picture or tiles (present()), and ImGui's output (the panel, the
  // label) when it differs from the one presented last, at once after input, else at most 4 Hz (the
  // loading bar 10 Hz). Input alone does not present: a key the panel does not show changes nothing.
  // While a still is being cast (castingStill), the panel's and label's changes (its tile count) wait
  // for the tiles' next present rather than adding presents of their own, and so does input the panel
  // did not take (the key that stopped the flight): its only visible effect is the label, which the
  // tiles' present brings.
  const ImGuiIO& io = ImGui::GetIO();
  const double refreshS = loader_        ? 0.1
                          : castingStill ? std::max(0.25, config_.stillTilePresentIntervalS)
                                         : 0.25;
  const bool refreshDue = lastPresentS_ < 0 || tick.nowS - lastPresentS_ >= refreshS;
  const bool inputShows =
      tick.inputThisFrame && (!castingStill || io.WantCaptureMouse || io.WantCaptureKeyboard);
  return tick.resized || lastPresentS_ < 0 || (uiHash_ != presentedUiHash_ && (inputShows || refreshDue));
}

void ViewerApp::present(const FrameTick& tick, const FrameSent& sent) {
  const double nowS = tick.nowS;
  const FrameRequest& request = sent.request;
  // The reading view redid the picture on screen (the translucency view after a pick or a toggle):
  // the same frame under a new serial, so the presenter uploads it.
  const bool restyled = reading_ && reading_->restyleShown(shown_);
  if (restyled) ++shown_.serial;
  // The tile sheet goes over the image while it belongs to the still frame of this view and that
  // frame is not on screen complete yet.
  showTiles_ = !sent.flying && tiles_.frameId != 0 && tiles_.request.sameImageAs(request) &&
               !(shown_.image && !shown_.request.moving && shown_.request.sameImageAs(request));
  // New tiles are presented at most once per stillTilePresentIntervalS: each present (10-16 ms of CPU at
  // 1024x1024 in llvmpipe) takes CPU from the tiles still being cast. A complete frame is presented at
  // once.
  // The first tiles of a still come 0.1 s after the last present, so the still starts to show soon.
  const double tileIntervalS = stillTilesPresented_ ? config_.stillTilePresentIntervalS
                                                    : std::min(0.1, config_.stillTilePresentIntervalS);
  // Tiles collected in an earlier frame but not presented yet (their interval had not passed) are due
  // too: waiting for yet newer tiles would leave them off screen until the still completes.
  const bool tilesWaiting = sent.newTiles || !tiles_.tiles.empty();
  const bool tilesDue =
      tilesWaiting && showTiles_ && (lastPresentS_ < 0 || nowS - lastPresentS_ >= tileIntervalS);
  if (tilesDue) stillTilesPresented_ = true;
  if (!sent.flying) {
    const bool sharp = sent.newFrame && !shown_.request.moving && shown_.request.sameImageAs(request);
    recorder_.noteStillProgress(nowS, tick.dt, autoSwitch_.lastChangeS(), sent.newFrame, tilesDue, sharp,
                                shown_);
  }
  // The cached panel: while flying or a still is being cast (its tiles are presented at 10 Hz); its
  // content follows at 4 Hz, and at once on input or resize, when ImGui's output changed.
  panelCacheable_ = config_.cachePanel && !reading_ && (sent.flying || worker_->progress().busy);
  if (!panelCacheable_ || tick.resized || panelDrawnS_ < 0 ||
      (uiHash_ != panelUiHash_ && (tick.inputThisFrame || nowS - panelDrawnS_ >= 0.25))) {
    ++panelSerial_;
    panelDrawnS_ = nowS;
    panelUiHash_ = uiHash_;
  }
  bool wasShowingTiles = showTilesBefore_;
  showTilesBefore_ = showTiles_;
  // A flight frame on screen while the camera is still: the still is being cast.
  const bool castingStill = !sent.flying && shown_.image && shown_.request.moving;
  // Tiles going away show at once; the sheet coming up shows nothing until its tiles are due.
  presentDue_ = uiPresentDue(tick, castingStill) || sent.newFrame || restyled || tilesDue ||
                (wasShowingTiles && !showTiles_);
  settledLastFrame_ = !input_.pending() && !sent.moved && settled(nowS) && !autopilot_.playing();
}

void ViewerApp::notePictureShown(double nowS, bool flying) {
  recorder_.notePictureShown(nowS, shown_, flying);
  const FrameRequest& r = shown_.request;
  double ms = shown_.stats.ms;
  lastRender_[int(r.settings.mode) & 3] = LastRender{ms, r.settings.width, r.settings.height};
  frameMsHistory_.push_back(float(ms));
  if (frameMsHistory_.size() > 120) frameMsHistory_.pop_front();
  if (!r.moving) return;
  if (config_.movingScale <= 0) budget_.notePicture(flightMeasure(shown_));
  if (!flying || config_.flightPictureSample <= 0 || !shown_.image) return;
  ShownFlightPicture picture;
  if (flightSample_.keepsNext()) {  // a copy of the colours only: the worker reuses its images
    auto copy = std::make_shared<Image>();
    copy->width = shown_.image->width;
    copy->height = shown_.image->height;
    copy->rgba = shown_.image->rgba;
    picture.image = std::move(copy);
  }
  picture.request = r;
  const FrameRequest still = stillRequest(viewArea_.width, viewArea_.height);
  picture.viewW = still.settings.width;
  picture.viewH = still.settings.height;
  picture.smooth = smoothUpsampling();
  flightSample_.add(std::move(picture));
}

void ViewerApp::startLoading(SceneRequest request) {
  loader_.reset();  // cancels and joins a load in progress
  loaderSceneAdopted_ = false;
  loadError_.clear();
  // A path found for the scene is flown at once (not the phantom's own, a path file's, or with the user's
  // camera).
  loadedSceneAutopilot_ = config_.autopilotPlaying ||
                          (!request.volumePath.empty() && request.pathFile.empty() && !request.startPose);
  std::snprintf(loadPathInput_, sizeof loadPathInput_, "%s", request.volumePath.c_str());
  loader_ = std::make_unique<SceneLoader>(std::move(request), config_.loadEcho);
}

void ViewerApp::requestLoad(const std::string& path) {
  SceneRequest request = config_.loadDefaults;
  request.volumePath = path;
  request.lens = lens_.lens();
  startLoading(std::move(request));
}

void ViewerApp::show(FinishedFrame frame) {
  if (reading_) reading_->frameShown(frame);
  frame.serial = shown_.serial + 1;
  shown_ = std::move(frame);
}

LoadProgressState ViewerApp::loadProgress() const {
  return loader_ ? loader_->progress() : LoadProgressState{};
}

void ViewerApp::pollLoader(double nowS) {
  if (!loader_) return;
  if (!report().readDoneAtS && loader_->progress().stage != "reading") recorder_.noteVolumeRead(nowS);
  if (loader_->sceneReady()) {
    std::unique_ptr<SceneHandover> scene = loader_->takeScene();
    loaderSceneAdopted_ = true;
    adoptScene(std::move(*scene), nowS);
  }
  if (loaderSceneAdopted_ && loader_->cleansingReady()) adoptCleansing(std::move(*loader_->takeCleansing()));
  if (!loader_->finished()) return;
  std::unique_ptr<SceneHandover> path = loader_->takePath();
  std::string error = loader_->error();
  loader_.reset();
  if (!error.empty() && !loaderSceneAdopted_) {
    // The current scene stays exactly as it was; only the panel says what went wrong.
    loadError_ = error;
    status_.clear();
    if (config_.loadFinished) config_.loadFinished("error: " + error);
    return;
  }
  if (path) adoptPath(std::move(*path));
}

void ViewerApp::adoptPath(SceneHandover loaded) {
  const Scene& found = loaded.scene;
  if (!(found.tf == scene_.tf)) scene_.tf = found.tf;  // the worker reclassifies with the next frame
  scene_.tfNote = found.tfNote;
  scene_.preset = found.preset;
  scene_.notes = found.notes;
  if (!loaded.summary.empty()) status_ += "\n" + loaded.summary;
  for (const std::string& note : loaded.notes) status_ += "\nnote: " + note;
  if (config_.loadFinished) {
    if (!loaded.summary.empty())
      config_.loadFinished(scene_.name + ": " + loaded.summary + "; " + scene_.tfNote);
    for (const std::string& note : loaded.notes) config_.loadFinished("note: " + note);
  }
  // The phantom's own path or a path file's that the trim kept: nothing to move.
  if (found.path == scene_.path && found.pathGaps == scene_.pathGaps) return;
  scene_.path = found.path;
  scene_.pathGaps = found.pathGaps;
  scene_.wholeColonPath = found.wholeColonPath;
  scene_.flight = found.flight;
  bool untouched = camera_.pose().position == adoptedPose_.position &&
                   camera_.pose().forward == adoptedPose_.forward && camera_.pose().up == adoptedPose_.up;
  if (scene_.path.size() >= 2) scene_.startCamera = found.startCamera;
  rebuildAutopilot();
  // Nobody flew yet: start where the path starts, as if it had been there from the beginning;
  // otherwise carry on from the nearest point of the path.
  if (untouched)
    placeAtSceneStart();
  else
    autopilot_.resumeFrom(camera_.pose().position);
  autopilot_.setPlaying(loadedSceneAutopilot_ && !autopilot_.path().empty());
}

void ViewerApp::flyReadingPath(PathChange change) {
  scene_.path = std::move(change.path);
  scene_.pathGaps = change.gaps;
  scene_.wholeColonPath = !change.gaps.empty() || change.wholeColon;
  rebuildAutopilot();
  if (change.fly && !autopilot_.path().empty()) {  // from the segment's start, flying
    const Pose start = autopilot_.poseAt(0, 1, camera_.pose().up);
    camera_.setPose(start.position, start.forward, start.up);
    autopilot_.setPlaying(true);
  } else {
    autopilot_.resumeFrom(camera_.pose().position);
  }
}

void ViewerApp::adoptScene(SceneHandover loaded, double nowS) {
  worker_.reset();  // stops the old render thread before its volume goes
  otherWorker_.reset();
  otherVolume_.reset();
  cleansing_ = CleansingReport{};
  cleansingLine_.clear();
  showingCleansed_ = false;
  scene_ = std::move(loaded.scene);
  adoptWorker(std::move(loaded.worker));
  guardCells_.reset();
  guard_ = LumenGuard();
  rebuildAutopilot();
  placeAtSceneStart();
  autopilot_.setPlaying(loadedSceneAutopilot_ && !autopilot_.path().empty() && !loaded.pathPending);
  adoptedPose_ = camera_.pose();
  navigator_.releaseAll();
  show(FinishedFrame{});                     // a blank frame: the old scan's image must not linger
  workerSerial_ = worker_->latest().serial;  // the loader's warm-up frame is not for the screen
  lastLook_.reset();
  tfChoice_ = 0;
  tfShiftHu_ = 0;
  frameMsHistory_.clear();
  recorder_.noteSceneReady(nowS, loaded.summary);
  status_ = loaded.summary;
  for (const std::string& note : loaded.notes) status_ += "\nnote: " + note;
  if (config_.loadFinished) {
    config_.loadFinished(scene_.name + ": " + loaded.summary + "; " + scene_.tfNote);
    for (const std::string& note : loaded.notes) config_.loadFinished("note: " + note);
  }
}

}  // namespace corridor::ui
