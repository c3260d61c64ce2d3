// The reading layout in the viewer window, drawn through OSMesa and compared with baselines
// (tests/reading/baselines; CORRIDOR_UPDATE_BASELINES=1 rewrites them): the four-view layout, the
// slices' camera marker after a flight, a measurement, the coverage tint, the help overlay and the
// findings list restored from a session file.
#include <gtest/gtest.h>
#include <imgui.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/geometric.hpp>
#include <memory>
#include <sstream>

#include "baseline_compare.h"
#include "io/scene/phantom_colon.h"
#include "io/volume_io.h"
#include "reading_test_config.h"
#include "small_colon_scene.h"
#include "ui/reading/session_file.h"
#include "ui/viewer_app.h"
#ifndef SAVE_AND_QUIT_AT
#define SAVE_AND_QUIT_AT "230 232"
#endif
#include "ui/viewer_run.h"

namespace corridor::ui {
namespace {

const ViewerScene& colonScene() {
  static const ViewerScene scene = makeSmallColonScene();
  return scene;
}

void expectMatchesBaseline(const Rgba8Image& image, const std::string& name) {
  EXPECT_MATCHES_BASELINE(image, std::string(CORRIDOR_READING_BASELINES) + "/" + name,
                          test::screenshotTolerance());
}

RunOptions window(const std::string& script = "") {
  RunOptions r;
  r.windowWidth = 720;
  r.windowHeight = 420;
  if (!script.empty()) r.script = parseEventScript(script);
  return r;
}

std::unique_ptr<ViewerApp> run(const ViewerConfig& config, const RunOptions& options, Rgba8Image& image) {
  auto app = std::make_unique<ViewerApp>(colonScene(), config);
  image = runOffscreen(*app, options);
  return app;
}

// A NIfTI-1 file of `v`'s samples in file order whose sform mirrors x and y: the same patient as `v`
// read in LPS, stored the way NIfTI (RAS) writers store it.
void writeRasTwinNifti(const std::string& path, const Volume& v) {
  std::string h(352, '\0');
  auto put = [&](size_t at, const auto& value) { std::memcpy(h.data() + at, &value, sizeof value); };
  put(0, int32_t(348));
  const int16_t dim[8] = {3, int16_t(v.dims.x), int16_t(v.dims.y), int16_t(v.dims.z), 1, 1, 1, 1};
  put(40, dim);
  put(70, int16_t(4));   // int16
  put(72, int16_t(16));  // bitpix
  const float pixdim[8] = {1, float(v.spacing.x), float(v.spacing.y), float(v.spacing.z), 1, 1, 1, 1};
  put(76, pixdim);
  put(108, 352.0f);      // vox_offset
  put(112, 1.0f);        // scl_slope
  put(254, int16_t(1));  // sform_code
  const float srow[3][4] = {{-float(v.spacing.x), 0, 0, -float(v.origin.x)},
                            {0, -float(v.spacing.y), 0, -float(v.origin.y)},
                            {0, 0, float(v.spacing.z), float(v.origin.z)}};
  put(280, srow);
  std::memcpy(h.data() + 344, "n+1", 4);
  std::ofstream f(path, std::ios::binary);
  f << h;
  f.write(reinterpret_cast<const char*>(v.hu.data()), std::streamsize(v.hu.size() * sizeof(int16_t)));
}

// The panel's and drag-and-drop's path (ViewerApp::requestLoad): a MetaImage (LPS) and its NIfTI twin
// with an upper-case extension (RAS) of one patient give each slice view the scan's own frame, the
// same letters and the same pixels; a flip or rotation turns both alike.
TEST(ReadingViewer, ScansOpenedFromThePanelGetTheirOwnFrameAndShowTheSameLetters) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "corridor_reading_frames";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string mha = (dir / "colon.mha").string(), nii = (dir / "TWIN.NII").string();
  saveVolumeMha(mha, *colonScene().volume, false);
  writeRasTwinNifti(nii, *colonScene().volume);
  const Camera lps = colonScene().startCamera;
  auto mirrored = [](glm::dvec3 p) { return glm::dvec3(-p.x, -p.y, p.z); };
  Camera ras = lps;
  ras.position = mirrored(lps.position), ras.forward = mirrored(lps.forward), ras.up = mirrored(lps.up);
  std::vector<Image> slices[2];
  for (int scan = 0; scan < 2; ++scan) {
    for (int turned = 0; turned < 2; ++turned) {
      ViewerConfig config = readingConfig();
      config.readingOptions.listSegments = false;
      config.loadDefaults.startPose = (scan == 0 ? lps : ras).pose();
      config.loadDefaults.pathFile.clear();
      auto app = std::make_unique<ViewerApp>(ViewerScene{}, config);
      if (turned)
        app->reading()->setSliceDisplay(
            1, reading::SliceDisplay{}.rotatedClockwise().flippedOnScreenHorizontally());
      app->requestLoad(scan == 0 ? mha : nii);
      RunOptions r = window();
      r.seconds = 0.4;
      runOffscreen(*app, r);
      ASSERT_FALSE(app->loading());
      ASSERT_EQ(app->scene().name, scan == 0 ? mha : nii);
      const PatientFrame expected = scan == 0 ? PatientFrame::LPS : PatientFrame::RAS;
      EXPECT_EQ(app->scene().report.patientFrame, expected);
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(app->reading()->sliceGeometry(i).frame, expected);
        ASSERT_TRUE(app->reading()->textures()[size_t(i)].image);
        slices[scan].push_back(*app->reading()->textures()[size_t(i)].image);
      }
      const reading::OrientationLabels coronal = app->reading()->sliceGeometry(1).labels();
      if (turned)
        EXPECT_EQ(coronal, (reading::OrientationLabels{'S', 'I', 'R', 'L'}));
      else
        EXPECT_EQ(coronal, (reading::OrientationLabels{'R', 'L', 'S', 'I'}));
    }
  }
  ASSERT_EQ(slices[0].size(), slices[1].size());
  for (size_t i = 0; i < slices[0].size(); ++i) {
    SCOPED_TRACE("slice image " + std::to_string(i));
    ASSERT_EQ(slices[0][i].width, slices[1][i].width);
    ASSERT_EQ(slices[0][i].height, slices[1][i].height);
    size_t differing = 0;
    for (size_t b = 0; b < slices[0][i].rgba.size(); ++b)
      differing += std::abs(int(slices[0][i].rgba[b]) - int(slices[1][i].rgba[b])) > 1;
    EXPECT_EQ(differing, 0u);
  }
  std::filesystem::remove_all(dir);
}

TEST(ReadingScreenshot, FourViewLayoutSharesTheWindow) {
  Rgba8Image image;
  auto app = run(readingConfig(), window(), image);
  // The 3-D view lies between the panel and the slice column, not under either.
  const WindowRect& area = app->viewArea();
  EXPECT_EQ(area.x, 270);
  EXPECT_GT(area.width, 200);
  EXPECT_LT(area.x + area.width, 720 - 100);
  ASSERT_TRUE(app->shown().image);
  EXPECT_EQ(app->shown().image->width, area.width / 2);
  expectMatchesBaseline(image, "reading_layout.png");
}

TEST(ReadingScreenshot, SlicesShowTheCameraMarkerAfterAScriptedFlight) {
  Rgba8Image image;
  const glm::dvec3 start = colonScene().startCamera.position;
  auto app = run(readingConfig(), window("0.0 key_press SPACE\n1.5 key_press SPACE\n"), image);
  EXPECT_GT(glm::length(app->pose().position - start), 10.0);  // the autopilot flew
  ASSERT_TRUE(app->reading()->coverage());
  EXPECT_GT(app->reading()->coverage()->seenShare(), 0.0);
  expectMatchesBaseline(image, "reading_after_flight.png");
}

TEST(ReadingScreenshot, TheSameScriptedFlightCountsTheSameWallEveryRun) {
  // Headless, with flight frames at a fixed scale, the frames shown are a function of the script:
  // two runs see the same wall cells and show the same share (before the fixed scale, the frame
  // budget's timing made it 9.56 to 9.71 % from run to run).
  const std::string script = "0.0 key_press SPACE\n1.5 key_press SPACE\n";
  Rgba8Image image;
  auto first = run(readingConfig(), window(script), image);
  ASSERT_TRUE(first->reading()->coverage());
  const reading::CoverageRecord seen = first->reading()->coverage()->record();
  const double share = first->reading()->coverage()->seenShare();
  first.reset();  // one ViewerApp at a time: each owns the (global) ImGui context
  auto second = run(readingConfig(), window(script), image);
  ASSERT_TRUE(second->reading()->coverage());
  EXPECT_FALSE(seen.seenRuns.empty());
  EXPECT_TRUE(second->reading()->coverage()->record() == seen);
  EXPECT_EQ(second->reading()->coverage()->seenShare(), share);
}

TEST(ReadingScreenshot, TwoClicksMeasureInThreeDAndOnTheSlices) {
  Rgba8Image image;
  auto app =
      run(readingConfig(),
          window("0.1 key_press M\n0.2 mouse_move 420 170\n0.3 click\n0.5 mouse_move 500 280\n0.6 click\n"),
          image);
  const reading::Measurement& m = app->reading()->measurement();
  ASSERT_TRUE(m.complete());
  EXPECT_GT(m.lengthMm(), 2.0);
  EXPECT_LT(m.lengthMm(), 80.0);
  ASSERT_TRUE(app->reading()->picked());
  expectMatchesBaseline(image, "reading_measurement.png");
}

TEST(ReadingScreenshot, CoverageTintMarksUnseenWall) {
  // Fly 1.5 s forward, then drag the view round by 180 degrees (0.005 rad per pixel): looking back,
  // the far sides of the folds passed were never seen, and the tint marks them.
  const std::string script =
      "0.0 key_press SPACE\n1.5 key_press SPACE\n1.6 mouse_move 400 200\n1.7 mouse_down\n1.8 mouse_move 714 "
      "200\n"
      "1.9 mouse_move 1028 200\n2.0 mouse_up\n";
  ViewerConfig tinted = readingConfig();
  tinted.readingOptions.tintUnseen = true;
  // One ViewerApp at a time: each owns the (global) ImGui context.
  Rgba8Image image, plain;
  auto app = run(tinted, window(script), image);
  const WindowRect area = app->viewArea();
  const double seen = app->reading()->coverage()->seenShare();
  app.reset();
  run(readingConfig(), window(script), plain);
  ASSERT_EQ(image.rgba.size(), plain.rgba.size());
  size_t differing = 0;
  for (int y = area.y; y < area.y + area.height; ++y)
    for (int x = area.x; x < area.x + area.width; ++x) {
      const size_t p = (size_t(y) * size_t(image.width) + size_t(x)) * 4;
      differing += image.rgba[p + 1] != plain.rgba[p + 1];
    }
  EXPECT_GT(differing, size_t(area.width * area.height / 50));
  EXPECT_GT(seen, 0.0);
  EXPECT_LT(seen, 0.5);
  expectMatchesBaseline(image, "reading_coverage_tint.png");
}

TEST(ReadingScreenshot, HelpOverlayOpensWithF1AndClosesWithEscape) {
  Rgba8Image image, closed;
  auto app = run(readingConfig(), window("0.1 key_press F1\n"), image);
  EXPECT_TRUE(app->reading()->helpVisible());
  expectMatchesBaseline(image, "reading_help.png");
  app.reset();  // one ViewerApp (ImGui context) at a time
  auto again = run(readingConfig(), window("0.1 key_press F1\n0.3 key_press ESCAPE\n"), closed);
  EXPECT_FALSE(again->reading()->helpVisible());
}

TEST(ReadingScreenshot, FindingsListComesBackFromTheSessionFile) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "corridor_reading_screenshot_session.json").string();
  reading::ReadingSession s;
  s.camera = colonScene().startCamera;
  s.view.renderMode = "exact";  // as readingConfig() has it, so only the list differs from the layout shot
  reading::Finding f;
  f.positionMm = colonScene().path[20];
  f.sizeMm = 6.2;
  f.note = "sessile polyp";
  f.camera = colonScene().startCamera;
  s.addFinding(f);
  f.sizeMm = 0;
  f.note = "check on the slices";
  s.addFinding(f);
  s.bookmarks.push_back({"sigmoid", colonScene().startCamera});
  reading::saveSession(path, s);
  ViewerConfig config = readingConfig();
  config.readingOptions.sessionPath = path;
  Rgba8Image image;
  auto app = run(config, window(), image);
  EXPECT_EQ(app->reading()->session().findings, s.findings);
  EXPECT_EQ(app->reading()->session().bookmarks, s.bookmarks);
  std::filesystem::remove(path);
  expectMatchesBaseline(image, "reading_findings.png");
}

TEST(ReadingViewer, CtrlQQuitsAtOnceWhenSavedAndAsksFirstWhenFindingsAreNot) {
  Rgba8Image image;
  auto app = run(readingConfig(), window("0.1 key_down CTRL\n0.2 key_press Q\n0.3 key_up CTRL\n"), image);
  EXPECT_TRUE(app->quitRequested());
  EXPECT_FALSE(app->reading()->quitPending());
  app.reset();
  // A click in the 3-D view picks a wall point, the panel's "Mark finding" button (at this window
  // size, left column) records it; it is not in any session file, so Ctrl+Q asks instead of quitting.
  app = run(readingConfig(),
            window("0.1 mouse_move 420 170\n0.2 click\n0.4 mouse_move 55 145\n0.5 click\n"
                   "0.7 key_down CTRL\n0.8 key_press Q\n0.9 key_up CTRL\n"),
            image);
  ASSERT_EQ(app->reading()->session().findings.size(), 1u);
  EXPECT_EQ(app->reading()->session().findings[0].positionMm, *app->reading()->picked());
  EXPECT_FALSE(app->quitRequested());
  EXPECT_TRUE(app->reading()->quitPending());
  app.reset();
  // Escape closes the question and the reading goes on (the finding still unsaved).
  app = run(readingConfig(),
            window("0.1 mouse_move 420 170\n0.2 click\n0.4 mouse_move 55 145\n0.5 click\n"
                   "0.7 key_down CTRL\n0.8 key_press Q\n0.9 key_up CTRL\n1.0 key_press ESCAPE\n"),
            image);
  EXPECT_FALSE(app->reading()->quitPending());
  EXPECT_FALSE(app->quitRequested());
  EXPECT_EQ(app->reading()->session().findings.size(), 1u);
}

// Escape leaves the seeding mode the panel's checkbox turned on.
TEST(ReadingViewer, EscapeLeavesSeedingMode) {
  Rgba8Image image;
  // The "Seed a segment on a slice" checkbox, under the segment list at this window size.
  auto app = run(readingConfig(), window("0.1 mouse_move 16 283\n0.2 click\n"), image);
  EXPECT_TRUE(app->reading()->seeding());
  app.reset();
  app =
      run(readingConfig(),
          window("0.1 mouse_move 16 283\n0.2 click\n0.4 mouse_move 400 300\n0.5 key_press ESCAPE\n"), image);
  EXPECT_FALSE(app->reading()->seeding());
}

TEST(ReadingViewer, ClickingASliceMovesTheCameraThereInTheLumen) {
  Rgba8Image image;
  auto app = run(readingConfig(), window(), image);
  // 6 mm toward the patient's left of the camera, on the axial slice: still inside the lumen (radius
  // over 13 mm), so the camera goes exactly there.
  const glm::dvec3 start = app->pose().position;
  const reading::SliceGeometry g = app->reading()->sliceGeometry(0);
  const WindowRect r = app->reading()->sliceRect(0);
  ASSERT_GT(r.width, 0);
  glm::dvec3 target = start;
  target.x += 6.0;
  const glm::dvec2 pixel = g.toPixel(target);
  const double x = r.x + pixel.x * r.width / g.width, y = r.y + pixel.y * r.height / g.height;
  app.reset();
  char script[128];
  std::snprintf(script, sizeof script, "0.1 mouse_move %.2f %.2f\n0.2 click\n", x, y);
  app = run(readingConfig(), window(script), image);
  const glm::dvec3 moved = app->pose().position;
  EXPECT_NEAR(moved.x, target.x, 1.5 * g.pixelMm * g.width / r.width);  // within a screen pixel or so
  EXPECT_NEAR(moved.y, target.y, 1.5 * g.pixelMm * g.height / r.height);
  EXPECT_NEAR(moved.z, g.planeMm(), 1e-9);  // in the slice's plane
  EXPECT_LT(colonScene().volume->at(int(std::lround(colonScene().volume->voxelOf(moved).x)),
                                    int(std::lround(colonScene().volume->voxelOf(moved).y)),
                                    int(std::lround(colonScene().volume->voxelOf(moved).z))),
            -800);
}

// Window point of a world point on view i as it was drawn.
glm::dvec2 onView(const ReadingView& r, int i, const glm::dvec3& world) {
  const reading::ObliqueSlice& plane = r.slicePlane(i);
  const WindowRect& rect = r.sliceRect(i);
  const glm::dvec2 p = plane.toPixel(world);
  return {rect.x + p.x * rect.width / plane.width, rect.y + p.y * rect.height / plane.height};
}

// Clicks at window points, then the mouse moved off the slices (no tooltip in the picture).
std::string clicks(const std::vector<glm::dvec2>& at, double from = 0.1) {
  std::ostringstream script;
  for (const glm::dvec2& p : at) {
    script << from << " mouse_move " << p.x << " " << p.y << "\n" << from + 0.1 << " click\n";
    from += 0.4;  // not a double click
  }
  script << from << " mouse_move 500 500\n";
  return script.str();
}

// A larger window than window(), so the 2-D tools' marks read in the baselines.
RunOptions largeWindow(const std::string& script = "") {
  RunOptions r = window(script);
  r.windowWidth = 960;
  r.windowHeight = 600;
  return r;
}

std::unique_ptr<ViewerApp> runWith(const ViewerConfig& config, const RunOptions& options, Rgba8Image& image,
                                   const std::function<void(ReadingView&)>& setup) {
  auto app = std::make_unique<ViewerApp>(colonScene(), config);
  setup(*app->reading());
  image = runOffscreen(*app, options);
  return app;
}

TEST(ReadingScreenshot, APickInThreeDReCentresEverySliceOnIt) {
  Rgba8Image image;
  auto app =
      run(readingConfig(), largeWindow("0.2 mouse_move 528 243\n0.3 click\n0.5 mouse_move 560 590\n"), image);
  const ReadingView& r = *app->reading();
  ASSERT_TRUE(r.picked()) << r.message();
  ASSERT_TRUE(r.sliceCentre());
  EXPECT_EQ(*r.sliceCentre(), *r.picked());
  const Volume& v = *colonScene().volume;
  for (int i = 0; i < 3; ++i) {
    const reading::SliceGeometry& g = r.sliceGeometry(i);
    EXPECT_LE(std::abs(g.distanceFromPlane(*r.picked())), 0.5 * v.spacing[g.normalAxis] + 1e-9) << i;
  }
  // The pick is on the wall ahead, not where the camera is: the axial plane left the camera's.
  EXPECT_NE(r.sliceGeometry(0).sliceIndex,
            reading::SliceGeometry::through(v, reading::SliceAxis::Axial, app->pose().position).sliceIndex);
  expectMatchesBaseline(image, "reading_recentred.png");
}

TEST(ReadingScreenshot, CaliperOnASliceMeasuresMillimetresInItsPlane) {
  Rgba8Image image;
  auto first = run(readingConfig(), largeWindow(), image);
  const glm::dvec3 c = first->pose().position;
  const glm::dvec3 a = c + glm::dvec3(-9, 0, 0), b = c + glm::dvec3(9, 4, 0);  // 18.44 mm apart
  const std::string script = clicks({onView(*first->reading(), 0, a), onView(*first->reading(), 0, b)});
  const double pixelMm = first->reading()->sliceGeometry(0).pixelMm *
                         first->reading()->sliceGeometry(0).width / first->reading()->sliceRect(0).width;
  first.reset();
  auto app = runWith(readingConfig(), largeWindow(script), image,
                     [](ReadingView& r) { r.setSliceTool(SliceTool::Caliper); });
  const SliceCaliper& caliper = app->reading()->caliper();
  ASSERT_TRUE(caliper.to) << app->reading()->message();
  EXPECT_EQ(caliper.view, 0);
  EXPECT_NEAR(caliper.lengthMm, glm::length(b - a), 2.0 * pixelMm);  // within a screen pixel at each end
  EXPECT_NEAR(caliper.from->z, caliper.to->z, 1e-9);                 // both in the axial plane
  EXPECT_EQ(app->pose().position, c);                                // the camera stayed
  expectMatchesBaseline(image, "reading_caliper.png");
}

TEST(ReadingScreenshot, RegionOnASliceGivesItsHuStatisticsAndArea) {
  Rgba8Image image;
  auto first = run(readingConfig(), largeWindow(), image);
  const glm::dvec3 c = first->pose().position + glm::dvec3(0, 0, 0);
  const std::string script =
      clicks({onView(*first->reading(), 1, c), onView(*first->reading(), 1, c + glm::dvec3(10, 0, 0))});
  const double pixelMm = first->reading()->sliceGeometry(1).pixelMm *
                         first->reading()->sliceGeometry(1).width / first->reading()->sliceRect(1).width;
  first.reset();
  auto app = runWith(readingConfig(), largeWindow(script), image, [](ReadingView& r) {
    r.setSliceTool(SliceTool::Region);
    r.setCircleRegion(true);
  });
  const SliceRegion& region = app->reading()->region();
  ASSERT_TRUE(region.shape) << app->reading()->message();
  EXPECT_EQ(region.view, 1);
  const double radius = glm::length(region.shape->semiAxisA);
  EXPECT_NEAR(radius, 10.0, 1.5 * pixelMm);
  EXPECT_NEAR(region.stats.areaMm2, M_PI * radius * radius, 1e-9);
  // The statistics are those of the plain function on the same circle; a circle of 10 mm around the
  // camera in the lumen is mostly gas.
  const reading::RegionStats again =
      reading::regionStats(*colonScene().volume, *region.shape, app->reading()->sliceGeometry(1).pixelMm);
  EXPECT_EQ(region.stats.samples, again.samples);
  EXPECT_EQ(region.stats.meanHu, again.meanHu);
  EXPECT_GT(region.stats.samples, 50u);
  EXPECT_LT(region.stats.minHu, -800);
  EXPECT_LE(region.stats.minHu, region.stats.meanHu);
  EXPECT_LE(region.stats.meanHu, region.stats.maxHu);
  expectMatchesBaseline(image, "reading_region.png");
}

TEST(ReadingScreenshot, ObliqueViewIsPerpendicularToTheViewThroughThePick) {
  Rgba8Image image;
  auto app =
      runWith(readingConfig(), largeWindow("0.2 mouse_move 528 243\n0.3 click\n0.5 mouse_move 560 590\n"),
              image, [](ReadingView& r) { r.setObliqueVisible(true); });
  const ReadingView& r = *app->reading();
  ASSERT_TRUE(r.picked());
  const reading::ObliqueSlice& oblique = r.slicePlane(3);
  EXPECT_NEAR(glm::dot(oblique.normal, glm::normalize(app->pose().forward)), 1.0, 1e-9);
  EXPECT_NEAR(oblique.distanceFromPlane(*r.picked()), 0.0, 1e-9);
  const glm::dvec2 mid = oblique.toPixel(*r.picked());
  EXPECT_NEAR(mid.x, oblique.width / 2.0, 1e-9);
  EXPECT_GT(r.sliceRect(3).height, 0);
  EXPECT_LT(r.sliceRect(0).y + r.sliceRect(0).height, r.sliceRect(1).y + 1);  // four views share the column
  expectMatchesBaseline(image, "reading_oblique.png");
}

TEST(ReadingViewer, SessionRestoresTheViewerPanelSettings) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "corridor_reading_panel_session.json").string();
  reading::ReadingSession s;
  s.camera = colonScene().startCamera;
  s.camera.position += glm::dvec3(0, 0, 4);
  s.view.renderMode = "preview";
  s.view.shading = false;
  s.view.renderScale = 0.25;
  s.view.window = {1500, -600};
  s.view.windowPreset = "lung";
  s.transfer.name = "bronchus";
  s.transfer.shiftHu = 25;
  // The scene's own function as a --tf file had it (not the scene's preset), the panel hidden, a
  // slower autopilot, a narrower lens and the phantom's second gas segment (a voxel on its axis).
  const std::vector<ControlPoint> fileTf = {
      {-1000, 0, 0, 0, 0}, {-600, 0, 0.9, 0.5, 0.4}, {-300, 1, 0.9, 0.6, 0.5}};
  s.transfer.file = "soft.tf";
  s.transfer.points = fileTf;
  s.view.showPanel = false;
  s.view.autopilotSpeedMmPerS = 7.5;
  s.camera.verticalFovDeg = 60;
  ColonPhantomOptions o;
  o.dims = {125, 75, 100};
  const GasPocket pocket = *makeColonPhantom(o).gasPocket;
  s.segment = {true, glm::ivec3(glm::round(colonScene().volume->voxelOf(0.5 * (pocket.a + pocket.b))))};
  reading::saveSession(path, s);
  ViewerConfig config = readingConfig();
  config.readingOptions.sessionPath = path;
  Rgba8Image image;
  auto app = run(config, window(), image);
  std::filesystem::remove(path);
  EXPECT_EQ(app->mode(), ViewMode::Preview);
  EXPECT_NEAR(glm::length(app->pose().position - s.camera.position), 0.0, 1e-9);
  const FrameRequest r = app->currentRequest(10.0, app->viewArea().width, app->viewArea().height);
  EXPECT_FALSE(r.settings.shading);
  EXPECT_EQ(r.settings.width, int(std::lround(app->viewArea().width * 0.25)));
  EXPECT_EQ(r.tf, TransferFunction::bronchoscopyPreset().shifted(25));
  EXPECT_EQ(app->scene().tf, TransferFunction(fileTf));
  EXPECT_NE(app->scene().tfNote.find("soft.tf"), std::string::npos) << app->scene().tfNote;
  EXPECT_FALSE(app->reading()->session().view.showPanel);
  EXPECT_EQ(app->viewArea().x, 0);  // no panel left of the 3-D view
  EXPECT_EQ(app->autopilot().settings.speedMmPerS, 7.5);
  EXPECT_EQ(r.camera.verticalFovDeg, 60);
  // The segment is found again and its centerline is the autopilot's path; the camera stays put.
  ASSERT_EQ(app->reading()->activeSegment(), 1);
  EXPECT_EQ(app->scene().path, app->reading()->segments()[1].centerline->points);
  EXPECT_FALSE(app->autopilot().playing());
  EXPECT_NEAR(glm::length(app->pose().position - s.camera.position), 0.0, 1e-9);
  // And what the viewer now shows is what the session says again.
  const reading::ReadingSession& now = app->reading()->session();
  EXPECT_EQ(now.view.renderMode, "preview");
  EXPECT_EQ(now.transfer.name, "bronchus");
  EXPECT_EQ(now.view.windowPreset, "lung");
  EXPECT_EQ(now.view.window, s.view.window);
  EXPECT_EQ(now.transfer.points, fileTf);
  EXPECT_EQ(now.transfer.file, "soft.tf");  // this run had no --tf of its own: the session's is kept
  EXPECT_TRUE(now.segment.chosen);
  EXPECT_EQ(now.segment.voxel, app->reading()->segments()[1].segment.seedVoxel);
  EXPECT_EQ(now.view.autopilotSpeedMmPerS, 7.5);
}

TEST(ReadingViewer, MarkingAFindingSavesItsViewAndTheReportShowsIt) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "corridor_reading_report_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ViewerConfig config = readingConfig();
  config.readingOptions.findingScreenshots = true;
  config.readingOptions.sessionPath = (dir / "case.json").string();  // does not exist yet: a new reading
  Rgba8Image image;
  auto app =
      run(config, window("0.1 mouse_move 420 170\n0.2 click\n0.4 mouse_move 55 145\n0.5 click\n"), image);
  ASSERT_EQ(app->reading()->session().findings.size(), 1u);
  const Rgba8Image shot = readPng((dir / "case-finding-1.png").string());
  ASSERT_TRUE(app->shown().image);
  EXPECT_EQ(shot.width, app->shown().image->width);
  EXPECT_EQ(shot.height, app->shown().image->height);
  // Export writes the findings report `corridor findings` writes: the page, its images, the JSON.
  app->reading()->exportFindings();
  std::ifstream in(dir / "case-report.html");
  std::stringstream report;
  report << in.rdbuf();
  EXPECT_NE(report.str().find("<h2>Finding 1"), std::string::npos) << app->reading()->message();
  EXPECT_NE(report.str().find("src=\"case-report-finding-1-3d.png\""), std::string::npos);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "case-report-finding-1-3d.png"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "case-report-finding-1-2d.png"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "case-report.json"));
  app.reset();
  std::filesystem::remove_all(dir);
}

TEST(ReadingViewer, AutosaveWritesTheSessionWhileFlying) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "corridor_reading_autosave_test.json").string();
  std::filesystem::remove(path);
  ViewerConfig config = readingConfig();
  config.readingOptions.autosavePath = path;
  Rgba8Image image;
  auto app = run(config, window("0.0 key_press SPACE\n2.5 key_press SPACE\n"), image);
  ASSERT_TRUE(std::filesystem::exists(path));
  reading::ReadingSession saved;
  reading::loadSession(path, saved);
  // Written at 2 s of flight: the camera had left the start, and the coverage is in it.
  EXPECT_GT(glm::length(saved.camera.position - colonScene().startCamera.position), 5.0);
  EXPECT_FALSE(saved.coverage.seenRuns.empty());
  EXPECT_EQ(saved.scanPath, colonScene().name);
  std::filesystem::remove(path);
}

// Distance from p to the segment a-b.
double distanceToSegment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
  return glm::length(p - (a + t * ab));
}

// The panel lists the phantom's two gas segments, largest first; clicking the second computes its
// centerline and the autopilot flies it: the camera is in the separate pocket, on its axis.
TEST(ReadingScreenshot, SegmentListFliesTheSecondSegment) {
  ColonPhantomOptions o;
  o.dims = {125, 75, 100};
  const GasPocket pocket = *makeColonPhantom(o).gasPocket;
  Rgba8Image image;
  // "Segment 2" is the third row under "Gas segments" at this window size (left column), after the
  // whole colon's entry.
  auto app =
      run(readingConfig(),
          window("0.1 mouse_move 60 262\n0.2 click\n1.2 key_press SPACE\n1.3 mouse_move 400 300\n"), image);
  const ReadingView& r = *app->reading();
  ASSERT_EQ(r.segments().size(), 2u);
  EXPECT_GT(r.segments()[0].segment.volumeMl, r.segments()[1].segment.volumeMl);
  EXPECT_NEAR(r.segments()[1].segment.volumeMl, pocket.volumeMl(), 0.2 * pocket.volumeMl());
  EXPECT_EQ(r.activeSegment(), 1);
  ASSERT_TRUE(r.segments()[1].centerline);
  EXPECT_EQ(app->scene().path, r.segments()[1].centerline->points);
  for (const glm::dvec3& p : app->scene().path)
    EXPECT_LT(distanceToSegment(p, pocket.a, pocket.b), pocket.radiusMm);
  EXPECT_LT(distanceToSegment(app->pose().position, pocket.a, pocket.b), pocket.radiusMm);
  EXPECT_GT(app->autopilot().arcLength(), 5.0);  // it flew a second before Space paused it
  EXPECT_FALSE(app->autopilot().playing());
  EXPECT_TRUE(r.session().segment.chosen);
  expectMatchesBaseline(image, "reading_segments.png");
}

// After a segment was picked, the list's first entry goes back to the scan's own centerline: the
// autopilot flies it from its start and the session no longer names a segment.
TEST(ReadingScreenshot, WholeColonEntryReturnsToTheScansCenterline) {
  ColonPhantomOptions o;
  o.dims = {125, 75, 100};
  const GasPocket pocket = *makeColonPhantom(o).gasPocket;
  Rgba8Image image;
  // Segment 2 (third row under "Gas segments"), one second of its flight, then "Whole colon" (first
  // row), half a second of the colon's flight and Space to pause it.
  auto app = run(readingConfig(),
                 window("0.1 mouse_move 60 262\n0.2 click\n1.2 mouse_move 60 228\n1.3 click\n"
                        "1.8 key_press SPACE\n1.9 mouse_move 400 300\n"),
                 image);
  const ReadingView& r = *app->reading();
  ASSERT_EQ(r.segments().size(), 2u);
  ASSERT_TRUE(r.segments()[1].centerline);  // segment 2 was flown before
  EXPECT_EQ(r.activeSegment(), -1);
  EXPECT_EQ(r.scanCenterline(), colonScene().path);
  EXPECT_EQ(app->scene().path, colonScene().path);
  EXPECT_NE(app->scene().path, r.segments()[1].centerline->points);
  // The colon was flown from its start for half a second: the camera is out of the pocket.
  EXPECT_GT(app->autopilot().arcLength(), 1.0);
  EXPECT_LT(app->autopilot().arcLength(), 30.0);
  EXPECT_GT(distanceToSegment(app->pose().position, pocket.a, pocket.b), pocket.radiusMm);
  EXPECT_FALSE(r.session().segment.chosen);
}

// Shift+click in gas on a slice seeds the region there (here the colon the camera is in: the list's
// first segment); Shift+click on tissue only says so in the status line, the path stays.
TEST(ReadingViewer, ShiftClickOnASliceSeedsTheGasRegionThereAndRefusesTissue) {
  Rgba8Image image;
  auto app = run(readingConfig(), window(), image);
  const reading::SliceGeometry g = app->reading()->sliceGeometry(0);
  const WindowRect rect = app->reading()->sliceRect(0);
  ASSERT_GT(rect.width, 0);
  const Volume& volume = *colonScene().volume;
  auto windowPoint = [&](const glm::dvec2& pixel) {
    return glm::dvec2(rect.x + (pixel.x + 0.5) * rect.width / g.width,
                      rect.y + (pixel.y + 0.5) * rect.height / g.height);
  };
  const glm::dvec2 inGas = windowPoint(g.toPixel(app->pose().position));
  // Tissue: walk right along the slice's row from the camera until the HU is soft tissue.
  std::optional<glm::dvec2> inTissue;
  for (glm::dvec2 p = g.toPixel(app->pose().position); p.x < g.width && !inTissue; p.x += 1.0)
    if (auto v = reading::voxelUnder(volume, g, p); v && v->hu > -100 && v->hu < 200)
      inTissue = windowPoint(p);
  ASSERT_TRUE(inTissue);
  app.reset();
  char script[256];
  std::snprintf(script, sizeof script,
                "0.1 key_down SHIFT\n0.2 mouse_move %.1f %.1f\n0.3 click\n0.4 key_up SHIFT\n", inTissue->x,
                inTissue->y);
  app = run(readingConfig(), window(script), image);
  EXPECT_NE(app->reading()->message().find("tissue"), std::string::npos) << app->reading()->message();
  EXPECT_EQ(app->reading()->activeSegment(), -1);
  EXPECT_EQ(app->scene().path, colonScene().path);
  app.reset();
  std::snprintf(script, sizeof script,
                "0.1 key_down SHIFT\n0.2 mouse_move %.1f %.1f\n0.3 click\n0.4 key_up SHIFT\n", inGas.x,
                inGas.y);
  app = run(readingConfig(), window(script), image);
  EXPECT_EQ(app->reading()->activeSegment(), 0) << app->reading()->message();
  ASSERT_EQ(app->reading()->segments().size(), 2u);  // the seeded region is the listed colon, not a third
  EXPECT_FALSE(app->reading()->segments()[0].seeded);
  ASSERT_TRUE(app->reading()->segments()[0].centerline);
  EXPECT_EQ(app->scene().path, app->reading()->segments()[0].centerline->points);
  EXPECT_TRUE(app->autopilot().playing());
}

// A scan file loads in the background (the scene, then its automatic centerline): the session's segment
// is restored on it, and the path flown at the end is the segment's, not the automatic centerline. (On
// this small scan both steps usually land in one UI frame, so this does not force the order in which
// the segment's path is put back over a centerline arriving later.)
TEST(ReadingViewer, SessionSegmentIsRestoredOnAScanLoadedInTheBackground) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "corridor_reading_scan_segment";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string scan = (dir / "colon.mha").string(), sessionPath = (dir / "s.json").string();
  saveVolumeMha(scan, *colonScene().volume);
  ColonPhantomOptions o;
  o.dims = {125, 75, 100};
  const GasPocket pocket = *makeColonPhantom(o).gasPocket;
  reading::ReadingSession s;
  s.camera = colonScene().startCamera;
  s.view.renderMode = "exact";
  s.segment = {true, glm::ivec3(glm::round(colonScene().volume->voxelOf(0.5 * (pocket.a + pocket.b))))};
  reading::saveSession(sessionPath, s);
  ViewerConfig config = readingConfig();
  config.readingOptions.sessionPath = sessionPath;
  auto app = std::make_unique<ViewerApp>(ViewerScene{}, config);
  SceneRequest request;
  request.volumePath = scan;
  app->startLoading(request);
  RunOptions r = window();
  r.seconds = 0.5;
  runOffscreen(*app, r);
  ASSERT_FALSE(app->loading());
  // The loader's centerline came in (its summary is in the status) ...
  EXPECT_NE(app->status().find("centerline"), std::string::npos) << app->status();
  // ... and the path flown is still the restored segment's.
  ASSERT_EQ(app->reading()->activeSegment(), 1) << app->reading()->message();
  EXPECT_EQ(app->scene().path, app->reading()->segments()[1].centerline->points);
  for (const glm::dvec3& p : app->scene().path)
    EXPECT_LT(distanceToSegment(p, pocket.a, pocket.b), pocket.radiusMm);
  app.reset();
  std::filesystem::remove_all(dir);
}

// The reading view alone, as the viewer drives it: a session's segment is restored once the scan is
// on screen; when the scan's automatic centerline replaces the scene's path afterwards (the loader's
// second step), the view hands the segment's path back, without moving the camera.
TEST(ReadingViewer, SegmentPathIsPutBackWhenTheScanCenterlineArrivesLater) {
  const std::string sessionPath =
      (std::filesystem::temp_directory_path() / "corridor_reading_put_back.json").string();
  ColonPhantomOptions o;
  o.dims = {125, 75, 100};
  const GasPocket pocket = *makeColonPhantom(o).gasPocket;
  reading::ReadingSession s;
  s.camera = colonScene().startCamera;
  s.segment = {true, glm::ivec3(glm::round(colonScene().volume->voxelOf(0.5 * (pocket.a + pocket.b))))};
  reading::saveSession(sessionPath, s);
  ReadingOptions options;
  options.sessionPath = sessionPath;
  options.autosavePath.clear();
  options.synchronous = true;
  options.trackCoverage = false;
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // as the viewer: no imgui.ini left behind
  ImGui::GetIO().DisplaySize = ImVec2(720, 420);
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  ImGui::GetIO().Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  {
    ReadingView view(options);
    ViewerScene scene = colonScene();
    scene.path.clear();  // the loader's first step: the scene without its centerline
    FinishedFrame none;
    auto draw = [&](double t) {
      ReadingFrame f;
      f.scene = &scene;
      f.shown = &none;
      f.pose = {s.camera.position, s.camera.forward, s.camera.up};
      f.lens = s.camera;
      f.windowW = 720;
      f.windowH = 420;
      f.nowS = t;
      ImGui::GetIO().DeltaTime = 1.0f / 30;
      ImGui::NewFrame();
      view.draw(f);
      ImGui::Render();
    };
    draw(0.0);
    std::optional<PathChange> restored = view.takePathChange();
    ASSERT_TRUE(restored) << view.message();
    EXPECT_FALSE(restored->fly);
    ASSERT_EQ(view.activeSegment(), 1);
    scene.path = restored->path;  // the viewer adopts it
    draw(0.1);
    EXPECT_FALSE(view.takePathChange());  // nothing to do while the segment's path is the scene's
    scene.path = colonScene().path;       // the loader's second step: the automatic centerline
    draw(0.2);
    std::optional<PathChange> back = view.takePathChange();
    ASSERT_TRUE(back);
    EXPECT_EQ(back->path, restored->path);
    EXPECT_FALSE(back->fly);
    for (const glm::dvec3& p : back->path)
      EXPECT_LT(distanceToSegment(p, pocket.a, pocket.b), pocket.radiusMm);
    // The centerline that arrived is still the one to go back to.
    EXPECT_EQ(view.scanCenterline(), colonScene().path);
    scene.path = back->path;
    draw(0.3);
    view.flyScanCenterline();
    std::optional<PathChange> whole = view.takePathChange();
    ASSERT_TRUE(whole);
    EXPECT_EQ(whole->path, colonScene().path);
    EXPECT_TRUE(whole->fly);
    EXPECT_EQ(view.activeSegment(), -1);
  }
  ImGui::DestroyContext();
  std::filesystem::remove(sessionPath);
}

// Work is never lost: a finding marked just before the window closes (a scripted close, which cannot
// answer "Quit?") is in the autosave, named for the scan in the state folder, and the next open of the
// same scan offers it back (Enter restores it).
TEST(ReadingViewer, AFindingMarkedJustBeforeTheWindowClosesIsInTheAutosaveAndOfferedNextTime) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "corridor_reading_close_test";
  std::filesystem::remove_all(dir);
  ViewerConfig config = readingConfig();
  config.readingOptions.autosavePath = dir.string() + "/";  // a folder: the file is named for the scan
  config.readingOptions.canAsk = false;
  const std::string autosave =
      (dir / reading::autosaveFileName(colonScene().name, reading::scanIdentityOf(*colonScene().volume)))
          .string();
  const std::string markThenClose = "0.1 mouse_move 420 170\n0.2 click\n0.4 mouse_move 55 145\n0.5 click\n";
  Rgba8Image image;
  // Closed in the very frame the button is released: the viewer goes away with the finding just marked.
  auto app = run(config, window(markThenClose + "0.5 close\n"), image);
  EXPECT_TRUE(app->quitRequested());
  app.reset();
  reading::ReadingSession saved;
  reading::loadSession(autosave, saved);
  ASSERT_EQ(saved.findings.size(), 1u);
  EXPECT_TRUE(saved.identity.known());
  std::filesystem::remove(autosave);
  // Closed a frame later: the autosave is written before the run ends, while the viewer is still up.
  app = run(config, window(markThenClose + "0.6 close\n"), image);
  EXPECT_TRUE(app->quitRequested());
  ASSERT_EQ(app->reading()->session().findings.size(), 1u);
  reading::loadSession(autosave, saved);
  ASSERT_EQ(saved.findings.size(), 1u);
  EXPECT_EQ(saved.findings[0].positionMm, app->reading()->session().findings[0].positionMm);
  const reading::Finding marked = saved.findings[0];
  app.reset();
  // The next open of the scan offers it; while offered, the autosave is not replaced.
  app = run(config, window(), image);
  EXPECT_TRUE(app->reading()->autosaveOffered());
  EXPECT_TRUE(app->reading()->session().findings.empty());
  app.reset();
  reading::loadSession(autosave, saved);
  EXPECT_EQ(saved.findings.size(), 1u);
  // Enter restores it.
  app = run(config, window("0.1 key_press ENTER\n"), image);
  EXPECT_FALSE(app->reading()->autosaveOffered());
  ASSERT_EQ(app->reading()->session().findings.size(), 1u);
  EXPECT_EQ(app->reading()->session().findings[0], marked);
  app.reset();
  // Opened with a session of other findings and closed without answering the offer: the offered
  // autosave is kept beside the new one, not overwritten.
  reading::ReadingSession other;
  other.camera = colonScene().startCamera;
  reading::Finding elsewhere = marked;
  elsewhere.note = "from the session file";
  other.addFinding(elsewhere);
  config.readingOptions.sessionPath = (dir / "other.json").string();
  reading::saveSession(config.readingOptions.sessionPath, other);
  app = run(config, window("0.2 close\n"), image);
  EXPECT_TRUE(app->quitRequested());
  app.reset();
  reading::loadSession(autosave + ".previous", saved);
  ASSERT_EQ(saved.findings.size(), 1u);
  EXPECT_EQ(saved.findings[0], marked);
  reading::loadSession(autosave, saved);
  ASSERT_EQ(saved.findings.size(), 1u);
  EXPECT_EQ(saved.findings[0].note, "from the session file");
  std::filesystem::remove_all(dir);
}

// A session of another scan is refused when no one can answer (headless), and asked about in the
// window: its findings are neither shown as this scan's nor autosaved under its name meanwhile.
TEST(ReadingViewer, ASessionOfAnotherScanIsRefusedHeadlessAndAskedInTheWindow) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "corridor_reading_foreign_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  reading::ReadingSession other;
  other.identity = reading::scanIdentityOf(*colonScene().volume);
  other.identity.dims.z += 10;
  reading::Finding f;
  f.positionMm = colonScene().startCamera.position;
  f.camera = colonScene().startCamera;
  other.addFinding(f);
  const std::string sessionPath = (dir / "other.json").string();
  reading::saveSession(sessionPath, other);
  ViewerConfig config = readingConfig();
  config.readingOptions.sessionPath = sessionPath;
  config.readingOptions.canAsk = false;
  Rgba8Image image;
  try {
    run(config, window(), image);
    ADD_FAILURE() << "the session of another scan was opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("session file '" + sessionPath + "': recorded for a scan of"),
              std::string::npos)
        << e.what();
  }
  config.readingOptions.canAsk = true;
  config.readingOptions.autosavePath = (dir / "state").string() + "/";
  auto app = run(config, window(), image);
  EXPECT_EQ(app->reading()->session().findings.size(), 1u);  // held, not applied, until answered
  app.reset();
  EXPECT_FALSE(std::filesystem::exists(dir / "state"));  // nothing autosaved under this scan's name
  std::filesystem::remove_all(dir);
}

// "Save and quit" when the session cannot be written (here: a read-only file, refused on its mode bits
// also as root) stays open, says why and offers another place; the finding is still there.
TEST(ReadingViewer, SaveAndQuitStaysOpenWhenTheSaveFails) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "corridor_reading_save_fails_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string sessionPath = (dir / "case.json").string();
  reading::ReadingSession empty;
  empty.camera = colonScene().startCamera;  // the view the clicks below expect
  reading::saveSession(sessionPath, empty);
  std::filesystem::permissions(sessionPath, std::filesystem::perms::owner_read |
                                                std::filesystem::perms::group_read |
                                                std::filesystem::perms::others_read);
  ViewerConfig config = readingConfig();
  config.readingOptions.sessionPath = sessionPath;
  Rgba8Image image;
  // Mark a finding, Ctrl+Q (asks: it is not saved), then "Save and quit" in the question.
  auto app =
      run(config,
          window("0.1 mouse_move 420 170\n0.2 click\n0.4 mouse_move 55 145\n0.5 click\n"
                 "0.7 key_down CTRL\n0.8 key_press Q\n0.9 key_up CTRL\n1.0 mouse_move " SAVE_AND_QUIT_AT
                 "\n1.1 click\n1.4 mouse_move 300 380\n"),
          image);
  if (std::getenv("CORRIDOR_KEEP_TEST_IMAGES"))
    writePng("save_fails_question.png", image.width, image.height, image.rgba.data());
  EXPECT_FALSE(app->quitRequested());
  EXPECT_TRUE(app->reading()->quitPending());
  EXPECT_NE(app->reading()->message().find("read-only"), std::string::npos) << app->reading()->message();
  EXPECT_EQ(app->reading()->session().findings.size(), 1u);
  app.reset();
  std::filesystem::permissions(sessionPath, std::filesystem::perms::owner_all);
  std::filesystem::remove_all(dir);
}

// The window's close button asks exactly as Ctrl+Q does: at once when everything is saved, the
// question when a finding is not.
TEST(ReadingViewer, TheCloseButtonAsksAsCtrlQDoes) {
  Rgba8Image image;
  auto app = run(readingConfig(), window(), image);
  app->requestClose(true);
  EXPECT_TRUE(app->quitRequested());
  app.reset();  // one viewer (and ImGui context) at a time
  app = run(readingConfig(), window("0.1 mouse_move 420 170\n0.2 click\n0.4 mouse_move 55 145\n0.5 click\n"),
            image);
  ASSERT_EQ(app->reading()->session().findings.size(), 1u);
  app->requestClose(true);
  EXPECT_FALSE(app->quitRequested());
  EXPECT_TRUE(app->reading()->quitPending());
}

}  // namespace
}  // namespace corridor::ui

namespace corridor::ui {
namespace {

// A tagged scan: the cleansed volume replaces the scan on screen after the session was restored, and
// the reader's restored segment stays (the same scan, not a new one).
TEST(ReadingViewer, SessionSegmentSurvivesTheCleansedVolumeArriving) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "corridor_reading_tagged_segment";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string scan = (dir / "tagged.mha").string(), sessionPath = (dir / "s.json").string();
  ColonPhantomOptions o;
  o.dims = {125, 75, 100};
  o.tagging.enabled = true;
  const ColonPhantom phantom = makeColonPhantom(o);
  saveVolumeMha(scan, phantom.volume);
  const GasPocket pocket = *phantom.gasPocket;
  reading::ReadingSession s;
  s.camera = colonScene().startCamera;
  s.view.renderMode = "exact";
  s.segment = {true, glm::ivec3(glm::round(phantom.volume.voxelOf(0.5 * (pocket.a + pocket.b))))};
  reading::saveSession(sessionPath, s);
  ViewerConfig config = readingConfig();
  config.readingOptions.sessionPath = sessionPath;
  auto app = std::make_unique<ViewerApp>(ViewerScene{}, config);
  SceneRequest request;
  request.volumePath = scan;
  app->startLoading(request);
  RunOptions r = window();
  r.seconds = 0.5;
  runOffscreen(*app, r);
  ASSERT_FALSE(app->loading());
  EXPECT_NE(app->status().find("tagged fluid detected"), std::string::npos) << app->status();
  ASSERT_TRUE(app->scene().unsubtracted);
  EXPECT_NE(app->scene().volume, app->scene().unsubtracted);
  ASSERT_GE(app->reading()->activeSegment(), 0) << app->reading()->message();
  ASSERT_FALSE(app->scene().path.empty());
  for (const glm::dvec3& p : app->scene().path)
    EXPECT_LT(distanceToSegment(p, pocket.a, pocket.b), pocket.radiusMm);
  app.reset();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace corridor::ui

namespace corridor::ui {
namespace {

// A reading reopens where it was left: the camera (the autopilot stays paused, also when the scan's
// centerline arrives after the session was applied), the layout (panel hidden, oblique view shown)
// and the slices (their centre at the pick, a scrolled view, a flipped view, the window). The first
// run flies the autopilot, picks, scrolls and hides the panel through scripted input; what the viewer
// would save is written as the session and opened on the same scan again. (A session's window and
// level: SessionRestoresTheViewerPanelSettings.)
TEST(ReadingViewer, AReopenedSessionIsWhereItWasAndItsCameraStaysPut) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "corridor_reading_reopen_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string scan = (dir / "colon.mha").string(), sessionPath = (dir / "s.json").string();
  saveVolumeMha(scan, *colonScene().volume);
  SceneRequest request;
  request.volumePath = scan;
  ViewerConfig config = readingConfig();
  reading::ReadingSession saved;
  {
    auto app = std::make_unique<ViewerApp>(ViewerScene{}, config);
    app->startLoading(request);
    app->reading()->setSliceDisplay(1, reading::SliceDisplay{}.flippedOnScreenVertically());
    // Pick the wall, scroll the axial view two planes and hide the panel (Tab).
    RunOptions r = window(
        "0.6 mouse_move 420 170\n0.7 click\n"
        "0.9 mouse_move 615 70\n1.0 scroll 1\n1.1 scroll 1\n"
        "1.9 key_press TAB\n");
    r.seconds = 2.2;
    runOffscreen(*app, r);
    ASSERT_FALSE(app->loading());
    app->reading()->setObliqueVisible(true);
    RunOptions more = window();
    more.seconds = 0.1;
    runOffscreen(*app, more);  // the session follows what is on screen
    saved = app->reading()->session();
    ASSERT_TRUE(saved.view.sliceCentreMm.has_value());  // the pick
    EXPECT_EQ(*saved.view.sliceCentreMm, *app->reading()->picked());
    EXPECT_EQ(saved.view.sliceOffsets[0], 2);
    EXPECT_FALSE(saved.view.showPanel);
    EXPECT_TRUE(saved.view.showOblique);
    EXPECT_EQ(saved.view.sliceDisplays[1], reading::SliceDisplay{}.flippedOnScreenVertically());
    // The autopilot flew: the camera is not where the scan starts.
    EXPECT_GT(glm::length(saved.camera.position - app->scene().startCamera.position), 1.0);
  }
  reading::saveSession(sessionPath, saved);
  config.readingOptions.sessionPath = sessionPath;
  auto app = std::make_unique<ViewerApp>(ViewerScene{}, config);
  app->startLoading(request);
  // Looked at in steps over the first three seconds: the loader's centerline arrives meanwhile.
  for (double seconds : {0.3, 1.0, 1.7}) {  // 3 s in all
    RunOptions r = window();
    r.seconds = seconds;
    r.settle = false;
    runOffscreen(*app, r);
    EXPECT_EQ(app->pose().position, saved.camera.position) << "after " << seconds << " s more";
    EXPECT_EQ(app->pose().forward, saved.camera.forward);
    EXPECT_EQ(app->pose().up, saved.camera.up);
    EXPECT_FALSE(app->autopilot().playing());
  }
  ASSERT_FALSE(app->loading());
  EXPECT_NE(app->status().find("centerline"), std::string::npos) << app->status();
  EXPECT_FALSE(app->autopilot().path().empty());  // it has a path to fly when the reader asks
  const ReadingView& reading = *app->reading();
  EXPECT_EQ(reading.sliceCentre(), saved.view.sliceCentreMm);
  EXPECT_EQ(reading.sliceDisplay(1), saved.view.sliceDisplays[1]);
  EXPECT_TRUE(reading.obliqueVisible());
  EXPECT_TRUE(reading.slicesVisible());
  EXPECT_EQ(app->viewArea().x, 0);  // no panel left of the 3-D view
  EXPECT_EQ(reading.session().view, saved.view);
  EXPECT_EQ(reading.session().camera.position, saved.camera.position);
  app.reset();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace corridor::ui
