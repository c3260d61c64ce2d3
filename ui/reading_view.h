#pragma once
// The reading tools in the viewer window: three slice views beside the 3-D view, picking and
// measuring by clicking the 3-D view, findings and bookmarks with fly-to, wall coverage with its
// tint, the help overlay, and the session file. The logic lives in corridor_reading (ui/reading/);
// this class is its ImGui face, in parts: the slice column (slice_column.h), the gas segment jobs
// (segment_jobs.h), the coverage build (coverage_tracker.h), the session keeper (session_keeper.h) and
// the panel section (reading_panel.cpp); here the 3-D picking, the overlays and the glue. ViewerApp owns
// one when ViewerConfig::reading is set and calls it at fixed points of its frame; it never makes a GL
// call (slice images go out as OverlayTextures).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/lumen/gas_segments.h"
#include "renderer/camera.h"
#include "renderer/cell_grid.h"
#include "ui/fly_camera.h"
#include "ui/lumen_guard.h"
#include "ui/overlay_texture.h"
#include "ui/reading/coverage_tracker.h"
#include "ui/reading/oblique_slice.h"
#include "ui/reading/picking.h"
#include "ui/reading/reading_session.h"
#include "ui/reading/segment_jobs.h"
#include "ui/reading/session_file.h"
#include "ui/reading/session_keeper.h"
#include "ui/reading/slice_column.h"
#include "ui/reading/slice_measurements.h"
#include "ui/reading/slice_view.h"
#include "ui/reading/translucency.h"
#include "ui/reading/wall_coverage.h"
#include "ui/render_worker.h"
#include "ui/viewer_scene.h"

namespace corridor::ui {

struct ReadingOptions {
  std::string sessionPath;  // --session: loaded at start when it exists, written by Save
  // "" = no autosave; ending in '/': a folder, the file inside it named for the scan
  // (reading::autosaveFileName), so the next open of the same scan finds it; else this very file.
  std::string autosavePath = reading::defaultAutosaveDir();
  // The reader can answer questions (the window). false (headless): a session of another scan is
  // refused (fatalError()), an autosave found is reported on stderr, never applied unasked.
  bool canAsk = true;
  bool trackCoverage = true;
  bool tintUnseen = false;   // start with unseen wall tinted in the 3-D view
  bool synchronous = false;  // wait for the coverage build (headless runs stay deterministic)
  // "Mark finding" also writes the 3-D view on screen to <report base>-finding-<id>.png, which the
  // exported report shows.
  bool findingScreenshots = true;
  bool listSegments = true;  // find the scan's gas segments (in the background) for the panel's list
  std::string transferFile;  // the --tf file of the scene's transfer function, for the session; "" preset
};

// The viewer's own panel settings a session keeps and restores.
struct ViewerPanelSettings {
  std::string renderMode = "auto";  // auto | preview | exact | basic
  bool shading = true;
  double renderScale = 0.5;
  std::string transfer = "scene";  // scene | colon | bronchus
  double shiftHu = 0;
  bool showPanel = true;
  double autopilotSpeedMmPerS = 15.0;
  // Restoring only: the scene's transfer function as the session recorded it (from its --tf file or
  // preset); empty: keep the scene's. The viewer makes it the scene's function ("Scene" in the panel).
  std::vector<ControlPoint> sceneTfPoints;
  std::string sceneTfNote;     // why, for the panel: "transfer function from the session (FILE)"
  std::optional<Camera> lens;  // restoring only: projection and field of view to use
};

// What the viewer hands the reading tools each UI frame.
struct ReadingFrame {
  const ViewerScene* scene = nullptr;
  const FinishedFrame* shown = nullptr;
  Pose pose;
  Camera lens;
  const LumenGuard* guard = nullptr;
  std::shared_ptr<const CellGrid> cells;  // of the frame on screen; null before classification
  int windowW = 0, windowH = 0;
  float panelWidth = 0;  // 0 when the panel is hidden
  double nowS = 0;       // UI clock, seconds
  ViewerPanelSettings panel;
};

class ReadingView {
 public:
  explicit ReadingView(ReadingOptions options);
  ~ReadingView();  // cancels the segment searches and waits for them
  ReadingView(const ReadingView&) = delete;
  ReadingView& operator=(const ReadingView&) = delete;

  // Where the 3-D image goes: between the panel and the slice column, or the whole window right of
  // the panel when the slices are hidden (V).
  WindowRect viewArea(int windowW, int windowH, float panelWidth) const;
  // A new frame reached the screen: coverage counts its first hits; with the tint on, `frame.image`
  // is replaced by a copy with the wall no earlier frame had seen tinted.
  void frameShown(FinishedFrame& frame);
  // The picture on screen (`shown`, the last frame given to frameShown) redone when the translucency
  // view changed since (turned on or off, a new pick, another radius): `shown.image` is replaced and
  // true returned, and the viewer shows it under a new serial. False: nothing changed.
  bool restyleShown(FinishedFrame& shown);
  // Every UI frame, between ImGui::NewFrame and Render: slice windows, 3-D overlays, help.
  void draw(const ReadingFrame& frame);
  // The panel's "Reading" section (inside the panel window).
  void drawPanelSection(const ReadingFrame& frame);

  // Input the viewer did not give ImGui: a left click (press and release within a few pixels) in the
  // 3-D view picks; returns true when it used the event.
  bool mouseDown(int button, double x, double y);
  bool mouseUp(int button, double x, double y);
  // F1, Escape, M (measure), V (slices), N (mark a finding at the pick), O (its morphology), C (the
  // study's C-RADS), Ctrl+S (save), Ctrl+E (export), Ctrl+Q; '?' arrives as a character. True when used.
  bool key(int key, bool ctrl);
  bool character(unsigned codepoint);

  // Writes the findings report (ui/reading/findings_report.h, what `corridor findings` writes) as
  // <report base>-report.html with its images and <report base>-report.json (the "Export findings"
  // button, Ctrl+E). Finds the whole-colon path first (seconds). The outcome goes to message().
  void exportFindings();

  // Segments. Fly list entry `index` (its centerline is computed in the background the first time),
  // or seed the gas region holding `voxel` as a segment (tissue and the air around the body are
  // refused in message()). Both return at once; the path arrives through takePathChange().
  void flySegment(size_t index);
  void seedSegment(const glm::ivec3& voxel);
  // Back to the scan's own centerline (the automatic one, or the scene's --path): the panel's
  // "Whole colon" entry. The autopilot flies it from its start; no-op before the scan has one.
  void flyScanCenterline();
  // The scan's own path as last seen in the scene while no segment's path stood in for it; empty
  // until the scan has one.
  const std::vector<glm::dvec3>& scanCenterline() const { return segments_.scanCenterline(); }
  const std::vector<SegmentEntry>& segments() const { return segments_.segments(); }
  int activeSegment() const {
    return segments_.activeSegment();
  }  // index into segments(), -1: the scan's centerline
  bool segmentWorkRunning() const { return segments_.running(); }
  bool seeding() const { return seeding_; }  // "seed" mode: a click on a slice seeds instead of moving

  // Set by the tools; the viewer applies and clears them.
  std::optional<Camera> takeCameraMove();
  std::optional<PathChange> takePathChange();
  // Once, when the first scan is on screen after a session file was read: the panel settings it holds.
  std::optional<ViewerPanelSettings> takeRestoredPanel();
  // A camera move, path change or restored panel is waiting to be taken (the view is not final yet).
  bool changesPending() const { return cameraMove_ || segments_.pathChangePending() || restoredPanel_; }
  bool quitRequested() const { return keeper_.quitConfirmed(); }
  // Ctrl+Q, the window's close button (canAsk) or a scripted close (not canAsk): quits at once when
  // nothing is unsaved; else asks (Save and quit / Quit / Cancel), or, when no answer can be given,
  // writes the autosave first and quits.
  void requestClose(bool canAsk);
  // Headless only: why the run cannot go on (a session of another scan), one line; else "".
  const std::string& fatalError() const { return keeper_.fatalError(); }
  // The autosave of this scan held work when the scan was opened: offered until restored (Enter or
  // the button) or discarded. While offered, it is not overwritten.
  bool autosaveOffered() const { return keeper_.autosaveOffered(); }
  void restoreAutosave();
  void discardAutosave();
  const std::string& autosaveFile() const { return keeper_.autosaveFile(); }  // "" before the scan is in
  // Writes the autosave now with what is on screen (also done on quit and when the view goes away);
  // returns the error, "" when written or when there is no autosave.
  std::string flushAutosave();
  bool quitPending() const {
    return keeper_.quitAsked() && !keeper_.quitConfirmed();
  }  // the "Quit?" question is open

  const std::vector<OverlayTexture>& textures() const { return slices_.textures(); }
  const reading::ReadingSession& session() const { return keeper_.session(); }
  const reading::Measurement& measurement() const { return measurement_; }
  const std::optional<glm::dvec3>& picked() const { return picked_; }
  // The translucency view (T): around the pick, the wall coloured by what lies behind it.
  bool translucencyOn() const { return translucency_; }
  const reading::TranslucencySettings& translucencySettings() const { return translucencySettings_; }
  const reading::WallCoverage* coverage() const { return coverage_.coverage(); }
  bool helpVisible() const { return showHelp_; }
  bool slicesVisible() const { return slices_.shown(); }
  const std::string& message() const { return message_; }
  // Where slice i (0 axial, 1 coronal, 2 sagittal) was drawn last frame, in window pixels, and its
  // geometry: a click at rect.x + pixel.x * rect.width / geometry.width (likewise y) hits slice pixel
  // `pixel`.
  const WindowRect& sliceRect(int i) const { return slices_.rect(i); }  // i 0..3 (3: the oblique view)
  const reading::SliceGeometry& sliceGeometry(int i) const { return slices_.geometry(i); }  // i 0..2
  // View i's image <-> world mapping as drawn last, any of the four views (the oblique view's is its own).
  const reading::ObliqueSlice& slicePlane(int i) const { return slices_.plane(i); }
  // Where the slices pass: the last pick (3-D or on a slice), or empty: through the camera.
  const std::optional<glm::dvec3>& sliceCentre() const { return slices_.centre(); }
  SliceTool sliceTool() const { return slices_.tool(); }
  void setSliceTool(SliceTool tool) { slices_.setTool(tool); }
  bool circleRegion() const { return slices_.circleRegion(); }
  void setCircleRegion(bool circle) { slices_.setCircleRegion(circle); }
  // The fourth view: the plane through the slice centre perpendicular to the viewing direction.
  bool obliqueVisible() const { return slices_.obliqueShown(); }
  void setObliqueVisible(bool shown) { slices_.setObliqueShown(shown); }
  const SliceCaliper& caliper() const { return slices_.caliper(); }
  const SliceRegion& region() const { return slices_.region(); }
  // Flip and rotation of slice view i (the panel's Flip H / Flip V / Rotate 90 buttons; saved in the
  // session).
  const reading::SliceDisplay& sliceDisplay(int i) const { return slices_.display(i); }
  void setSliceDisplay(int i, const reading::SliceDisplay& display) { slices_.setDisplay(i, display); }

 private:
  void applyRestore();  // the session read: camera, panel, measurement and segment
  void answered(SessionKeeper::Answer answer);
  void syncSession(const ReadingFrame& frame);
  void drawSegmentList();
  void draw3dOverlay();
  void drawHelp();
  void pick3d(double x, double y);
  // The shown frame's picture with the translucency view over it (the picture itself when it is off).
  std::shared_ptr<const Image> withTranslucency(const std::shared_ptr<const Image>& picture) const;
  void drawTranslucencyControls();
  void drawFindingReportFields();  // each finding's morphology, the study's C-RADS categories
  void sliceClicked(const SliceClick& click, const ReadingFrame& frame);
  void moveToSlicePoint(const ReadingFrame& frame, const reading::ObliqueSlice& plane,
                        const glm::dvec3& world);
  void pickAt(const glm::dvec3& world);  // the pick, and the slices re-centred on it
  void clearPick();
  void markFinding(const Camera& camera);
  void cycleMorphology();       // O: the last finding's morphology, in turn
  void cycleColonicCategory();  // C: the study's C-RADS colonic category, in turn ("" suggested, C0..C4)
  Camera currentCamera(const ReadingFrame& frame) const;

  ReadingOptions options_;
  std::string message_;
  Camera lastCamera_;  // the camera of the last frame drawn (N marks a finding with it)
  // What the findings report needs of the scene (set when a scan arrives).
  TransferFunction reportTransfer_ = TransferFunction::colonoscopyPreset();
  LoadReport reportLoad_;
  std::string reportName_;
  double nowS_ = 0;
  CoverageTracker coverage_;
  SessionKeeper keeper_;
  SliceColumn slices_;
  SegmentJobs segments_;
  bool showHelp_ = false, measuring_ = false, seeding_ = false;
  reading::Measurement measurement_;
  std::optional<glm::dvec3> picked_;
  char note_[256] = {};
  std::optional<Camera> cameraMove_;
  std::optional<ViewerPanelSettings> restoredPanel_;
  std::shared_ptr<const Volume> volume_;  // the scene's, kept alive for the coverage and picking
  std::shared_ptr<const Volume> scan_;    // the scan as read (ViewerScene::unsubtracted, else volume_)
  // The 3-D frame on screen, for picking: its camera frame and where it was drawn.
  std::shared_ptr<const Image> shownImage_;
  Camera shownCamera_;
  WindowRect shownRect_;
  std::optional<glm::dvec2> pressAt_;
  // The translucency view: on or off, its settings, the shown picture before it was applied, what the
  // picture on screen was made with, and the class behind the pick (from the pick's own ray).
  bool translucency_ = false;
  reading::TranslucencySettings translucencySettings_;
  std::shared_ptr<const Image> shownBase_;
  struct TranslucencyKey {  // what the picture on screen was coloured with; all empty when it is not
    bool on = false;
    std::optional<glm::dvec3> picked;
    reading::TranslucencySettings settings;
    bool operator==(const TranslucencyKey&) const = default;
  };
  TranslucencyKey translucencyKey() const;
  TranslucencyKey shownTranslucency_;
  std::string pickProfile_;  // "soft tissue (mean 38 HU, max 52 HU, 1-6 mm behind)"; "" unknown
};

}  // namespace corridor::ui
