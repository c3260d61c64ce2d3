// Opening scans in the viewer: the loader thread, the bad-file path that must keep the current
// scene, the airway preset rule, the lumen guard's clearance in world mm, and the chest CT end to
// end (loaded, centerline in air, a frame rendered through OSMesa). Tests on ../shared/data skip
// with a message when it is absent.
#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>
#include <memory>
#include <thread>

#include "air_box.h"
#include "io/scene/centerline_follower.h"
#include "io/scene/phantom_colon.h"
#include "io/scene/scan_start.h"
#include "io/scene/scene_source.h"
#include "io/volume_io.h"
#include "small_colon_scene.h"
#include "ui/lumen_guard.h"
#include "ui/scene_loader.h"
#include "ui/viewer_app.h"
#include "ui/viewer_run.h"

namespace corridor::ui {
namespace {

namespace fs = std::filesystem;

const std::string kChestCt = std::string(CORRIDOR_SHARED_DATA) + "/chest-ct-dicom";

fs::path tempDir() {
  fs::path dir = fs::temp_directory_path() / ("corridor_scan_loading_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

ViewerConfig headlessConfig() {
  ViewerConfig c;
  c.synchronous = true;
  c.freezeTimings = true;
  c.renderWidth = c.renderHeight = 48;
  return c;
}

// ViewerApp::frame without a GL backend: ImGui only needs its font atlas built.
void buildFonts() {
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  ImGui::GetIO().Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
}

// Draws UI frames on the real clock until the load ends; returns the slowest frame in seconds.
double frameUntilLoaded(ViewerApp& app, double timeoutS = 60) {
  auto start = std::chrono::steady_clock::now();
  double slowest = 0, t = 0;
  while (app.loading() && t < timeoutS) {
    auto before = std::chrono::steady_clock::now();
    app.frame(t, 160, 120);
    double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count();
    // Once the scan is in, headless frames render it synchronously (while its centerline is still
    // being found); those frames wait for the renderer, not the loader, so only the frames before
    // count.
    if (app.loading() && !app.scene().volume) slowest = std::max(slowest, took);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  app.frame(t, 160, 120);
  return slowest;
}

void expectBadFileKeepsTheScene(const std::string& badPath, const std::string& expectedWords) {
  ViewerApp app(makeSmallColonScene(), headlessConfig());
  buildFonts();
  app.frame(0.0, 160, 120);
  ASSERT_TRUE(app.shown().image);
  const Volume* before = app.scene().volume.get();
  Pose poseBefore = app.pose();

  app.requestLoad(badPath);
  EXPECT_TRUE(app.loading());
  frameUntilLoaded(app);
  EXPECT_FALSE(app.loading());
  const std::string& error = app.lastLoadError();
  EXPECT_NE(error.find(badPath), std::string::npos) << error;
  EXPECT_NE(error.find(expectedWords), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << "one line: " << error;
  EXPECT_EQ(app.scene().volume.get(), before);  // the current scan stays loaded...
  EXPECT_EQ(app.pose().position, poseBefore.position);
  app.frame(10.0, 160, 120);
  EXPECT_TRUE(app.shown().image);  // ...and keeps rendering
}

TEST(ViewerLoad, AMissingFileShowsItsErrorAndKeepsTheCurrentScan) {
  expectBadFileKeepsTheScene((tempDir() / "no-such-scan.mha").string(), "no such file");
}

TEST(ViewerLoad, ATruncatedFileShowsItsErrorAndKeepsTheCurrentScan) {
  fs::path file = tempDir() / "truncated.mha";
  {
    std::ofstream out(file, std::ios::binary);
    out << "ObjectType = Image\nNDims = 3\nDimSize = 32 32 32\nElementType = MET_SHORT\n"
           "ElementSpacing = 1 1 1\nElementDataFile = LOCAL\n";
    out << std::string(1000, '\0');  // 65536 bytes promised
  }
  expectBadFileKeepsTheScene(file.string(), "truncated");
}

TEST(ViewerLoad, ATruncatedDicomSliceShowsItsErrorAndKeepsTheCurrentScan) {
  if (!fs::exists(kChestCt))
    GTEST_SKIP() << "shared data absent: " << kChestCt << " (skipping the DICOM case)";
  fs::path dir = tempDir() / "truncated-dicom";
  fs::create_directories(dir);
  fs::path slice = kChestCt + "/00-slice000.dcm";
  fs::path cut = dir / "slice.dcm";
  fs::copy_file(slice, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, fs::file_size(slice) / 2);
  ViewerApp app(makeSmallColonScene(), headlessConfig());
  buildFonts();
  app.frame(0.0, 160, 120);
  const Volume* before = app.scene().volume.get();
  app.requestLoad(dir.string());
  frameUntilLoaded(app);
  EXPECT_FALSE(app.lastLoadError().empty());
  EXPECT_EQ(app.lastLoadError().find('\n'), std::string::npos) << app.lastLoadError();
  EXPECT_EQ(app.scene().volume.get(), before);
}

// A synthetic tube along z: closed inside the volume (a colon) or open at the top (an airway).
TEST(ViewerLoad, PresetRuleCallsALumenLeavingTheTopOfTheScanAnAirway) {
  Volume v;
  v.dims = {20, 20, 50};
  v.spacing = glm::dvec3(1.0, 1.0, 2.0);
  v.origin = glm::dvec3(0, 0, -40);
  v.hu.assign(v.voxelCount(), 40);
  std::string why;
  std::vector<glm::dvec3> airway{{10, 10, 57}, {10, 10, 0}};  // top face at z = -40 + 49 * 2 = 58
  EXPECT_EQ(choosePreset(v, airway, &why), "bronchus");
  EXPECT_NE(why.find("airway"), std::string::npos);
  std::vector<glm::dvec3> closed{{10, 10, 40}, {10, 10, -20}};
  EXPECT_EQ(choosePreset(v, closed, &why), "colon");
  EXPECT_EQ(choosePreset(v, {}, &why), "colon");
}

TEST(ViewerLoad, TheLumenGuardKeepsTheDefaultClearanceInMillimetres) {
  AirBox box(2);  // 0.5 mm voxels: the clearance is in mm, not voxels
  LumenGuard guard(box.volume, box.cells);
  EXPECT_DOUBLE_EQ(guard.clearanceMm(), 2.5);
  glm::dvec3 from(20, 12, 12);
  ASSERT_TRUE(guard.isFree(from));
  glm::dvec3 reached = guard.move(from, glm::dvec3(60, 12, 12));  // the wall starts at x = 42 mm
  EXPECT_LE(reached.x, 42.0 - 2.0);
  EXPECT_GE(reached.x, 42.0 - 4.0);
  EXPECT_TRUE(guard.isFree(reached));
}

TEST(ViewerLoad, ACameraNearerTheWallThanTheClearanceStillCannotEnterIt) {
  AirBox box(2);  // 0.5 mm voxels: the clearance is in mm, not voxels
  LumenGuard guard(box.volume, box.cells);
  glm::dvec3 from(41.0, 12, 12);  // 1 mm from the wall: inside space, but not free
  ASSERT_FALSE(guard.isFree(from));
  EXPECT_LT(guard.move(from, glm::dvec3(60, 12, 12)).x, 42.0);
  EXPECT_EQ(guard.move(from, glm::dvec3(30, 12, 12)), glm::dvec3(30, 12, 12));  // back out is fine
}

// Opening fast: the loader hands the scene over after the opener's camera stage, with the camera in
// the colon's gas (its largest gas region's centre) and no path yet; the path stage's scene follows.
TEST(ViewerLoad, TheSceneComesBeforeItsCenterline) {
  fs::path file = tempDir() / "small-colon.mha";
  saveVolumeMha(file.string(), *makeSmallColonScene().volume);
  SceneRequest request;
  request.volumePath = file.string();
  SceneLoader loader(request);
  while (!loader.sceneReady() && !loader.finished())
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_TRUE(loader.error().empty()) << loader.error();
  std::unique_ptr<SceneHandover> scene = loader.takeScene();
  ASSERT_TRUE(scene);
  EXPECT_TRUE(scene->pathPending);
  EXPECT_TRUE(scene->scene.path.empty());
  ASSERT_TRUE(scene->worker);
  const Volume& v = *scene->scene.volume;
  glm::dvec3 voxel = v.voxelOf(scene->scene.startCamera.position);
  glm::ivec3 c(std::lround(voxel.x), std::lround(voxel.y), std::lround(voxel.z));
  ASSERT_TRUE(glm::all(glm::greaterThanEqual(c, glm::ivec3(0))) && glm::all(glm::lessThan(c, v.dims)));
  EXPECT_LT(v.at(c.x, c.y, c.z), -800) << "the start camera is not in the gas";
  EXPECT_NE(scene->scene.tfNote.find("colonoscopy"), std::string::npos) << scene->scene.tfNote;

  while (!loader.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  std::unique_ptr<SceneHandover> path = loader.takePath();
  ASSERT_TRUE(path);
  EXPECT_GE(path->scene.path.size(), 50u);
  EXPECT_EQ(path->scene.preset, "colon");
  EXPECT_TRUE(path->scene.notes.empty());  // the preset did not change
  EXPECT_EQ(path->scene.startCamera.pose(), startPoseOnPath(path->scene.path));
}

// The built-in phantom takes the scan's road: the same loader and stages, its own centerline at once
// (no path stage pending), the camera at its start.
TEST(ViewerLoad, ThePhantomOpensThroughTheLoaderLikeAScan) {
  SceneRequest request;
  request.phantom.dims = {64, 40, 52};
  SceneLoader loader(request);
  while (!loader.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_TRUE(loader.error().empty()) << loader.error();
  std::unique_ptr<SceneHandover> scene = loader.takeScene();
  ASSERT_TRUE(scene && scene->worker);
  EXPECT_TRUE(scene->scene.phantom);
  EXPECT_FALSE(scene->pathPending);
  ASSERT_GE(scene->scene.path.size(), 50u);
  EXPECT_EQ(scene->scene.startCamera.pose(), startPoseOnPath(scene->scene.path));
  EXPECT_EQ(scene->scene.preset, "colon");
  std::unique_ptr<SceneHandover> path = loader.takePath();
  ASSERT_TRUE(path);
  EXPECT_EQ(path->scene.path, scene->scene.path);  // the trim keeps the phantom's centerline
  EXPECT_TRUE(path->summary.empty());

  ViewerApp app(ViewerScene{}, headlessConfig());
  buildFonts();
  app.startLoading(request);
  frameUntilLoaded(app);
  ASSERT_TRUE(app.lastLoadError().empty()) << app.lastLoadError();
  ASSERT_TRUE(app.scene().volume);
  EXPECT_EQ(app.scene().name, "phantom colon 64x40x52");
  EXPECT_EQ(app.pose().position, scene->scene.startCamera.position);
  EXPECT_FALSE(app.autopilot().playing());  // the phantom's own path is not flown unasked
}

TEST(ViewerLoad, ScanStartIsTheDeepestPointOfTheLargestEnclosedGasRegion) {
  // Tissue (40 HU) with two gas boxes inside and air along one x face (outside the body).
  Volume v;
  v.dims = {60, 40, 40};
  v.hu.assign(v.voxelCount(), 40);
  auto fill = [&](glm::ivec3 lo, glm::ivec3 hi, int16_t hu) {
    for (int z = lo.z; z < hi.z; ++z)
      for (int y = lo.y; y < hi.y; ++y)
        for (int x = lo.x; x < hi.x; ++x) v.hu[v.index(x, y, z)] = hu;
  };
  fill({0, 0, 0}, {3, 40, 40}, -1000);      // outside air: touches the x face, never chosen
  fill({10, 10, 10}, {16, 16, 16}, -1000);  // small pocket
  fill({25, 12, 12}, {55, 28, 28}, -1000);  // the largest: 30 x 16 x 16, long along x
  ScanStart start = findScanStart(v);
  ASSERT_TRUE(start.found);
  EXPECT_GT(start.position.x, 30.0);
  EXPECT_LT(start.position.x, 50.0);
  EXPECT_NEAR(start.position.y, 19.5, 2.0);
  EXPECT_NEAR(start.position.z, 19.5, 2.0);
  EXPECT_GT(std::abs(start.forward.x), 0.7);  // looking down its length
  EXPECT_FALSE(start.touchesTop);
  EXPECT_NEAR(start.regionMl, 30.0 * 16 * 16 / 1000.0, 0.01);
}

TEST(ViewerLoad, ChestCtOpensFliesInAirAndRenders) {
  if (!fs::exists(kChestCt)) GTEST_SKIP() << "shared data absent: " << kChestCt;
  ViewerConfig config = headlessConfig();
  config.showPanel = true;
  config.movingScale = 1.0;  // flight frames at the full 48x48 (not the frame budget's wall-clock choice)
  ViewerApp app(ViewerScene{}, config);
  SceneRequest request;
  request.volumePath = kChestCt;
  app.startLoading(request);
  buildFonts();
  double slowestFrameS = frameUntilLoaded(app);
  ASSERT_TRUE(app.lastLoadError().empty()) << app.lastLoadError();
  ASSERT_TRUE(app.scene().volume);
  // The UI kept drawing while the scan loaded: no frame waited for the loader.
  EXPECT_LT(slowestFrameS, 0.25) << "a UI frame blocked during loading";
  std::printf("%s\nslowest UI frame while loading: %.1f ms\n", app.status().c_str(), 1000 * slowestFrameS);

  const Volume& v = *app.scene().volume;
  const std::vector<glm::dvec3>& path = app.scene().path;
  ASSERT_GE(path.size(), 100u);
  EXPECT_NE(app.scene().tfNote.find("bronchoscopy"), std::string::npos) << app.scene().tfNote;
  // In air: the mean over the 3x3x3 voxels around each point below -900 HU (single voxels of the
  // trachea reach -885 HU with noise), and the point's own voxel in the lumen (below -800 HU).
  for (const glm::dvec3& p : path) {
    glm::dvec3 voxel = v.voxelOf(p);
    glm::ivec3 c(std::lround(voxel.x), std::lround(voxel.y), std::lround(voxel.z));
    ASSERT_TRUE(glm::all(glm::greaterThanEqual(c, glm::ivec3(1))) && glm::all(glm::lessThan(c, v.dims - 1)));
    double sum = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          sum += v.at(c.x + dx, c.y + dy, c.z + dz);
        }
    ASSERT_LT(sum / 27.0, -900.0) << "path point " << p.x << "," << p.y << "," << p.z << " not in air";
    ASSERT_LT(v.at(c.x, c.y, c.z), -800)
        << "path point " << p.x << "," << p.y << "," << p.z << " outside the lumen";
  }
  // Down the trachea (head to foot: z falls by more than 80 mm) with the autopilot flying.
  EXPECT_GT(path.front().z - path.back().z, 80.0);
  EXPECT_TRUE(app.autopilot().playing());

  RunOptions run;
  run.windowWidth = 160;
  run.windowHeight = 120;
  run.seconds = 2.0;  // two virtual seconds of autopilot
  run.settle = false;
  run.grabWithPanel = false;
  Rgba8Image image = runOffscreen(app, run);
  ASSERT_EQ(image.width, 48);
  double sum = 0, sumSq = 0;
  size_t n = size_t(image.width) * size_t(image.height);
  for (size_t p = 0; p < n; ++p) {
    double luminance = 0.3 * image.rgba[4 * p] + 0.59 * image.rgba[4 * p + 1] + 0.11 * image.rgba[4 * p + 2];
    sum += luminance;
    sumSq += luminance * luminance;
  }
  double mean = sum / double(n), sd = std::sqrt(std::max(0.0, sumSq / double(n) - mean * mean));
  EXPECT_GT(mean, 40.0) << "the frame is dark: no airway wall in view";
  EXPECT_GT(sd, 3.0) << "the frame is flat";
  EXPECT_LT(glm::distance(app.pose().position, path.front()), 60.0);
  EXPECT_GT(app.autopilot().arcLength(), 20.0);  // it flew
}

}  // namespace
}  // namespace corridor::ui

namespace corridor::ui {
namespace {

// A scan with tagged fluid: the first image comes from the scan as read, cleansing follows in the
// background and the cleansed volume is shown; U shows the unsubtracted scan and back.
TEST(ViewerLoad, TaggedFluidIsCleansedAfterTheSceneAndUShowsTheUnsubtractedScan) {
  ColonPhantomOptions options;
  options.dims = {125, 75, 100};
  options.tagging.enabled = true;
  const ColonPhantom phantom = makeColonPhantom(options);
  const fs::path file = tempDir() / "tagged-colon.mha";
  saveVolumeMha(file.string(), phantom.volume);
  // A voxel deep in the first pool: tagged in the scan, lumen once cleansed.
  const FluidPool& pool = phantom.pools.at(0);
  const size_t i = std::min(pool.lowestIndex + 4, pool.span.lastIndex);
  const glm::dvec3 wet = phantom.centerline[i] + 0.6 * phantom.lumenRadiusMm[i] * phantom.gravity;
  const glm::dvec3 p = glm::round(phantom.volume.voxelOf(wet));
  auto huThere = [&](const Volume& v) { return v.at(int(p.x), int(p.y), int(p.z)); };
  ASSERT_GT(huThere(phantom.volume), 300);

  ViewerApp app(makeSmallColonScene(), headlessConfig());
  buildFonts();
  app.frame(0.0, 160, 120);
  app.requestLoad(file.string());
  frameUntilLoaded(app);
  ASSERT_TRUE(app.lastLoadError().empty()) << app.lastLoadError();
  ASSERT_TRUE(app.scene().volume);
  EXPECT_LT(huThere(*app.scene().volume), -800) << "the cleansed volume is not on screen";
  EXPECT_NE(app.status().find("tagged fluid detected: cleansing"), std::string::npos) << app.status();
  const Volume* cleansed = app.scene().volume.get();
  InputEvent u;
  u.type = EventType::KeyDown;
  u.key = 'U';
  app.pushEvent(u);
  app.frame(100.0, 160, 120);
  EXPECT_GT(huThere(*app.scene().volume), 300) << "U does not show the unsubtracted scan";
  app.pushEvent(u);
  app.frame(100.1, 160, 120);
  EXPECT_EQ(app.scene().volume.get(), cleansed);
}

// Without tagging the scan is shown as read, and the panel says there is none.
TEST(ViewerLoad, AScanWithoutTaggingOpensAsRead) {
  const fs::path file = tempDir() / "untagged-colon.mha";
  saveVolumeMha(file.string(), *makeSmallColonScene().volume);
  SceneRequest request;
  request.volumePath = file.string();
  SceneLoader loader(request);
  while (!loader.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_TRUE(loader.error().empty()) << loader.error();
  ASSERT_TRUE(loader.cleansingReady());
  std::unique_ptr<SceneHandover> cleansing = loader.takeCleansing();
  ASSERT_TRUE(cleansing);
  EXPECT_FALSE(cleansing->scene.cleansing.detected);
  EXPECT_FALSE(cleansing->scene.cleansed);
  EXPECT_FALSE(cleansing->worker);
  EXPECT_EQ(cleansing->summary.rfind("no tagged fluid: ", 0), 0u) << cleansing->summary;
}

}  // namespace
}  // namespace corridor::ui
