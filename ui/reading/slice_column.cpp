#include "ui/reading/slice_column.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>

#include "io/lumen/electronic_cleansing.h"
#include "ui/reading/slice_overlay.h"

namespace corridor::ui {
namespace {

constexpr reading::SliceAxis kAxes[3] = {reading::SliceAxis::Axial, reading::SliceAxis::Coronal,
                                         reading::SliceAxis::Sagittal};
const char* kAxisTitles[3] = {"Axial", "Coronal", "Sagittal"};
const char* kWindowNames[] = {"Abdomen W400 L40", "Lung W1500 L-600", "Bone W1800 L400", "Colon W2000 L-600"};

void tooltip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

}  // namespace

WindowRect letterbox(int imageW, int imageH, const WindowRect& area) {
  WindowRect r;
  if (imageW <= 0 || imageH <= 0 || area.width <= 0 || area.height <= 0) return r;
  const double scale = std::min(double(area.width) / imageW, double(area.height) / imageH);
  r.width = std::max(1, int(imageW * scale + 0.5));
  r.height = std::max(1, int(imageH * scale + 0.5));
  r.x = area.x + (area.width - r.width) / 2;
  r.y = area.y + (area.height - r.height) / 2;
  return r;
}

SliceColumn::SliceColumn(std::string& message) : message_(message) {
  for (int i = 0; i < 4; ++i) textures_.push_back({overlayMarker(i), nullptr, 0});
}

void SliceColumn::restoreView(const reading::ViewSettings& view) {
  window_ = view.window;
  windowPreset_ = -1;
  for (size_t i = 0; i < reading::windowPresets().size(); ++i)
    if (view.windowPreset == reading::windowPresets()[i].name) windowPreset_ = int(i);
  showSlices_ = view.showSlices;
  for (int i = 0; i < 3; ++i) display_[i] = view.sliceDisplays[size_t(i)];
  showOblique_ = view.showOblique;
}

void SliceColumn::restorePlanes(const reading::ViewSettings& view) {
  centre_ = view.sliceCentreMm;
  for (int i = 0; i < 4; ++i) offset_[i] = view.sliceOffsets[size_t(i)];
}

void SliceColumn::saveView(reading::ViewSettings& view) const {
  view.window = window_;
  view.windowPreset = windowPreset_ < 0 ? "custom" : reading::windowPresets()[size_t(windowPreset_)].name;
  view.showSlices = showSlices_;
  for (int i = 0; i < 3; ++i) view.sliceDisplays[size_t(i)] = display_[i];
  view.sliceCentreMm = centre_;
  for (int i = 0; i < 4; ++i) view.sliceOffsets[size_t(i)] = offset_[i];
  view.showOblique = showOblique_;
}

void SliceColumn::forgetScan() {
  for (BaseSlice& b : bases_) b.sliceIndex = -1;
  for (SliceKey& k : keys_) k.sliceIndex = -1;
  clearMarks();
  resetScroll();
}

void SliceColumn::resetScroll() {
  for (int& o : offset_) o = 0;
}

void SliceColumn::centreOn(const glm::dvec3& world) {
  centre_ = world;
  resetScroll();
}

void SliceColumn::clearMarks() {
  centre_.reset();
  caliper_ = {};
  region_ = {};
}

void SliceColumn::draw(const ViewerScene& scene, const Pose& pose, const Camera& lens,
                       const SliceMarks& marks, int windowW, int windowH, int column,
                       const std::function<void(const SliceClick&)>& clicked) {
  const int views = showOblique_ ? 4 : 3;
  const int h = windowH / views;
  for (int i = 0; i < views; ++i)
    drawSlice(i, scene, pose, lens, marks,
              {windowW - column, i * h, column, i == views - 1 ? windowH - (views - 1) * h : h}, clicked);
}

void SliceColumn::drawWindowChoice() {
  int preset = windowPreset_ < 0 ? 4 : windowPreset_;
  const char* names[] = {kWindowNames[0], kWindowNames[1], kWindowNames[2], kWindowNames[3], "Custom"};
  if (ImGui::Combo("Slice window", &preset, names, 5) && preset < 4) {
    windowPreset_ = preset;
    window_ = reading::windowPresets()[size_t(preset)].window;
  }
  tooltip("CT window of the slices (W width, L level in HU); right-drag on a slice adjusts it");
}

void SliceColumn::drawSlice(int i, const ViewerScene& scene, const Pose& pose, const Camera& lens,
                            const SliceMarks& marks, const WindowRect& rect,
                            const std::function<void(const SliceClick&)>& clicked) {
  const std::optional<glm::dvec3>& picked = *marks.picked;
  const reading::Measurement& measurement = *marks.measurement;
  // The scan's own HU with the cleansed region outlined, or (the panel's switch) the cleansed HU.
  const bool cleansedScan = scene.unsubtracted && scene.cleansed && scene.cleansedMask;
  const Volume& volume = !cleansedScan     ? *scene.volume
                         : slicesCleansed_ ? *scene.cleansed
                                           : *scene.unsubtracted;
  const bool oblique = i == 3;
  // The frame the scan's reader found (LoadReport), never a guess from the file name. The slices pass
  // through the pick once there is one (they follow the finding), else through the camera.
  const PatientFrame patientFrame = scene.report.patientFrame;
  const glm::dvec3 centre = centre_.value_or(pose.position);
  reading::SliceGeometry g;
  reading::ObliqueSlice plane;
  const double finest = std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z});
  if (oblique) {
    plane = reading::ObliqueSlice::facing(volume, centre, pose.forward, pose.up, patientFrame);
    plane.centre += plane.normal * (offset_[3] * finest);
  } else {
    g = reading::SliceGeometry::through(volume, kAxes[i], centre, patientFrame, display_[i])
            .stepped(offset_[i]);
    plane = reading::ObliqueSlice::alongSlice(g);
  }
  // Letters at least 12 screen pixels high at the size the slice was shown last (or will be now).
  const double shownScale =
      rects_[i].width > 0 && planes_[i].width == plane.width
          ? double(rects_[i].width) / plane.width
          : std::min(double(rect.width) / plane.width, double(rect.height) / plane.height);
  const int labelScale = reading::labelScaleFor(shownScale);
  // The marker moves a fraction of a pixel per UI frame while flying: redraw (and upload) the slice
  // only when it has moved half a pixel or turned about a degree.
  const double quantum = 0.5 * plane.pixelMm;
  const bool caliperHere = caliper_.view == i, regionHere = region_.view == i;
  SliceKey key{
      oblique ? -2 : g.sliceIndex,
      window_,
      glm::round(pose.position / quantum),
      glm::round(pose.forward * 50.0),
      picked,
      measurement.from,
      measurement.to,
      &volume,
      oblique ? reading::SliceDisplay{} : display_[i],
      labelScale,
      glm::round(plane.centre / quantum),
      glm::round(plane.normal * 200.0),
      glm::round(plane.right * 200.0),
      caliperHere ? caliper_.from : std::nullopt,
      caliperHere ? caliper_.to : std::nullopt,
      regionHere ? region_.centre : std::nullopt,
      regionHere && region_.shape ? std::optional<glm::dvec3>(region_.shape->semiAxisA) : std::nullopt,
      regionHere && region_.shape ? std::optional<glm::dvec3>(region_.shape->semiAxisB) : std::nullopt};
  if (!(key == keys_[i]) || !textures_[size_t(i)].image) {
    BaseSlice& base = bases_[i];
    if (base.sliceIndex != key.sliceIndex || !(base.window == window_) || base.volume != &volume ||
        !(base.display == key.display) || base.planeCentre != key.planeCentre ||
        base.planeNormal != key.planeNormal || base.planeRight != key.planeRight) {
      base.image =
          oblique ? reading::renderOblique(volume, plane, window_) : reading::renderSlice(volume, g, window_);
      if (cleansedScan && !oblique)
        reading::drawMaskOutline(
            base.image, g, volume, *scene.cleansedMask,
            [](uint8_t m) { return m == kCleansedFluid || m == kCleansedLevel; }, reading::kCleansedColour);
      base.sliceIndex = key.sliceIndex;
      base.window = window_;
      base.volume = &volume;
      base.display = key.display;
      base.planeCentre = key.planeCentre, base.planeNormal = key.planeNormal,
      base.planeRight = key.planeRight;
    }
    auto image = std::make_shared<Image>(base.image);
    const double fov = lens.projection == Projection::Perspective ? lens.verticalFovDeg : 10.0;
    if (!oblique) {
      reading::drawCameraMarker(*image, reading::cameraMarker(g, pose.position, pose.forward, fov, 25.0));
    } else if (!centre_) {  // the plane through the camera: its position only
      reading::CameraMarker m;
      m.position = plane.toPixel(pose.position);
      reading::drawCameraMarker(*image, m);
    }
    if (picked) reading::drawCrosshair(*image, plane.toPixel(*picked), 8, reading::kPickColour);
    if (measurement.from) {
      const glm::dvec2 a = plane.toPixel(*measurement.from);
      reading::drawCrosshair(*image, a, 4, reading::kMeasureColour);
      if (measurement.to)
        reading::drawLine(*image, a, plane.toPixel(*measurement.to), reading::kMeasureColour);
    }
    if (caliperHere && caliper_.from) {
      const glm::dvec2 a = plane.toPixel(*caliper_.from);
      reading::drawCrosshair(*image, a, 4, reading::kCaliperColour);
      if (caliper_.to) {
        const glm::dvec2 b = plane.toPixel(*caliper_.to);
        reading::drawCrosshair(*image, b, 4, reading::kCaliperColour);
        reading::drawLine(*image, a, b, reading::kCaliperColour);
      }
    }
    if (regionHere && region_.centre) {
      const glm::dvec2 c = plane.toPixel(*region_.centre);
      reading::drawCrosshair(*image, c, 3, reading::kRegionColour);
      if (region_.shape) reading::drawEllipse(*image, plane, *region_.shape, reading::kRegionColour);
    }
    reading::drawOrientationLabels(*image, oblique ? plane.labels() : g.labels(), labelScale);
    textures_[size_t(i)] = {overlayMarker(i), std::move(image), ++textureSerial_};
    keys_[i] = key;
  }
  const Image& image = *textures_[size_t(i)].image;
  char title[112];
  if (oblique)
    std::snprintf(title, sizeof title, "Oblique (perpendicular to the view)%s###slice3",
                  offset_[3] ? " (scrolled)" : "");
  else
    std::snprintf(title, sizeof title, "%s  %d/%d%s###slice%d", kAxisTitles[i], g.sliceIndex + 1,
                  g.sliceCount, offset_[i] ? " (scrolled)" : "", i);
  ImGui::SetNextWindowPos(ImVec2(float(rect.x), float(rect.y)), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(float(rect.width), float(rect.height)), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(1.0f);
  ImGui::Begin(title, nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float lineH = ImGui::GetTextLineHeightWithSpacing();
  const WindowRect fit =
      letterbox(image.width, image.height, {0, 0, int(avail.x), std::max(1, int(avail.y - lineH))});
  ImGui::SetCursorPosX(ImGui::GetCursorPosX() + float(fit.x));
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::Image(textures_[size_t(i)].marker, ImVec2(float(fit.width), float(fit.height)));
  const bool hovered = ImGui::IsItemHovered();
  rects_[i] = {int(origin.x), int(origin.y), fit.width, fit.height};
  if (!oblique) geometries_[i] = g;
  planes_[i] = plane;
  // The caliper's length and the region's statistics beside them, in screen text.
  ImDrawList* draw = ImGui::GetWindowDrawList();
  auto toScreen = [&](const glm::dvec3& world) {
    const glm::dvec2 p = plane.toPixel(world);
    return ImVec2(origin.x + float(p.x * fit.width / std::max(1, image.width)),
                  origin.y + float(p.y * fit.height / std::max(1, image.height)));
  };
  // Beside the mark: right of it, else left of it when that runs off the view; kept in the window.
  const ImVec2 windowMin = ImGui::GetWindowPos();
  const ImVec2 windowMax(windowMin.x + ImGui::GetWindowSize().x, windowMin.y + ImGui::GetWindowSize().y);
  auto label = [&](ImVec2 mark, float halfWidth, const char* text, ImU32 colour) {
    const ImVec2 size = ImGui::CalcTextSize(text);
    ImVec2 at(mark.x + halfWidth + 6, mark.y - 0.5f * size.y);
    if (at.x + size.x > windowMax.x) at.x = mark.x - halfWidth - 6 - size.x;
    if (at.x < windowMin.x) {  // no room beside it: above it, else below
      at = ImVec2(mark.x - 0.5f * size.x, mark.y - halfWidth - 6 - size.y);
      if (at.y < windowMin.y) at.y = mark.y + halfWidth + 6;
    }
    at.x = std::clamp(at.x, windowMin.x, std::max(windowMin.x, windowMax.x - size.x));
    at.y = std::clamp(at.y, windowMin.y, std::max(windowMin.y, windowMax.y - size.y));
    draw->AddRectFilled(ImVec2(at.x - 2, at.y - 1), ImVec2(at.x + size.x + 2, at.y + size.y + 1),
                        IM_COL32(0, 0, 0, 170));
    draw->AddText(at, colour, text);
  };
  if (caliperHere && caliper_.to) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f mm", caliper_.lengthMm);
    label(toScreen(*caliper_.to), 4.0f, text, IM_COL32(255, 150, 40, 255));
  }
  if (regionHere && region_.shape) {
    char text[96];
    const reading::RegionStats& r = region_.stats;
    std::snprintf(text, sizeof text, "%.0f HU (SD %.0f)\n%.0f to %.0f, %.0f mm2", r.meanHu, r.sdHu, r.minHu,
                  r.maxHu, r.areaMm2);
    const ImVec2 c = toScreen(region_.shape->centre),
                 a = toScreen(region_.shape->centre + region_.shape->semiAxisA),
                 b = toScreen(region_.shape->centre + region_.shape->semiAxisB);
    label(c, std::abs(a.x - c.x) + std::abs(b.x - c.x), text, IM_COL32(255, 90, 200, 255));
  }
  const ImGuiIO& io = ImGui::GetIO();
  if (hovered) {
    const glm::dvec2 pixel(double(io.MousePos.x - origin.x) * image.width / std::max(1, fit.width),
                           double(io.MousePos.y - origin.y) * image.height / std::max(1, fit.height));
    const glm::dvec3 world = plane.toWorld(pixel);
    if (!oblique) {
      if (auto v = reading::voxelUnder(volume, g, pixel))
        ImGui::Text("HU %d at voxel %d, %d, %d", int(v->hu), v->voxel.x, v->voxel.y, v->voxel.z);
      else
        ImGui::Text(" ");
    } else if (auto hu = reading::huInside(volume, world)) {
      ImGui::Text("HU %.0f at %.1f, %.1f, %.1f mm", *hu, world.x, world.y, world.z);
    } else {
      ImGui::Text(" ");
    }
    if (ImGui::IsMouseClicked(0) && (marks.seeding || io.KeyShift)) {
      const glm::ivec3 voxel(glm::round(volume.voxelOf(world)));
      if (plane.contains(pixel) && !glm::any(glm::lessThan(voxel, glm::ivec3(0))) &&
          !glm::any(glm::greaterThanEqual(voxel, volume.dims)))
        clicked({SliceClick::Kind::Seed, i, plane, world, voxel});
      else
        message_ = "Outside the scan: click gas inside it to seed a segment";
    } else if (ImGui::IsMouseClicked(0) && plane.contains(pixel)) {
      sliceClicked(i, plane, world, *scene.volume, clicked);
    }
    if (io.MouseWheel != 0) offset_[i] += io.MouseWheel > 0 ? 1 : -1;
    if (ImGui::IsMouseDragging(1)) {
      window_ = window_.dragged(io.MouseDelta.x, io.MouseDelta.y);
      windowPreset_ = -1;
    }
    const char* click = "Click: move the camera here";
    switch (tool_) {
      case SliceTool::MoveCamera:
        break;
      case SliceTool::Pick:
        click = "Click: pick this point (every slice re-centres on it)";
        break;
      case SliceTool::Caliper:
        click = "Click twice: the distance in mm in this slice";
        break;
      case SliceTool::Region:
        click = "Click the centre, then the edge: HU mean, SD, min, max and area inside";
        break;
    }
    if (marks.seeding)
      ImGui::SetTooltip(
          "Click gas: fly the gas region there as a segment (Esc: stop seeding)\n"
          "Wheel: next slice\nRight-drag: window (width) and level");
    else
      ImGui::SetTooltip(
          "%s\nShift+click gas: fly the gas region there as a segment\nWheel: next slice\n"
          "Right-drag: window (width) and level",
          click);
  } else {
    ImGui::Text("W %.0f L %.0f", window_.width, window_.level);
  }
  ImGui::End();
}

void SliceColumn::sliceClicked(int view, const reading::ObliqueSlice& plane, const glm::dvec3& world,
                               const Volume& volume, const std::function<void(const SliceClick&)>& clicked) {
  char text[160];
  switch (tool_) {
    case SliceTool::MoveCamera:
      for (int& o : offset_) o = 0;
      centre_.reset();  // the slices follow the camera to where it goes
      clicked({SliceClick::Kind::MoveCamera, view, plane, world, {}});
      return;
    case SliceTool::Pick:
      clicked({SliceClick::Kind::Pick, view, plane, world, {}});
      return;
    case SliceTool::Caliper:
      if (caliper_.view != view || !caliper_.from || caliper_.to) {
        caliper_ = {view, world, std::nullopt, 0.0};
        message_ = "Caliper: click the second point";
        return;
      }
      caliper_.to = world;
      caliper_.lengthMm = reading::caliperMm(*caliper_.from, world, plane.normal);
      std::snprintf(text, sizeof text, "Caliper %.1f mm", caliper_.lengthMm);
      message_ = text;
      return;
    case SliceTool::Region:
      if (region_.view != view || !region_.centre || region_.shape) {
        region_ = {view, world, std::nullopt, {}};
        message_ = "Region: click its edge";
        return;
      }
      region_.shape =
          reading::ellipseFromClicks(*region_.centre, world, plane.right, plane.down, circleRegion_);
      region_.stats = reading::regionStats(volume, *region_.shape, plane.pixelMm);
      std::snprintf(text, sizeof text, "Region: mean %.1f HU, SD %.1f, min %.0f, max %.0f, area %.1f mm2",
                    region_.stats.meanHu, region_.stats.sdHu, region_.stats.minHu, region_.stats.maxHu,
                    region_.stats.areaMm2);
      message_ = text;
      return;
  }
}

void SliceColumn::drawTools(const LoadReport& scan) {
  ImGui::Separator();
  ImGui::Text("Patient frame %s%s, position %s", toString(scan.patientFrame),
              scan.frameAssumed ? " (assumed)" : "", scan.patientPosition.c_str());
  tooltip(("How the scan's world axes point on the patient, as its reader found it: " +
           (scan.frameSource.empty() ? std::string("no source") : scan.frameSource) +
           ". Position: DICOM PatientPosition (HFS head first supine, HFP head first prone, FFS feet first "
           "supine, ...), unknown when the file has none")
              .c_str());
  for (int i = 0; i < 3; ++i) {
    ImGui::PushID(i);
    const char* shortNames[3] = {"Ax", "Cor", "Sag"};
    ImGui::Text("%-3s", shortNames[i]);
    tooltip(kAxisTitles[i]);
    ImGui::SameLine();
    if (ImGui::SmallButton("Flip H")) display_[i] = display_[i].flippedOnScreenHorizontally();
    tooltip("Mirror this slice view left-right on screen (the letters follow)");
    ImGui::SameLine();
    if (ImGui::SmallButton("Flip V")) display_[i] = display_[i].flippedOnScreenVertically();
    tooltip("Mirror this slice view top-bottom on screen (the letters follow)");
    ImGui::SameLine();
    if (ImGui::SmallButton("Rot 90")) display_[i] = display_[i].rotatedClockwise();
    tooltip("Turn this slice view a quarter turn clockwise (the letters follow)");
    if (!(display_[i] == reading::SliceDisplay{})) {
      ImGui::SameLine();
      if (ImGui::SmallButton("Reset")) display_[i] = {};
      tooltip("Back to the radiological convention");
    }
    ImGui::PopID();
  }
  ImGui::Text("Click on a slice:");
  int tool = int(tool_);
  const char* tools[] = {"Move camera", "Pick", "Caliper", "Region"};
  const char* toolTips[] = {
      "The camera goes to the point clicked (kept in the lumen); the slices follow it",
      "Pick the point clicked: every slice re-centres on it (as a click on the 3-D wall)",
      "Two clicks on one slice: their distance in mm in that slice's plane",
      "Click the centre, then the edge: the HU mean, SD, min and max inside and its area"};
  for (int t = 0; t < 4; ++t) {
    if (t % 2) ImGui::SameLine();  // two a row: the panel is narrow
    if (ImGui::RadioButton(tools[t], tool == t)) tool_ = SliceTool(t);
    tooltip(toolTips[t]);
  }
  if (tool_ == SliceTool::Region) {
    ImGui::Checkbox("Circle", &circleRegion_);
    tooltip("On: a circle through the second click; off: an ellipse with its axes along the image edges");
  }
  if (caliper_.to) {
    ImGui::Text("Caliper %.1f mm (%s)", caliper_.lengthMm,
                caliper_.view == 3 ? "oblique" : kAxisTitles[caliper_.view]);
    ImGui::SameLine();
    if (ImGui::SmallButton("Clear##caliper")) caliper_ = {};
  }
  if (region_.shape) {
    const reading::RegionStats& r = region_.stats;
    ImGui::Text("Region %.1f mm2: mean %.1f HU, SD %.1f", r.areaMm2, r.meanHu, r.sdHu);
    ImGui::Text("  min %.0f, max %.0f HU (%zu samples)", r.minHu, r.maxHu, r.samples);
    ImGui::SameLine();
    if (ImGui::SmallButton("Clear##region")) region_ = {};
  }
  if (centre_) {
    ImGui::Text("Slices through the pick");
    if (ImGui::SmallButton("Follow camera")) {
      centre_.reset();
      for (int& o : offset_) o = 0;
    }
    tooltip("The slices go back to passing through the camera");
  }
  ImGui::Checkbox("Oblique view", &showOblique_);
  tooltip(
      "A fourth slice: the plane through the pick (or the camera) perpendicular to the viewing direction");
}

}  // namespace corridor::ui
