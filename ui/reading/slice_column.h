#pragma once
// The slice column of the reading layout: the axial, coronal and sagittal views (and the optional
// oblique view perpendicular to the viewing direction) right of the 3-D view, with their window and
// level, flips, scrolling, the 2-D caliper and HU region, and the panel's slice tools. A slice image
// is redone only when its plane, window or marks change; the windowed slice under the marks only when
// the plane or window does. Drawn with ImGui; the images go out as OverlayTextures (no GL call here).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "io/volume_io.h"
#include "renderer/camera.h"
#include "ui/fly_camera.h"
#include "ui/overlay_texture.h"
#include "ui/reading/oblique_slice.h"
#include "ui/reading/picking.h"
#include "ui/reading/reading_session.h"
#include "ui/reading/slice_measurements.h"
#include "ui/reading/slice_view.h"
#include "ui/viewer_scene.h"

namespace corridor::ui {

// Window pixels, origin top-left.
struct WindowRect {
  int x = 0, y = 0, width = 0, height = 0;
  bool contains(double px, double py) const {
    return px >= x && py >= y && px < x + width && py < y + height;
  }
};

// The letterboxed rectangle of an image inside area (window pixels, top-left origin).
WindowRect letterbox(int imageW, int imageH, const WindowRect& area);

// What a left click on a slice view does (the panel's "Click on a slice" choice).
enum class SliceTool {
  MoveCamera,  // the camera goes there (kept in the lumen); the slices follow the camera
  Pick,        // picks the point: all slices re-centre on it, as a 3-D pick does
  Caliper,     // two clicks: their distance in mm in the slice plane
  Region,      // two clicks: centre, then the edge of an ellipse (or circle): HU mean, SD, min, max, area
};

// The 2-D caliper and HU region, on the view (0 axial, 1 coronal, 2 sagittal, 3 oblique) they were drawn on.
struct SliceCaliper {
  int view = -1;
  std::optional<glm::dvec3> from, to;  // world mm, in the view's plane
  double lengthMm = 0;                 // reading::caliperMm, once `to` is set
};
struct SliceRegion {
  int view = -1;
  std::optional<glm::dvec3> centre;            // the first click
  std::optional<reading::PlaneEllipse> shape;  // after the second
  reading::RegionStats stats;
};

// What the 3-D side shows on every slice: the pick, the 3-D measurement, and whether a click seeds.
struct SliceMarks {
  const std::optional<glm::dvec3>* picked = nullptr;
  const reading::Measurement* measurement = nullptr;
  bool seeding = false;  // a click seeds a segment (as Shift+click always does)
};

// A click on a slice the column does not handle itself (caliper and region it does).
struct SliceClick {
  enum class Kind { MoveCamera, Pick, Seed } kind = Kind::Pick;
  int view = 0;
  reading::ObliqueSlice plane;  // of the view clicked
  glm::dvec3 world{0.0};        // world mm, in the plane
  glm::ivec3 voxel{0};          // Seed: the voxel clicked
};

class SliceColumn {
 public:
  explicit SliceColumn(std::string& message);  // outcomes (caliper, region) replace `message`

  // The settings a session keeps: window, preset, slices and the oblique view shown, flips; and (once
  // the scan is in, restorePlanes) where the slices pass and how far each view is scrolled.
  void restoreView(const reading::ViewSettings& view);
  void restorePlanes(const reading::ViewSettings& view);
  void saveView(reading::ViewSettings& view) const;
  // A new scan: images, scrolling and marks of the old one go.
  void forgetScan();
  // The slices pass through `world` (a pick) and are scrolled back to it; clearMarks: through the camera.
  void centreOn(const glm::dvec3& world);
  void clearMarks();  // the centre, caliper and region

  // Every UI frame while shown: the views stacked in the `column` pixels at the window's right edge.
  // `clicked` gets each click the column does not handle itself, at once (later views of the same
  // frame see its effect).
  void draw(const ViewerScene& scene, const Pose& pose, const Camera& lens, const SliceMarks& marks,
            int windowW, int windowH, int column, const std::function<void(const SliceClick&)>& clicked);
  // The panel's slice tools: patient frame, flips, click tool, caliper, region, oblique view.
  void drawTools(const LoadReport& scan);
  // The panel's slice window choice.
  void drawWindowChoice();

  bool shown() const { return showSlices_; }
  bool& shownFlag() { return showSlices_; }
  bool& cleansedFlag() { return slicesCleansed_; }  // the cleansed HU rather than the scan's

  const std::vector<OverlayTexture>& textures() const { return textures_; }
  const WindowRect& rect(int i) const { return rects_[i]; }
  const reading::SliceGeometry& geometry(int i) const { return geometries_[i]; }
  const reading::ObliqueSlice& plane(int i) const { return planes_[i]; }
  const std::optional<glm::dvec3>& centre() const { return centre_; }
  SliceTool tool() const { return tool_; }
  void setTool(SliceTool tool) { tool_ = tool; }
  bool circleRegion() const { return circleRegion_; }
  void setCircleRegion(bool circle) { circleRegion_ = circle; }
  bool obliqueShown() const { return showOblique_; }
  void setObliqueShown(bool shown) { showOblique_ = shown; }
  const SliceCaliper& caliper() const { return caliper_; }
  const SliceRegion& region() const { return region_; }
  const reading::SliceDisplay& display(int i) const { return display_[i]; }
  void setDisplay(int i, const reading::SliceDisplay& display) { display_[i] = display; }
  const reading::WindowLevel& window() const { return window_; }

 private:
  void drawSlice(int index, const ViewerScene& scene, const Pose& pose, const Camera& lens,
                 const SliceMarks& marks, const WindowRect& rect,
                 const std::function<void(const SliceClick&)>& clicked);
  // By the click tool: the caliper and region here, moving the camera and picking by `clicked`.
  void sliceClicked(int view, const reading::ObliqueSlice& plane, const glm::dvec3& world,
                    const Volume& volume, const std::function<void(const SliceClick&)>& clicked);
  void resetScroll();

  std::string& message_;
  reading::WindowLevel window_ = reading::windowPreset("colon");
  int windowPreset_ = 3;              // index into windowPresets(); -1 custom
  int offset_[4] = {0, 0, 0, 0};      // planes scrolled away from the slice centre's
  reading::SliceDisplay display_[3];  // flips and rotation of each view (panel, session)
  std::vector<OverlayTexture> textures_;
  uint64_t textureSerial_ = 0;
  struct SliceKey {  // what a slice image depends on: redrawn only when it changes
    int sliceIndex = -1;
    reading::WindowLevel window;
    glm::dvec3 position{0.0}, forward{0.0};
    std::optional<glm::dvec3> picked, from, to;
    const Volume* volume = nullptr;
    reading::SliceDisplay display;
    int labelScale = 1;
    glm::dvec3 planeCentre{0.0}, planeNormal{0.0}, planeRight{0.0};  // rounded
    std::optional<glm::dvec3> caliperFrom, caliperTo, regionCentre, regionA, regionB;
    bool operator==(const SliceKey&) const = default;
  };
  SliceKey keys_[4];
  // The windowed slice without overlays, redone only when the plane or the window changes (flying
  // moves the marker every frame, the plane every voxel).
  struct BaseSlice {
    int sliceIndex = -1;
    reading::WindowLevel window;
    const Volume* volume = nullptr;
    reading::SliceDisplay display;
    glm::dvec3 planeCentre{0.0}, planeNormal{0.0}, planeRight{0.0};  // the oblique view's, rounded
    Image image;
  };
  BaseSlice bases_[4];
  WindowRect rects_[4];
  reading::SliceGeometry geometries_[3];
  reading::ObliqueSlice planes_[4];
  std::optional<glm::dvec3> centre_;
  SliceTool tool_ = SliceTool::MoveCamera;
  bool circleRegion_ = true, showOblique_ = false;
  SliceCaliper caliper_;
  SliceRegion region_;
  bool showSlices_ = true;
  bool slicesCleansed_ = false;  // with tagged fluid cleansed: the slices show the cleansed HU
};

}  // namespace corridor::ui
