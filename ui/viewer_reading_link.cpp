// What the viewer and its reading layout (ui/reading_view.h) exchange: the frame the reading view is
// handed each UI frame (readingFrame), the viewer's view settings as a reading session records them
// (ViewerPanelSettings: render mode, shading, scale, transfer function, panel, autopilot speed) and
// their restore from a session.
#include <optional>

#include "ui/viewer_app.h"

namespace corridor::ui {

namespace {

const char* kTransferWords[] = {"scene", "colon", "bronchus"};  // by tfChoice_

}  // namespace

ReadingFrame ViewerApp::readingFrame(double nowS) const {
  ReadingFrame f;
  f.scene = &scene_;
  f.shown = &shown_;
  f.pose = camera_.pose();
  f.lens = lens_;
  f.guard = &guard_;
  f.cells = guardCells_;
  f.windowW = windowW_;
  f.windowH = windowH_;
  f.panelWidth = panelWidth();
  f.nowS = nowS;
  f.panel = panelSettings();
  return f;
}

ViewerPanelSettings ViewerApp::panelSettings() const {
  ViewerPanelSettings s;
  s.renderMode = wordOf(config_.mode);
  s.shading = config_.render.shading;
  s.renderScale = config_.renderScale;
  s.transfer = kTransferWords[tfChoice_];
  s.shiftHu = tfShiftHu_;
  s.showPanel = config_.showPanel;
  s.autopilotSpeedMmPerS = autopilot_.settings.speedMmPerS;
  return s;
}

void ViewerApp::applyPanelSettings(const ViewerPanelSettings& restored) {
  if (std::optional<ViewMode> mode = viewModeNamed(restored.renderMode)) config_.mode = *mode;
  config_.render.shading = restored.shading;
  config_.renderScale = restored.renderScale;
  config_.renderWidth = config_.renderHeight = 0;
  tfChoice_ = restored.transfer == kTransferWords[1] ? 1 : restored.transfer == kTransferWords[2] ? 2 : 0;
  tfShiftHu_ = float(restored.shiftHu);
  config_.showPanel = restored.showPanel;
  autopilot_.settings.speedMmPerS = restored.autopilotSpeedMmPerS;
  if (restored.lens) {
    lens_.projection = restored.lens->projection;
    lens_.verticalFovDeg = restored.lens->verticalFovDeg;
    lens_.viewWidthMm = restored.lens->viewWidthMm;
  }
  if (!restored.sceneTfPoints.empty()) {  // the scene's function as the reading had it (its --tf)
    TransferFunction tf(restored.sceneTfPoints);
    if (!(tf == scene_.tf)) scene_.tf = tf, scene_.tfNote = restored.sceneTfNote;
  }
}

}  // namespace corridor::ui
