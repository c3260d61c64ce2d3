// The one scene opener (io/scene/scene_source.h): its stages one by one (read, look, camera, cleansing,
// path, trim) and all at once (openScene): which transfer function a scene gets and why, where its camera
// starts, what a later stage refines and how it says so, on the phantom and on synthetic scans on disk.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>

#include "io/path_file.h"
#include "io/scene/centerline_follower.h"
#include "io/scene/scene_source.h"
#include "io/transfer_function_file.h"
#include "io/volume_io.h"
#include "renderer/renderer.h"

namespace corridor {
namespace {

namespace fs = std::filesystem;

fs::path tempDir() {
  fs::path dir = fs::temp_directory_path() / ("corridor_scene_opener_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// Tissue (40 HU), 40 x 40 x 60 voxels of 1 mm, with a gas tube (-1000 HU) of 10 x 10 voxels along z
// from z = 10 up to zEnd (exclusive): zEnd = 60 reaches the superior face (an airway leaving the
// chest), zEnd = 50 stays inside (a closed lumen), zEnd = 59 stops one voxel short of the face (its
// gas region is closed, its centerline ends within 5 mm of the top).
std::string writeTubeScan(const std::string& name, int zEnd) {
  Volume v;
  v.dims = {40, 40, 60};
  v.spacing = glm::dvec3(1.0);
  v.hu.assign(v.voxelCount(), 40);
  for (int z = 10; z < zEnd; ++z)
    for (int y = 15; y < 25; ++y)
      for (int x = 15; x < 25; ++x) v.hu[v.index(x, y, z)] = -1000;
  const std::string file = (tempDir() / name).string();
  saveVolumeMha(file, v);
  return file;
}

// The cell at a world point, as the trim reads it.
bool inSpaceCell(const CellGrid& cells, const Volume& v, const glm::dvec3& p) {
  const glm::dvec3 c = v.voxelOf(p);
  const glm::ivec3 d = cells.cellDims();
  return cells.isSpace(std::min(int(c.x), d.x - 1), std::min(int(c.y), d.y - 1), std::min(int(c.z), d.z - 1));
}

int16_t huAt(const Volume& v, const glm::dvec3& p) {
  const glm::dvec3 c = v.voxelOf(p);
  return v.at(int(std::lround(c.x)), int(std::lround(c.y)), int(std::lround(c.z)));
}

TEST(SceneOpener, ThePhantomIsAColonStartingAtItsCenterline) {
  SceneRequest request;
  request.phantom.dims = {64, 40, 52};
  request.lens.verticalFovDeg = 70.0;
  const Scene s = openScene(request);
  ASSERT_TRUE(s.volume);
  EXPECT_TRUE(s.phantom);
  EXPECT_EQ(s.volume->dims, glm::ivec3(64, 40, 52));
  EXPECT_EQ(s.name, "phantom colon 64x40x52");
  ASSERT_GE(s.path.size(), 50u);
  EXPECT_EQ(s.preset, "colon");
  EXPECT_FALSE(s.tfUserChosen);
  EXPECT_EQ(s.tfNote, "colonoscopy preset: the lumen is closed inside the scan");
  EXPECT_EQ(s.tf, TransferFunction::colonoscopyPreset());
  EXPECT_FALSE(s.gas.found);  // a path is known: no gas search
  EXPECT_FALSE(s.flight);     // nor a path search
  // The start camera is the flight's first pose, seen through the request's lens.
  EXPECT_EQ(s.startCamera.pose(), startPoseOnPath(s.path));
  EXPECT_EQ(s.startCamera.pose(), flightPoses(s.path, 2, 15.0).front().pose);
  EXPECT_DOUBLE_EQ(s.startCamera.verticalFovDeg, 70.0);
  EXPECT_NE(s.startReason.find("start of the path"), std::string::npos) << s.startReason;
  EXPECT_TRUE(s.notes.empty());
}

// The phantom's centerline runs through the lumen end to end: the trim stage keeps all of it, so a
// flight of the phantom (coverage, flythrough, report) is the same whether or not it is trimmed.
TEST(SceneOpener, TheTrimKeepsThePhantomsWholeCenterline) {
  SceneRequest request;
  request.phantom.dims = {125, 75, 100};
  Scene s = readScene(request);
  chooseSceneLook(s, request);
  placeSceneCamera(s, request);
  const std::vector<glm::dvec3> centerline = s.path;
  const CellGrid cells = classifyForTrim(s.volume, s.tf);
  EXPECT_TRUE(inSpaceCell(cells, *s.volume, centerline.front()));
  EXPECT_TRUE(inSpaceCell(cells, *s.volume, centerline.back()));
  trimScenePath(s, request, cells);
  EXPECT_EQ(s.path, centerline);
  EXPECT_EQ(s.trimmedMm, 0.0);
}

// The stages one by one, as the viewer's loader runs them: each fills its part of the one Scene.
TEST(SceneOpener, EachStageFillsItsPartOfTheScene) {
  SceneRequest request;
  request.volumePath = writeTubeScan("stages.mha", 50);
  request.lens.verticalFovDeg = 60.0;

  Scene s = readScene(request);  // 1. read
  ASSERT_TRUE(s.volume);
  EXPECT_FALSE(s.phantom);
  EXPECT_EQ(s.name, request.volumePath);
  EXPECT_EQ(s.report.format, "MetaImage");
  EXPECT_TRUE(s.path.empty());
  EXPECT_TRUE(s.tfNote.empty());  // not decided yet
  EXPECT_FALSE(s.gas.found);

  chooseSceneLook(s, request);  // 2. look: the gas region decides
  ASSERT_TRUE(s.gas.found);
  EXPECT_EQ(s.preset, "colon");
  EXPECT_NE(s.tfNote.find("largest gas region is closed"), std::string::npos) << s.tfNote;

  placeSceneCamera(s, request);  // 3. camera: in the gas
  EXPECT_LT(huAt(*s.volume, s.startCamera.position), -800);
  EXPECT_DOUBLE_EQ(s.startCamera.verticalFovDeg, 60.0);
  EXPECT_NE(s.startReason.find("gas region"), std::string::npos) << s.startReason;
  const Camera firstCamera = s.startCamera;

  const Volume* scan = s.volume.get();
  cleanseScene(s, request);  // 4. no tagging: the scan stays as read
  EXPECT_FALSE(s.cleansing.detected);
  EXPECT_FALSE(s.cleansing.reason.empty());
  EXPECT_EQ(s.volume.get(), scan);
  EXPECT_FALSE(s.unsubtracted || s.cleansed || s.cleansedMask);

  findScenePath(s, request);  // 4. the path every flight takes, through the gas, up the tube
  ASSERT_TRUE(s.flight);
  EXPECT_TRUE(s.pathError.empty());
  ASSERT_GE(s.path.size(), 2u);
  for (const glm::dvec3& p : s.path) ASSERT_LT(huAt(*s.volume, p), -800) << p.z;
  EXPECT_GT(std::abs(s.path.back().z - s.path.front().z), 20.0);
  // The camera moved to the path's start, facing along it; the preset stayed (no note).
  EXPECT_EQ(s.startCamera.pose(), startPoseOnPath(s.path));
  EXPECT_FALSE(s.startCamera == firstCamera);
  EXPECT_NE(s.startReason.find("start of the path"), std::string::npos) << s.startReason;
  EXPECT_EQ(s.preset, "colon");
  EXPECT_TRUE(s.notes.empty());

  const std::vector<glm::dvec3> found = s.path;
  trimScenePath(s, request, classifyForTrim(s.volume, s.tf));  // 5. inside the gas: nothing to trim
  EXPECT_EQ(s.path, found);
}

// The path found later decides the preset better than the gas region did: the change is said.
TEST(SceneOpener, APresetChangedByTheFoundPathIsAnnounced) {
  SceneRequest request;
  request.volumePath = writeTubeScan("near_top.mha", 59);
  Scene s = readScene(request);
  chooseSceneLook(s, request);
  ASSERT_TRUE(s.gas.found);
  ASSERT_FALSE(s.gas.touchesTop);
  EXPECT_EQ(s.preset, "colon");  // the gas region is closed
  placeSceneCamera(s, request);
  cleanseScene(s, request);
  findScenePath(s, request);
  ASSERT_GE(s.path.size(), 2u);
  EXPECT_EQ(s.preset, "bronchus");  // its centerline ends within 5 mm of the top
  EXPECT_EQ(s.tf, TransferFunction::bronchoscopyPreset());
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_NE(s.notes[0].find("changed to the bronchus preset (was colon)"), std::string::npos) << s.notes[0];

  // The user's preset is never changed, and nothing is announced.
  request.preset = "colon";
  const Scene chosen = openScene(request);
  EXPECT_EQ(chosen.preset, "colon");
  EXPECT_TRUE(chosen.tfUserChosen);
  EXPECT_TRUE(chosen.notes.empty());
}

// A path file whose first waypoints lie in the tissue: the trim drops them and the camera starts
// where the flight does, at the first waypoint in the lumen.
TEST(SceneOpener, TheTrimDropsPathEndsInTissueAndMovesTheStart) {
  SceneRequest request;
  request.volumePath = writeTubeScan("trim.mha", 50);
  const std::string pathFile = (tempDir() / "into_tissue.path.txt").string();
  savePath(pathFile, {{20, 20, 2}, {20, 20, 5}, {20, 20, 15}, {20, 20, 30}, {20, 20, 45}});
  request.pathFile = pathFile;
  const Scene s = openScene(request);
  ASSERT_GE(s.path.size(), 2u);
  EXPECT_EQ(s.path.front(), glm::dvec3(20, 20, 15));
  EXPECT_EQ(s.path.back(), glm::dvec3(20, 20, 45));
  EXPECT_NEAR(s.trimmedMm, 13.0, 1e-9);
  EXPECT_EQ(s.startCamera.pose(), startPoseOnPath(s.path));
}

TEST(SceneOpener, AScanWhoseGasLeavesTheTopGetsTheBronchusPresetBeforeAnyPath) {
  SceneRequest request;
  request.volumePath = writeTubeScan("airway.mha", 60);
  request.findPath = false;
  const Scene s = openScene(request);
  EXPECT_TRUE(s.path.empty());
  ASSERT_TRUE(s.gas.found);
  EXPECT_TRUE(s.gas.touchesTop);
  EXPECT_EQ(s.preset, "bronchus");
  EXPECT_NE(s.tfNote.find("largest gas region leaves the top"), std::string::npos) << s.tfNote;
  // The camera starts in the gas, not at the volume's centre.
  EXPECT_LT(huAt(*s.volume, s.startCamera.position), -800);
  EXPECT_NE(s.startReason.find("gas region"), std::string::npos) << s.startReason;
}

TEST(SceneOpener, APathFileDecidesOverTheGasRegion) {
  SceneRequest request;
  request.volumePath = writeTubeScan("closed.mha", 50);
  // A path file that ends 2 mm below the superior face (z = 59) makes it an airway, by the path.
  const std::string pathFile = (tempDir() / "to_top.path.txt").string();
  savePath(pathFile, {{20, 20, 20}, {20, 20, 40}, {20, 20, 57}});
  request.pathFile = pathFile;
  Scene withPath = readScene(request);
  chooseSceneLook(withPath, request);
  EXPECT_FALSE(withPath.gas.found);  // a path is known: no gas search
  EXPECT_EQ(withPath.path.size(), 3u);
  EXPECT_EQ(withPath.preset, "bronchus");
  EXPECT_EQ(withPath.tfNote, "bronchoscopy preset: the lumen leaves the top of the scan (an airway)");
  placeSceneCamera(withPath, request);
  // Running up the z axis: the start's up is anterior (-y), as for a bronchoscope.
  EXPECT_NEAR(withPath.startCamera.up.y, -1.0, 1e-9);
  EXPECT_NEAR(withPath.startCamera.position.z, 20.0, 1e-9);
}

TEST(SceneOpener, TheUsersChoiceWinsAndSaysSo) {
  SceneRequest request;
  request.volumePath = writeTubeScan("airway_user.mha", 60);
  request.findPath = false;
  request.preset = "colon";
  const Scene preset = openScene(request);
  EXPECT_EQ(preset.preset, "colon");
  EXPECT_TRUE(preset.tfUserChosen);
  EXPECT_EQ(preset.tfNote, "colon preset (chosen by the user)");

  const std::string tfFile = (tempDir() / "ramp.tf").string();
  const std::string ramp = "-1000 0 0 0 0\n0 0.5 1 0.5 0.25\n";
  std::ofstream(tfFile) << ramp;
  request.tfPath = tfFile;
  const Scene file = openScene(request);
  EXPECT_TRUE(file.preset.empty());
  EXPECT_EQ(file.tfNote, "transfer function from " + tfFile);
  EXPECT_EQ(file.tf, parseTransferFunction(ramp));  // the file's points, not a preset's

  request.startPose = CameraPose{glm::dvec3(20, 20, 30), glm::dvec3(0, 0, 1), glm::dvec3(0, -1, 0)};
  request.findPath = true;  // a path found later does not move the user's camera
  const Scene posed = openScene(request);
  ASSERT_GE(posed.path.size(), 2u);
  EXPECT_EQ(posed.startCamera.pose(), *request.startPose);
  EXPECT_EQ(posed.startReason, "camera from the command line");
}

TEST(SceneOpener, ABadFileIsAnErrorWithItsName) {
  SceneRequest request;
  request.volumePath = (tempDir() / "missing.mha").string();
  try {
    openScene(request);
    FAIL() << "no error for a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.mha"), std::string::npos) << e.what();
  }
}

// A scan with no gas inside the body: the stage leaves the path empty and says why; openScene, asked
// for a flight, refuses with that reason.
TEST(SceneOpener, NoPathToFindIsSaidByTheStageAndRefusedByOpenScene) {
  Volume v;
  v.dims = {24, 24, 24};
  v.spacing = glm::dvec3(1.0);
  v.hu.assign(v.voxelCount(), 40);
  const std::string file = (tempDir() / "solid.mha").string();
  saveVolumeMha(file, v);
  SceneRequest request;
  request.volumePath = file;
  Scene s = readScene(request);
  chooseSceneLook(s, request);
  placeSceneCamera(s, request);
  findScenePath(s, request);
  EXPECT_TRUE(s.path.empty());
  EXPECT_FALSE(s.pathError.empty());
  EXPECT_NE(s.startReason.find("centre of the volume"), std::string::npos) << s.startReason;
  try {
    openScene(request);
    FAIL() << "no error without a path";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), s.pathError);
  }
  request.findPath = false;
  EXPECT_NO_THROW(openScene(request));
}

}  // namespace
}  // namespace corridor
