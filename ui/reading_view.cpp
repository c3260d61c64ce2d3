#include "ui/reading_view.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <iostream>

#include "io/png_image.h"
#include "ui/input_events.h"
#include "ui/reading/findings_report.h"
#include "ui/viewer_keys.h"

namespace corridor::ui {

ReadingView::~ReadingView() {
  segments_.cancel();
  // The last changes (within the autosave's interval) are written before the view goes away.
  if (const std::string error = flushAutosave(); !error.empty())
    std::cerr << "corridor: error: " << error << "\n";
}

ReadingView::ReadingView(ReadingOptions options)
    : options_(std::move(options)),
      coverage_(options_.synchronous),
      keeper_(options_.sessionPath, options_.autosavePath, options_.canAsk, options_.synchronous, coverage_,
              message_),
      slices_(message_),
      segments_(options_.synchronous, message_) {
  coverage_.setTint(options_.tintUnseen);
  if (keeper_.restorePending()) {  // the view settings now; the camera, panel and segment with the scan
    const reading::ReadingSession& session = keeper_.session();
    slices_.restoreView(session.view);
    coverage_.setTint(session.view.showCoverageTint);
    coverage_.carryOver(session.coverage);
  }
}

WindowRect ReadingView::viewArea(int windowW, int windowH, float panelWidth) const {
  const int column = slices_.shown() ? int(std::lround(std::min(0.3 * windowW, windowH / 3.0 * 1.5))) : 0;
  WindowRect r{int(panelWidth), 0, windowW - int(panelWidth) - column, windowH};
  if (r.width < 32) r = {0, 0, windowW, windowH};
  return r;
}

Camera ReadingView::currentCamera(const ReadingFrame& frame) const {
  Camera c = frame.lens;
  c.position = frame.pose.position;
  c.forward = frame.pose.forward;
  c.up = frame.pose.up;
  return c;
}

void ReadingView::frameShown(FinishedFrame& frame) {
  if (!frame.image) return;
  coverage_.frameShown(frame);
  shownCamera_ = frame.request.camera;
  shownBase_ = frame.image;
  shownTranslucency_ = translucencyKey();
  frame.image = withTranslucency(frame.image);
  shownImage_ = frame.image;
}

ReadingView::TranslucencyKey ReadingView::translucencyKey() const {
  if (!translucency_ || !picked_) return {};
  return {true, picked_, translucencySettings_};
}

std::shared_ptr<const Image> ReadingView::withTranslucency(
    const std::shared_ptr<const Image>& picture) const {
  if (!picture || !translucency_ || !picked_ || !volume_) return picture;
  const CameraFrame cf(shownCamera_, picture->width, picture->height);
  const std::vector<reading::BehindWall> classes =
      reading::classifyAroundPick(*volume_, cf, *picture, *picked_, translucencySettings_);
  auto coloured = std::make_shared<Image>(*picture);
  reading::applyTranslucency(*coloured, classes, translucencySettings_.opacity);
  return coloured;
}

bool ReadingView::restyleShown(FinishedFrame& shown) {
  if (!shownBase_ || shown.image != shownImage_ || translucencyKey() == shownTranslucency_) return false;
  shownTranslucency_ = translucencyKey();
  shown.image = withTranslucency(shownBase_);
  shownImage_ = shown.image;
  return true;
}

void ReadingView::draw(const ReadingFrame& frame) {
  nowS_ = frame.nowS;
  lastCamera_ = currentCamera(frame);
  if (!frame.scene || !frame.scene->volume) return;
  const std::shared_ptr<const Volume>& scan =
      frame.scene->unsubtracted ? frame.scene->unsubtracted : frame.scene->volume;
  if (volume_ != frame.scene->volume && scan == scan_) {
    // The same scan, cleansed or unsubtracted: the slices show it (they redraw for the new volume);
    // the coverage follows the renderer's cells.
    volume_ = frame.scene->volume;
    segments_.setVolume(volume_);
  } else if (volume_ != frame.scene->volume) {  // a new scan: nothing of the old one applies
    volume_ = frame.scene->volume;
    scan_ = scan;
    // Only the session's own scan gets its coverage.
    coverage_.forgetScan(keeper_.restorePending());
    slices_.forgetScan();
    clearPick();
    segments_.forgetScan(volume_);
    switch (keeper_.checkSession(*volume_, frame.scene->name, frame.scene->seriesUid)) {
      case SessionKeeper::Opened::Refused:
        coverage_.dropCarried();
        break;
      case SessionKeeper::Opened::Restore:
        applyRestore();
        [[fallthrough]];
      case SessionKeeper::Opened::Nothing:
      case SessionKeeper::Opened::Ask:
        keeper_.openAutosave();
        break;
    }
    segments_.start(options_.listSegments);
    reportTransfer_ = frame.scene->tf;  // what the report's 3-D images are rendered with
    reportLoad_ = frame.scene->report;
    reportName_ = frame.scene->name;
  }
  segments_.follow(*frame.scene);
  if (options_.trackCoverage && frame.cells)
    coverage_.update(frame.scene->volume, frame.cells, frame.scene->path);
  const WindowRect area = viewArea(frame.windowW, frame.windowH, frame.panelWidth);
  if (shownImage_) shownRect_ = letterbox(shownImage_->width, shownImage_->height, area);
  if (slices_.shown())
    slices_.draw(*frame.scene, frame.pose, frame.lens, {&picked_, &measurement_, seeding_}, frame.windowW,
                 frame.windowH, frame.windowW - area.x - area.width,
                 [&](const SliceClick& click) { sliceClicked(click, frame); });
  draw3dOverlay();
  if (showHelp_) drawHelp();
  answered(keeper_.drawQuestions(frame.windowW, frame.windowH));
  syncSession(frame);
}

void ReadingView::sliceClicked(const SliceClick& click, const ReadingFrame& frame) {
  switch (click.kind) {
    case SliceClick::Kind::MoveCamera:
      moveToSlicePoint(frame, click.plane, click.world);
      return;
    case SliceClick::Kind::Pick:
      pickAt(click.world);
      return;
    case SliceClick::Kind::Seed:
      seedSegment(click.voxel);
      return;
  }
}

void ReadingView::pickAt(const glm::dvec3& world) {
  picked_ = world;
  pickProfile_.clear();
  slices_.centreOn(world);
  char text[128];
  std::snprintf(text, sizeof text, "Picked %.1f, %.1f, %.1f mm", world.x, world.y, world.z);
  message_ = text;
}

void ReadingView::clearPick() {
  picked_.reset();
  pickProfile_.clear();
  measurement_.clear();
  slices_.clearMarks();
}

void ReadingView::draw3dOverlay() {
  if (!shownImage_ || shownRect_.width <= 0) return;
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  const CameraFrame cf(shownCamera_, shownImage_->width, shownImage_->height);
  auto toWindow = [&](const glm::dvec3& world, ImVec2& out) {
    glm::dvec2 p;
    if (!cf.project(world, p)) return false;
    out = ImVec2(float(shownRect_.x + p.x * shownRect_.width / shownImage_->width),
                 float(shownRect_.y + p.y * shownRect_.height / shownImage_->height));
    return true;
  };
  const ImU32 pickColour = IM_COL32(0, 230, 255, 255), measureColour = IM_COL32(120, 255, 80, 255);
  ImVec2 a, b;
  if (picked_ && toWindow(*picked_, a)) {
    draw->AddLine(ImVec2(a.x - 8, a.y), ImVec2(a.x - 2, a.y), pickColour);
    draw->AddLine(ImVec2(a.x + 2, a.y), ImVec2(a.x + 8, a.y), pickColour);
    draw->AddLine(ImVec2(a.x, a.y - 8), ImVec2(a.x, a.y - 2), pickColour);
    draw->AddLine(ImVec2(a.x, a.y + 2), ImVec2(a.x, a.y + 8), pickColour);
  }
  if (measurement_.from && toWindow(*measurement_.from, a)) {
    draw->AddCircle(a, 3, measureColour);
    if (measurement_.to && toWindow(*measurement_.to, b)) {
      draw->AddCircle(b, 3, measureColour);
      draw->AddLine(a, b, measureColour, 2.0f);
      char label[32];
      std::snprintf(label, sizeof label, "%.1f mm", measurement_.lengthMm());
      const ImVec2 mid((a.x + b.x) * 0.5f + 6, (a.y + b.y) * 0.5f - 6);
      draw->AddRectFilled(ImVec2(mid.x - 2, mid.y - 1),
                          ImVec2(mid.x + ImGui::CalcTextSize(label).x + 2, mid.y + ImGui::GetFontSize() + 1),
                          IM_COL32(0, 0, 0, 160));
      draw->AddText(mid, measureColour, label);
    }
  }
  if (measuring_) {
    const char* hint = "Measuring: click two points on the wall (Esc: stop)";
    draw->AddText(ImVec2(float(shownRect_.x + 6), float(shownRect_.y + 4)), IM_COL32(120, 255, 80, 255),
                  hint);
  }
}

void ReadingView::drawHelp() {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.5f), ImGuiCond_Always,
                          ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.92f);
  ImGui::Begin("Keys and mouse (F1 or ? to close)", nullptr,
               ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoMove);
  const auto& rows = kViewerKeys;
  if (ImGui::BeginTable("help", 2, ImGuiTableFlags_RowBg)) {
    for (const auto& row : rows) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextColored(ImVec4(1, 1, 0.6f, 1), "%s", row[0]);
      ImGui::TableSetColumnIndex(1);
      ImGui::TextUnformatted(row[1]);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

void ReadingView::markFinding(const Camera& camera) {
  reading::Finding f;
  f.positionMm = *picked_;
  f.voxel = glm::ivec3(glm::round(volume_->voxelOf(*picked_)));
  f.sizeMm =
      measurement_.complete() ? reading::largestDiameterMm({*measurement_.from, *measurement_.to}) : 0.0;
  f.note = note_;
  f.camera = camera;
  if (slices_.caliper().to) f.diameter2dMm = slices_.caliper().lengthMm;  // the 2-D caliper, when drawn
  const reading::Finding& added = keeper_.session().addFinding(f);
  note_[0] = '\0';
  message_ = "Finding " + std::to_string(added.id) + " marked";
  if (options_.findingScreenshots && shownImage_) {
    const std::string path = keeper_.reportBase() + "-finding-" + std::to_string(added.id) + ".png";
    try {
      writePng(path, *shownImage_);
      keeper_.addFindingShot(added.id, path);
      message_ += ", view saved to " + path;
    } catch (const std::exception& e) {
      message_ += "; " + std::string(e.what());
    }
  }
}

void ReadingView::moveToSlicePoint(const ReadingFrame& frame, const reading::ObliqueSlice& plane,
                                   const glm::dvec3& world) {
  auto place = [&](const glm::dvec3& p) {
    Camera c = currentCamera(frame);
    c.position = p;
    cameraMove_ = c;
    message_.clear();
  };
  if (!frame.guard || !frame.guard->active() || frame.guard->isFree(world)) return place(world);
  // Kept in the lumen: the nearest free point in the clicked slice's plane, within 15 mm.
  for (double r = 1.0; r <= 15.0; r += 1.0)
    for (int k = 0; k < 24; ++k) {
      const double a = 2.0 * M_PI * k / 24.0;
      const glm::dvec3 p = world + plane.right * (r * std::cos(a)) + plane.down * (r * std::sin(a));
      if (frame.guard->isFree(p)) return place(p);
    }
  message_ = "That point is not in the lumen";
}

void ReadingView::pick3d(double x, double y) {
  if (!shownImage_ || !shownRect_.contains(x, y) || !volume_) return;
  const glm::dvec2 pixel((x - shownRect_.x) * shownImage_->width / shownRect_.width,
                         (y - shownRect_.y) * shownImage_->height / shownRect_.height);
  const CameraFrame cf(shownCamera_, shownImage_->width, shownImage_->height);
  const std::optional<glm::dvec3> hit = measuring_ ? reading::pickEdge(*volume_, cf, *shownImage_, pixel)
                                                   : reading::pickFirstHit(cf, *shownImage_, pixel);
  if (!hit) {
    message_ = "Nothing there to pick";
    return;
  }
  pickAt(*hit);  // the slices re-centre on it
  {              // what lies behind the picked point, along the pick's own ray (the translucency view's rule)
    glm::dvec3 origin, direction;
    cf.ray(int(pixel.x) + 0.5, int(pixel.y) + 0.5, origin, direction);
    const std::vector<double> hu = reading::profileBehind(*volume_, *hit, direction, translucencySettings_);
    if (!hu.empty()) {
      double mean = 0;
      for (double v : hu) mean += v / double(hu.size());
      char text[128];
      std::snprintf(text, sizeof text, "%s (mean %.0f HU, max %.0f HU, %.0f-%.0f mm behind)",
                    reading::toString(reading::classifyBehindWall(hu)), mean,
                    *std::max_element(hu.begin(), hu.end()), translucencySettings_.fromMm,
                    translucencySettings_.toMm);
      pickProfile_ = text;
    }
  }
  if (measuring_) measurement_.add(*hit);
}

bool ReadingView::mouseDown(int button, double x, double y) {
  if (button == 0 && shownRect_.contains(x, y)) pressAt_ = glm::dvec2(x, y);
  return false;  // the navigator still starts its look-around drag
}

bool ReadingView::mouseUp(int button, double x, double y) {
  if (button != 0 || !pressAt_) return false;
  const bool click = glm::length(glm::dvec2(x, y) - *pressAt_) <= 3.0;
  pressAt_.reset();
  if (click) pick3d(x, y);
  return click;
}

bool ReadingView::key(int key, bool ctrl) {
  if (ctrl && key == 'Q') {
    requestClose(true);
    return true;
  }
  if (!ctrl && key == keys::Enter && keeper_.autosaveOffered()) {
    restoreAutosave();
    return true;
  }
  if (ctrl && key == 'S') {
    keeper_.save();  // the outcome goes to message_
    return true;
  }
  if (ctrl && key == 'E') {
    exportFindings();
    return true;
  }
  if (ctrl) return false;
  switch (key) {
    case 'N':
      if (picked_) {
        markFinding(lastCamera_);
      } else {
        message_ = "Pick a point on the wall first (click in the 3-D view)";
      }
      return true;
    case 'O':
      cycleMorphology();
      return true;
    case 'C':
      cycleColonicCategory();
      return true;
    case keys::F1:
      showHelp_ = !showHelp_;
      return true;
    case keys::Escape:  // closes the innermost thing open
      if (showHelp_) {
        showHelp_ = false;
      } else if (keeper_.quitAsked()) {
        keeper_.closeQuitQuestion();
      } else if (measuring_) {
        measuring_ = false;
      } else if (seeding_) {
        seeding_ = false;
      } else {
        clearPick();
      }
      return true;
    case 'M':
      measuring_ = !measuring_;
      return true;
    case 'V':
      slices_.shownFlag() = !slices_.shown();
      return true;
    case 'T':
      translucency_ = !translucency_;
      if (translucency_ && !picked_)
        message_ = "Translucency: click the wall in the 3-D view to pick a point";
      return true;
    default:
      return false;
  }
}

bool ReadingView::character(unsigned codepoint) {
  if (codepoint != '?') return false;
  showHelp_ = !showHelp_;
  return true;
}

std::optional<ViewerPanelSettings> ReadingView::takeRestoredPanel() {
  std::optional<ViewerPanelSettings> restored = restoredPanel_;
  restoredPanel_.reset();
  return restored;
}

std::optional<PathChange> ReadingView::takePathChange() {
  return segments_.takePathChange();
}

void ReadingView::flyScanCenterline() {
  segments_.flyScanCenterline();
}
void ReadingView::flySegment(size_t index) {
  segments_.flySegment(index);
}
void ReadingView::seedSegment(const glm::ivec3& voxel) {
  segments_.seedSegment(voxel);
}

std::optional<Camera> ReadingView::takeCameraMove() {
  std::optional<Camera> move = cameraMove_;
  cameraMove_.reset();
  return move;
}

void ReadingView::syncSession(const ReadingFrame& frame) {
  reading::ReadingSession& session = keeper_.session();
  session.scanPath = frame.scene->name;
  if (!keeper_.foreignPending()) session.seriesUid = frame.scene->seriesUid;
  session.patientFrame = toString(frame.scene->report.patientFrame);
  session.patientPosition = frame.scene->report.patientPosition;
  if (!keeper_.foreignPending()) {  // the scan's identity as its reader gave it, for the report
    const LoadReport& r = frame.scene->report;
    reading::StudyReport& study = session.study;
    study.modality = r.modality, study.studyUid = r.studyUid, study.studyDate = r.studyDate;
    study.studyDescription = r.studyDescription, study.seriesNumber = r.seriesNumber;
    study.seriesDescription = r.seriesDescription;
  }
  session.camera = currentCamera(frame);
  session.transfer.name = frame.panel.transfer;
  session.transfer.shiftHu = frame.panel.shiftHu;
  session.transfer.points = frame.scene->tf.points();
  session.view.renderMode = frame.panel.renderMode;
  session.view.shading = frame.panel.shading;
  session.view.renderScale = frame.panel.renderScale;
  slices_.saveView(session.view);
  session.view.showCoverageTint = coverage_.tint();
  session.view.showPanel = frame.panel.showPanel;
  session.view.autopilotSpeedMmPerS = frame.panel.autopilotSpeedMmPerS;
  if (!options_.transferFile.empty()) session.transfer.file = options_.transferFile;  // else the session's
  const int active = segments_.activeSegment();
  session.segment = active >= 0
                        ? reading::SegmentChoice{true, segments_.segments()[size_t(active)].segment.seedVoxel}
                        : reading::SegmentChoice{};
  session.identity = keeper_.identity();
  session.measurement.clear();
  if (measurement_.from) session.measurement.push_back(*measurement_.from);
  if (measurement_.to) session.measurement.push_back(*measurement_.to);
  keeper_.sync(nowS_);
}

std::string ReadingView::flushAutosave() {
  return keeper_.flushAutosave();
}
void ReadingView::requestClose(bool canAsk) {
  keeper_.requestClose(canAsk);
}
void ReadingView::exportFindings() {
  if (!volume_) {
    message_ = "No scan to report on yet";
    return;
  }
  const std::string name =
      reportLoad_.format.empty() ? "built-in phantom (" + reportName_ + ")" : reportName_;
  keeper_.exportFindings(reading::reportScanOf(volume_, reportTransfer_, reportLoad_, name));
}

void ReadingView::cycleMorphology() {
  reading::ReadingSession& session = keeper_.session();
  if (session.findings.empty()) {
    message_ = "No finding yet: pick a point and press N to mark one";
    return;
  }
  reading::Finding& f = session.findings.back();
  f.morphology = reading::Morphology((int(f.morphology) + 1) % (int(reading::Morphology::Mass) + 1));
  message_ = "Finding " + std::to_string(f.id) + ": " + reading::morphologyName(f.morphology);
}

void ReadingView::cycleColonicCategory() {
  std::string& c = keeper_.session().study.colonic;
  c = c.empty() ? "C0" : c == "C4" ? "" : "C" + std::to_string(c[1] - '0' + 1);
  message_ = "C-RADS colonic: " +
             (c.empty() ? "suggested from the findings (" +
                              reading::suggestedColonicCategory(keeper_.session().findings) + ")"
                        : reading::categoryMeaning(c));
}
void ReadingView::discardAutosave() {
  keeper_.discardAutosave();
}

void ReadingView::applyRestore() {
  reading::ReadingSession& session = keeper_.session();
  for (const std::string& line : reading::dropOutsideVolume(session, *volume_))
    keeper_.note("session file '" + keeper_.sessionPath() + "': " + line);
  cameraMove_ = session.camera;
  ViewerPanelSettings p;
  p.renderMode = session.view.renderMode;
  p.shading = session.view.shading;
  p.renderScale = session.view.renderScale;
  p.transfer = session.transfer.name;
  p.shiftHu = session.transfer.shiftHu;
  p.showPanel = session.view.showPanel;
  p.autopilotSpeedMmPerS = session.view.autopilotSpeedMmPerS;
  p.sceneTfPoints = session.transfer.points;
  p.sceneTfNote = "transfer function from the session" +
                  (session.transfer.file.empty() ? std::string() : " (" + session.transfer.file + ")");
  p.lens = session.camera;
  restoredPanel_ = p;
  if (session.measurement.size() >= 1) measurement_.from = session.measurement[0];
  if (session.measurement.size() >= 2) measurement_.to = session.measurement[1];
  if (session.segment.chosen) segments_.restoreSegment(session.segment.voxel);
  slices_.restorePlanes(session.view);  // after forgetScan, and only a centre inside this scan
}

void ReadingView::restoreAutosave() {
  const std::optional<reading::ReadingSession> saved = keeper_.takeAutosaveOffer();
  if (!saved) return;
  measurement_.clear();
  if (saved->measurement.size() >= 1) measurement_.from = saved->measurement[0];
  if (saved->measurement.size() >= 2) measurement_.to = saved->measurement[1];
  cameraMove_ = saved->camera;
  if (saved->coverage.cellDims != glm::ivec3(0)) coverage_.carryOver(saved->coverage);
  keeper_.note("Restored " + std::to_string(keeper_.session().findings.size()) + " findings and " +
               std::to_string(keeper_.session().bookmarks.size()) + " bookmarks from " +
               keeper_.autosaveFile());
}

void ReadingView::answered(SessionKeeper::Answer answer) {
  switch (answer) {
    case SessionKeeper::Answer::None:
      return;
    case SessionKeeper::Answer::UseForeign:
      applyRestore();
      segments_.startPendingRestore();
      return;
    case SessionKeeper::Answer::NewReading:
      coverage_.dropCarried();
      return;
    case SessionKeeper::Answer::RestoreAutosave:
      restoreAutosave();
      return;
  }
}

}  // namespace corridor::ui
