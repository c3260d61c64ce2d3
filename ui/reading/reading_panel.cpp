// The reading tools' part of the viewer's panel: slice window, picking, measuring, findings and
// bookmarks, the translucency view, wall coverage, the gas segments, session and export buttons.
#include <imgui.h>

#include <array>
#include <cstdio>
#include <iterator>

#include "ui/reading_view.h"

namespace corridor::ui {
namespace {

void tooltip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

}  // namespace

void ReadingView::drawPanelSection(const ReadingFrame& frame) {
  if (!ImGui::CollapsingHeader("Reading", ImGuiTreeNodeFlags_DefaultOpen)) return;
  reading::ReadingSession& session = keeper_.session();
  slices_.drawWindowChoice();
  ImGui::Checkbox("Slices (V)", &slices_.shownFlag());
  if (frame.scene && frame.scene->cleansedMask) {
    ImGui::SameLine();
    ImGui::Checkbox("Cleansed HU", &slices_.cleansedFlag());
    tooltip("Slices: the cleansed HU; off: the scan's own HU with the cleansed region outlined");
  }
  tooltip(
      "Show the axial, coronal and sagittal slices through the camera; off: the 3-D view fills the window");
  ImGui::SameLine();
  ImGui::Checkbox("Measure (M)", &measuring_);
  tooltip("Click two points on the wall in the 3-D view to measure the distance between them");
  if (measurement_.complete()) {
    ImGui::Text("Distance %.1f mm", measurement_.lengthMm());
    ImGui::SameLine();
    if (ImGui::SmallButton("Clear")) measurement_.clear();
    tooltip("Forget the measurement");
  }
  if (picked_)
    ImGui::Text("Point %.1f, %.1f, %.1f mm", picked_->x, picked_->y, picked_->z);
  else
    ImGui::TextDisabled("Click the wall in the 3-D view to pick a point");
  ImGui::InputText("Note", note_, sizeof note_);
  tooltip("A short note stored with the next finding");
  if (ImGui::Button("Mark finding") && picked_) markFinding(currentCamera(frame));
  tooltip(
      "Record a finding at the picked point (N), with the measured size (3-D measure, and the 2-D caliper "
      "when drawn) and this view");
  ImGui::SameLine();
  if (ImGui::Button("Bookmark view")) {
    session.bookmarks.push_back(
        {"View " + std::to_string(session.bookmarks.size() + 1), currentCamera(frame)});
    message_ = "Bookmarked this view";
  }
  tooltip("Remember the current camera to come back to");
  if (picked_ || translucency_) drawTranslucencyControls();
  if (!session.findings.empty()) ImGui::Text("Findings (click to fly there)");
  for (const reading::Finding& f : session.findings) {
    char label[320];
    if (f.sizeMm > 0)
      std::snprintf(label, sizeof label, "%d: %.1f mm  %s##finding%d", f.id, f.sizeMm, f.note.c_str(), f.id);
    else
      std::snprintf(label, sizeof label, "%d: no size  %s##finding%d", f.id, f.note.c_str(), f.id);
    if (ImGui::Selectable(label)) {
      cameraMove_ = f.camera;
      pickAt(f.positionMm);  // the slices show the finding
    }
    tooltip("Fly back to the view that showed this finding");
  }
  if (!session.findings.empty()) drawFindingReportFields();
  for (size_t b = 0; b < session.bookmarks.size(); ++b) {
    const std::string label = session.bookmarks[b].name + "##bookmark" + std::to_string(b);
    if (ImGui::Selectable(label.c_str())) cameraMove_ = session.bookmarks[b].camera;
    tooltip("Fly back to this bookmarked view");
  }
  if (const reading::WallCoverage* coverage = coverage_.coverage()) {
    ImGui::Text("Wall seen %.1f%%", 100.0 * coverage->seenShare());
    tooltip(
        "Share of the colon wall (by area) that frames on screen have shown within 75 degrees of face-on");
    ImGui::SameLine();
    ImGui::Checkbox("Tint unseen", &coverage_.tintFlag());
    tooltip("Tint wall not yet seen in the 3-D view (from the next frame)");
    if (ImGui::Button("Go to next unseen region")) {
      if (auto c = coverage->nextUnseenView()) {
        Camera cam = frame.lens;
        cam.position = c->position, cam.forward = c->forward, cam.up = c->up;
        cameraMove_ = cam;
        message_ = "Looking at the largest unseen patch";
      } else {
        message_ = "No unseen region the camera can face from the lumen";
      }
    }
    tooltip("Place the camera in the lumen facing the largest patch of wall not yet seen");
  } else if (options_.trackCoverage) {
    ImGui::TextDisabled("Wall coverage starts once the 3-D view is drawn");
  }
  drawSegmentList();
  if (ImGui::Button("Save session")) keeper_.save();
  tooltip("Write findings, bookmarks, coverage, camera and view settings to the session file (Ctrl+S)");
  ImGui::SameLine();
  if (ImGui::Button("Export findings")) exportFindings();
  tooltip(
      "Write the findings report next to the session file (Ctrl+E): HTML with a 3-D and a 2-D image per "
      "finding, and JSON, as `corridor findings` writes it");
  slices_.drawTools(frame.scene->report);
  if (!message_.empty()) ImGui::TextWrapped("%s", message_.c_str());
}

void ReadingView::drawFindingReportFields() {
  reading::ReadingSession& session = keeper_.session();
  static constexpr reading::Morphology kMorphologies[] = {
      reading::Morphology::Unspecified, reading::Morphology::Sessile, reading::Morphology::Pedunculated,
      reading::Morphology::Flat, reading::Morphology::Mass};
  for (reading::Finding& f : session.findings) {
    ImGui::PushID(f.id);
    ImGui::SetNextItemWidth(130);
    if (ImGui::BeginCombo("##morphology", reading::morphologyName(f.morphology))) {
      for (reading::Morphology m : kMorphologies)
        if (ImGui::Selectable(reading::morphologyName(m), m == f.morphology)) f.morphology = m;
      ImGui::EndCombo();
    }
    tooltip("This finding's morphology (O: the last finding's, in turn)");
    ImGui::SameLine();
    if (f.diameter2dMm > 0)
      ImGui::Text("finding %d, 2-D %.1f mm", f.id, f.diameter2dMm);
    else
      ImGui::Text("finding %d", f.id);
    ImGui::PopID();
  }
  static constexpr const char* kColonic[] = {"", "C0", "C1", "C2", "C3", "C4"};
  static constexpr const char* kExtracolonic[] = {"", "E0", "E1", "E2", "E3", "E4"};
  const std::string suggested = "suggested " + reading::suggestedColonicCategory(session.findings);
  ImGui::SetNextItemWidth(130);
  if (ImGui::BeginCombo("C-RADS colonic",
                        session.study.colonic.empty() ? suggested.c_str() : session.study.colonic.c_str())) {
    for (const char* c : kColonic)
      if (ImGui::Selectable(*c ? c : suggested.c_str(), session.study.colonic == c))
        session.study.colonic = c;
    ImGui::EndCombo();
  }
  tooltip(
      "The study's C-RADS colonic category for the report (C: in turn); unset, it is suggested from the "
      "findings' sizes");
  ImGui::SetNextItemWidth(130);
  if (ImGui::BeginCombo("Extracolonic", session.study.extracolonic.empty()
                                            ? "not assessed"
                                            : session.study.extracolonic.c_str())) {
    for (const char* c : kExtracolonic)
      if (ImGui::Selectable(*c ? c : "not assessed", session.study.extracolonic == c))
        session.study.extracolonic = c;
    ImGui::EndCombo();
  }
  tooltip("The study's C-RADS extracolonic category (E0-E4)");
}

void ReadingView::drawTranslucencyControls() {
  ImGui::Checkbox("Translucency (T)", &translucency_);
  tooltip(
      "Around the picked point, colour the wall in the 3-D view by the HU just behind it: red soft tissue "
      "(a polyp), white tagged material (stool), yellow fat, blue gas (a thin fold), green mixed");
  if (!translucency_) return;
  float radius = float(translucencySettings_.radiusMm);
  if (ImGui::SliderFloat("Radius", &radius, 2.0f, 40.0f, "%.0f mm")) translucencySettings_.radiusMm = radius;
  tooltip("How far around the picked point the wall is coloured");
  const reading::BehindWall legend[] = {reading::BehindWall::SoftTissue, reading::BehindWall::Tagged,
                                        reading::BehindWall::Fat, reading::BehindWall::Gas,
                                        reading::BehindWall::Mixed};
  for (size_t i = 0; i < std::size(legend); ++i) {
    const std::array<uint8_t, 3> c = reading::colourOf(legend[i]);
    if (i > 0) ImGui::SameLine();
    ImGui::TextColored(ImVec4(c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f, 1.0f), "%s",
                       reading::toString(legend[i]));
  }
  if (picked_ && !pickProfile_.empty()) ImGui::TextWrapped("Behind the pick: %s", pickProfile_.c_str());
}

void ReadingView::drawSegmentList() {
  ImGui::Text("Gas segments");
  tooltip(
      "Gas-filled parts of the colon over 20 ml, largest first: a collapsed segment splits the colon into "
      "several, each flown on its own centerline");
  if (segments_.searching()) ImGui::TextDisabled("Finding the gas segments ...");
  if (!segments_.searching() && segments_.segments().empty() && options_.listSegments)
    ImGui::TextDisabled("No gas segment over 20 ml");
  if (!segments_.scanCenterline().empty()) {
    if (ImGui::Selectable("Whole colon (scan's centerline)##scan", segments_.activeSegment() < 0))
      flyScanCenterline();
    tooltip(
        "Back to the scan's own centerline (found when the scan was opened) and fly it with the autopilot");
  }
  for (size_t i = 0; i < segments_.segments().size(); ++i) {
    const std::string label = segments_.label(i) + "##segment" + std::to_string(i);
    if (ImGui::Selectable(label.c_str(), segments_.activeSegment() == int(i))) flySegment(i);
    tooltip(segments_.segments()[i].centerline
                ? "Fly this segment's centerline with the autopilot"
                : "Find this segment's centerline (a few seconds) and fly it with the autopilot");
  }
  ImGui::Checkbox("Seed a segment on a slice", &seeding_);
  tooltip(
      "Then click gas on a slice (or Shift+click at any time): the gas region there becomes a segment "
      "with its own centerline. Esc leaves this mode");
}

}  // namespace corridor::ui
