#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <string>
#include <vector>

#include "ui/viewer_app.h"

// The viewer's ImGui panel (controls on the left), its load state and the on-screen mode label: each
// control edits ViewerApp's parameters, which the frame loop hands the renderer at the next frame.
namespace corridor::ui {

namespace {

const char* kTfNames[] = {"Scene", "Colonoscopy preset", "Bronchoscopy preset"};

// The hover text of the control just drawn.
void tip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

}  // namespace

void ViewerApp::drawVolumeSection() {
  if (!ImGui::CollapsingHeader("Volume", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::TextWrapped("%s", scene_.volume ? scene_.name.c_str() : "(no volume yet)");
  if (!scene_.tfNote.empty()) ImGui::TextWrapped("%s", scene_.tfNote.c_str());
  bool enter = ImGui::InputText("##volume path", loadPathInput_, sizeof loadPathInput_,
                                ImGuiInputTextFlags_EnterReturnsTrue);
  tip("Path of a scan to open: a DICOM folder, .mha/.mhd, .nii/.nii.gz or .vtk");
  ImGui::SameLine();
  bool load = ImGui::Button("Load");
  tip("Open the scan at this path; the current one stays on screen until it is ready");
  if ((load || enter) && loadPathInput_[0] != '\0') requestLoad(loadPathInput_);
  if (!loader_ && loadError_.empty()) ImGui::TextDisabled("Type a path or drop a file on the window");
}

void ViewerApp::drawLoadState() {
  // At the top of the panel, and only while there is something to say, so the controls below keep
  // their place otherwise.
  if (loader_) {
    LoadProgressState lp = loader_->progress();
    if (lp.stage != loadStage_) {
      loadStage_ = lp.stage;
      loadStageStartS_ = lastNowS_;
    }
    // The stage's own clock keeps the bar moving through stages that report no fractions (classifying).
    char label[96];
    std::snprintf(label, sizeof label, "%s %.0f%%  %.1f s", lp.stage.c_str(), 100.0 * lp.fraction,
                  config_.freezeTimings ? 0.0 : std::max(0.0, lastNowS_ - loadStageStartS_));
    ImGui::ProgressBar(float(lp.fraction), ImVec2(-1, 0), label);
    ImGui::TextWrapped("%s", loader_->path().c_str());
    if (!lp.known.empty()) ImGui::TextWrapped("%s", lp.known.c_str());
    if (worker_ && loaderSceneAdopted_)
      ImGui::TextWrapped("Fly by hand; the autopilot starts with the centerline");
  } else if (!loadError_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
    ImGui::TextWrapped("%s", loadError_.c_str());
    ImGui::PopStyleColor();
  } else {
    return;
  }
  ImGui::Separator();
}

std::string ViewerApp::onScreenLabel() const {
  if (!shown_.image && !showTiles_) return "no frame yet";
  char text[160] = "";
  const FrameRequest& r = shown_.request;
  if (shown_.image) {
    if (r.moving)
      std::snprintf(text, sizeof text, "%s %dx%d (flying, %.2fx)", toString(r.settings.mode),
                    r.settings.width, r.settings.height, r.scale);
    else
      std::snprintf(text, sizeof text, "%s %dx%d - complete", toString(r.settings.mode), r.settings.width,
                    r.settings.height);
  }
  std::string label = text;
  if (showTiles_ && tiles_.tilesTotal > 0) {
    char tiles[96];
    std::snprintf(tiles, sizeof tiles, "%s %dx%d: %d/%d tiles", toString(tiles_.request.settings.mode),
                  tiles_.width, tiles_.height, tiles_.tilesDone, tiles_.tilesTotal);
    label = shown_.image ? std::string(tiles) + " over " + label : std::string(tiles);
  }
  return label;
}

void ViewerApp::drawModeOverlay(int windowW, int windowH) {
  std::string text = onScreenLabel();
  if (loader_) {
    LoadProgressState lp = loader_->progress();
    std::string loading = "Loading " + std::to_string(int(100 * lp.fraction)) + "% (" + lp.stage + ")";
    text = worker_ && loaderSceneAdopted_ ? text + "  |  " + loading : loading;
  }
  ImDrawList* draw = ImGui::GetForegroundDrawList();
  ImVec2 size = ImGui::CalcTextSize(text.c_str());
  // Bottom right of the 3-D view (the whole window unless the reading layout shares it).
  (void)windowW;
  ImVec2 at(float(viewArea_.x + viewArea_.width) - size.x - 8.0f, float(windowH) - size.y - 6.0f);
  draw->AddRectFilled(ImVec2(at.x - 4, at.y - 2), ImVec2(at.x + size.x + 4, at.y + size.y + 2),
                      IM_COL32(0, 0, 0, 170));
  draw->AddText(at, IM_COL32(255, 255, 120, 255), text.c_str());
}

void ViewerApp::drawPanel() {
  float width = panelWidth();
  ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(width, float(windowH_)), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.75f);
  ImGui::Begin("Corridor", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::PushItemWidth(width * 0.5f);

  const FrameStats& st = shown_.stats;
  drawLoadState();
  if (!cleansingLine_.empty()) {
    ImGui::TextWrapped("%s", cleansingLine_.c_str());
    if (otherWorker_) {
      bool cleansed = showingCleansed_;
      if (ImGui::Checkbox("Cleansed (U)", &cleansed)) toggleCleansing();
      tip("Tagged fluid subtracted (electronic cleansing); off shows the unsubtracted scan");
    }
  }
  if (reading_) reading_->drawPanelSection(readingFrame(lastNowS_));  // the reader's tools first
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 1, 0.5f, 1));
  ImGui::TextWrapped("On screen: %s", onScreenLabel().c_str());
  ImGui::PopStyleColor();
  int mode = int(config_.mode);
  const char* modeLabels[std::size(kViewModes)];
  for (size_t i = 0; i < std::size(kViewModes); ++i) modeLabels[i] = kViewModes[i].label;
  if (ImGui::Combo("Mode", &mode, modeLabels, int(std::size(modeLabels))))
    config_.mode = kViewModes[mode].mode;
  tip("Auto: quick preview while moving, exact picture when still. Preview, Exact, Basic: always that "
      "renderer (Basic samples every step and defines the correct image)");
  int delayMs = int(std::lround(autoSwitch_.delayS * 1000));
  if (ImGui::SliderInt("Still after ms", &delayMs, 0, 1000)) autoSwitch_.delayS = delayMs / 1000.0;
  tip("How long the camera must be still before the sharp full-resolution picture is rendered");
  if (config_.movingScale <= 0) {
    int target = int(std::lround(budget_.settings.targetPicturesPerS));
    if (ImGui::SliderInt("Pictures/s", &target, 5, 60)) budget_.settings.targetPicturesPerS = target;
    tip("New pictures per second to hold while moving: the preview resolution drops to keep this rate");
  }
  if (showTiles_ && tiles_.tilesTotal > 0) {
    char label[64];
    std::snprintf(label, sizeof label, "%s %d/%d tiles", toString(tiles_.request.settings.mode),
                  tiles_.tilesDone, tiles_.tilesTotal);
    ImGui::ProgressBar(float(tiles_.tilesDone) / float(tiles_.tilesTotal), ImVec2(-1, 0), label);
  }

  ImGui::Separator();
  if (config_.freezeTimings) {
    ImGui::Text("Flying -- pictures/s  UI -- fps");
    ImGui::Text("Stop to sharp -- ms  Render -- ms");
  } else {
    ImGui::Text("Flying %.1f pictures/s  UI %.0f fps", budget_.picturesPerS(), fps_);
    ImGui::Text("Stop to sharp %.0f ms (last)",
                report().stopToSharpS.empty() ? 0.0 : 1000.0 * report().stopToSharpS.back());
  }
  tip("New pictures per second while moving, window redraws per second, and the time from the camera "
      "stopping to the sharp picture");
  if (ImGui::CollapsingHeader("Renderer statistics", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (!config_.freezeTimings)
      for (RenderMode m : {RenderMode::Preview, RenderMode::Exact, RenderMode::Basic}) {
        const LastRender& r = lastRender_[int(m) & 3];
        if (r.width > 0) ImGui::Text("%s %.1f ms at %dx%d", toString(m), r.ms, r.width, r.height);
      }
    ImGui::Text("Rays through space %.1f%%", 100.0 * st.spaceTraversalShare());
    tip("Share of rays of the last picture that crossed empty space the corridor could skip");
    ImGui::Text("Cells projected %llu", static_cast<unsigned long long>(st.cellsProjected));
    tip("Cells whose footprint was projected into the distance buffer (preview)");
    ImGui::Text("Enlargement %.2f", st.enlargementFactor);
    tip("Voxel size over pixel size at the median wall distance: above 1 a voxel covers several pixels");
    std::vector<float> history(frameMsHistory_.begin(), frameMsHistory_.end());
    if (config_.freezeTimings || history.empty()) history.assign(1, 0.0f);
    ImGui::PlotLines("##frame ms", history.data(), int(history.size()), 0, "render ms", 0.0f, FLT_MAX,
                     ImVec2(-1, 36));
    tip("Render time of the recent pictures");
  }

  if (ImGui::CollapsingHeader("Rendering", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::Combo("Transfer fn", &tfChoice_, kTfNames, 3);
    tip("Colours and opacities by CT value: the scan's automatic choice or a preset");
    ImGui::SliderFloat("Ramp shift HU", &tfShiftHu_, -300.0f, 300.0f, "%.0f");
    tip("Moves the wall's opacity ramp in Hounsfield units: negative shows the wall earlier");
    ImGui::Checkbox("Shading", &config_.render.shading);
    tip("Light the walls by their surface direction");
    int parallel = lens_.projection == Projection::Parallel ? 1 : 0;
    ImGui::RadioButton("Perspective", &parallel, 0);
    tip("Endoscope-like view: near walls look large");
    ImGui::SameLine();
    ImGui::RadioButton("Parallel", &parallel, 1);
    tip("Orthographic view: sizes do not change with distance");
    lens_.projection = parallel ? Projection::Parallel : Projection::Perspective;
    if (parallel) {
      float w = float(lens_.viewWidthMm);
      if (ImGui::SliderFloat("View width mm", &w, 5.0f, 250.0f, "%.0f")) lens_.viewWidthMm = w;
      tip("Width of the parallel view in millimetres");
    } else {
      float fov = float(lens_.verticalFovDeg);
      if (ImGui::SliderFloat("Field of view", &fov, 20.0f, 140.0f, "%.0f deg")) lens_.verticalFovDeg = fov;
      tip("Vertical opening angle of the camera");
    }
    float scale = float(config_.renderScale);
    if (ImGui::SliderFloat("Still scale", &scale, 0.1f, 1.0f, "%.2f")) {
      config_.renderScale = scale;
      config_.renderWidth = config_.renderHeight = 0;
    }
    tip("Resolution of the still picture as a share of the window (1: every window pixel)");
    float step = float(config_.render.stepMm);
    if (ImGui::SliderFloat("Step mm", &step, 0.0f, 2.0f, step <= 0 ? "auto" : "%.2f"))
      config_.render.stepMm = step;
    tip("Sampling distance along each ray in millimetres (auto: half the smallest voxel spacing)");
  }
  if (ImGui::CollapsingHeader("Autopilot", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (ImGui::Button(autopilot_.playing() ? "Pause" : "Play")) handleViewerKey(keys::Space);
    tip("Fly along the centerline, or stop (Space)");
    ImGui::SameLine();
    if (ImGui::Button("Home")) goHome();
    tip("Back to the start of the centerline (Home)");
    int direction = autopilot_.direction();
    ImGui::SameLine();
    ImGui::RadioButton("Fwd", &direction, 1);
    tip("Fly toward the end of the centerline: antegrade, rectum to cecum, on a whole-colon path");
    ImGui::SameLine();
    ImGui::RadioButton("Back", &direction, -1);
    tip("Fly back toward the start (B reverses)");
    autopilot_.setDirection(direction);
    float speed = float(autopilot_.settings.speedMmPerS);
    if (ImGui::SliderFloat("Pilot mm/s", &speed, 1.0f, 100.0f, "%.0f"))
      autopilot_.settings.speedMmPerS = speed;
    tip("Autopilot speed in millimetres per second");
    float s = float(autopilot_.arcLength());
    if (ImGui::SliderFloat("Path mm", &s, 0.0f, float(autopilot_.path().length()), "%.0f")) jumpToArc(s);
    tip("Position along the centerline in millimetres from its start: drag to jump");
    if (scene_.wholeColonPath) {
      const std::vector<PathGap>& gaps = autopilot_.path().gaps();
      double jumped = 0;
      for (const PathGap& g : gaps) jumped += g.lengthMm();
      ImGui::TextDisabled("Fwd = antegrade (rectum to cecum); %d gaps, %.0f mm jumped", int(gaps.size()),
                          jumped);
      tip("The whole-colon path joins the colon's gas segments from the rectum; the autopilot jumps the "
          "collapsed or fluid-filled gaps between them (docs/reading/whole_colon_path.md)");
    }
  }
  if (ImGui::CollapsingHeader("Flight", ImGuiTreeNodeFlags_DefaultOpen)) {
    float fly = float(navigator_.settings.speedMmPerS);
    if (ImGui::SliderFloat("Fly mm/s", &fly, 1.0f, 200.0f, "%.0f")) navigator_.settings.speedMmPerS = fly;
    tip("Speed of flying by hand (W/S, A/D, R/F); Shift is faster, the wheel changes it");
    ImGui::TextWrapped(
        "Drag: look  W/S A/D R/F: fly  Q/E: roll  Shift: fast  Wheel: speed  Space: autopilot"
        "  B: reverse  Home: start  Tab: panel  U: cleansed/unsubtracted");
  }
  ImGui::Checkbox("With panel", &screenshotWithPanel_);
  tip("Screenshots show the whole window with this panel, or only the rendered picture");
  ImGui::SameLine();
  if (ImGui::Button("Screenshot")) screenshotRequested_ = true;
  tip("Save the window as a PNG file in the working folder");
  drawVolumeSection();
  if (!status_.empty()) ImGui::TextWrapped("%s", status_.c_str());
  ImGui::PopItemWidth();
  ImGui::End();
}

}  // namespace corridor::ui
