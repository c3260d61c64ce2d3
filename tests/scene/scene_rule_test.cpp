// The one scene rule (io/scene/scene_source.h, transfer_choice.h): which transfer function a scene
// gets and why, and where its camera starts, on the phantom and on synthetic scans written to disk.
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

namespace corridor {
namespace {

namespace fs = std::filesystem;

fs::path tempDir() {
  fs::path dir = fs::temp_directory_path() / ("corridor_scene_rule_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// Tissue (40 HU), 40 x 40 x 60 voxels of 1 mm, with a gas tube (-1000 HU) of 10 x 10 voxels along z
// from z = 10 up to zEnd (exclusive): zEnd = 60 reaches the superior face (an airway leaving the
// chest), zEnd = 50 stays inside (a closed lumen).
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

TEST(SceneRule, ThePhantomIsAColonStartingAtItsCenterline) {
  SceneRequest request;
  request.phantom.dims = {64, 40, 52};
  request.lens.verticalFovDeg = 70.0;
  const OpenedScene s = openScene(request);
  ASSERT_TRUE(s.volume);
  EXPECT_EQ(s.volume->dims, glm::ivec3(64, 40, 52));
  EXPECT_EQ(s.name, "phantom colon 64x40x52");
  ASSERT_GE(s.path.size(), 50u);
  EXPECT_EQ(s.transfer.preset, "colon");
  EXPECT_FALSE(s.transfer.userChosen);
  EXPECT_EQ(s.transfer.reason, "colonoscopy preset: the lumen is closed inside the scan");
  EXPECT_EQ(s.transfer.tf, TransferFunction::colonoscopyPreset());
  EXPECT_FALSE(s.gas.found);  // a path is known: no gas search
  // The start camera is the flight's first pose, seen through the request's lens.
  EXPECT_EQ(s.start.pose(), startPoseOnPath(s.path));
  EXPECT_EQ(s.start.pose(), flightPoses(s.path, 2, 15.0).front().pose);
  EXPECT_DOUBLE_EQ(s.start.verticalFovDeg, 70.0);
  EXPECT_NE(s.startReason.find("start of the path"), std::string::npos) << s.startReason;
}

TEST(SceneRule, AScanWhoseGasLeavesTheTopGetsTheBronchusPresetBeforeAnyPath) {
  SceneRequest request;
  request.volumePath = writeTubeScan("airway.mha", 60);
  const OpenedScene s = openScene(request);
  EXPECT_TRUE(s.path.empty());
  ASSERT_TRUE(s.gas.found);
  EXPECT_TRUE(s.gas.touchesTop);
  EXPECT_EQ(s.transfer.preset, "bronchus");
  EXPECT_NE(s.transfer.reason.find("largest gas region leaves the top"), std::string::npos)
      << s.transfer.reason;
  // The camera starts in the gas, not at the volume's centre.
  const glm::dvec3 voxel = s.volume->voxelOf(s.start.position);
  EXPECT_LT(s.volume->at(int(std::lround(voxel.x)), int(std::lround(voxel.y)), int(std::lround(voxel.z))),
            -800);
  EXPECT_NE(s.startReason.find("gas region"), std::string::npos) << s.startReason;
}

TEST(SceneRule, AClosedLumenIsAColonAndAPathDecidesOverTheGasRegion) {
  SceneRequest request;
  request.volumePath = writeTubeScan("closed.mha", 50);
  const OpenedScene closed = openScene(request);
  ASSERT_TRUE(closed.gas.found);
  EXPECT_FALSE(closed.gas.touchesTop);
  EXPECT_EQ(closed.transfer.preset, "colon");
  EXPECT_NE(closed.transfer.reason.find("closed inside"), std::string::npos) << closed.transfer.reason;

  // A path file that ends 2 mm below the superior face (z = 59) makes it an airway, by the path.
  const std::string pathFile = (tempDir() / "to_top.path.txt").string();
  savePath(pathFile, {{20, 20, 20}, {20, 20, 40}, {20, 20, 57}});
  request.pathFile = pathFile;
  const OpenedScene withPath = openScene(request);
  EXPECT_EQ(withPath.path.size(), 3u);
  EXPECT_EQ(withPath.transfer.preset, "bronchus");
  EXPECT_EQ(withPath.transfer.reason,
            "bronchoscopy preset: the lumen leaves the top of the scan (an airway)");
  // Running up the z axis: the start's up is anterior (-y), as for a bronchoscope.
  EXPECT_NEAR(withPath.start.up.y, -1.0, 1e-9);
  EXPECT_NEAR(withPath.start.position.z, 20.0, 1e-9);
}

TEST(SceneRule, TheUsersChoiceWinsAndSaysSo) {
  SceneRequest request;
  request.volumePath = writeTubeScan("airway_user.mha", 60);
  request.preset = "colon";
  const OpenedScene preset = openScene(request);
  EXPECT_EQ(preset.transfer.preset, "colon");
  EXPECT_TRUE(preset.transfer.userChosen);
  EXPECT_EQ(preset.transfer.reason, "colon preset (chosen by the user)");

  const std::string tfFile = (tempDir() / "ramp.tf").string();
  const std::string ramp = "-1000 0 0 0 0\n0 0.5 1 0.5 0.25\n";
  std::ofstream(tfFile) << ramp;
  request.tfPath = tfFile;
  const OpenedScene file = openScene(request);
  EXPECT_TRUE(file.transfer.preset.empty());
  EXPECT_EQ(file.transfer.reason, "transfer function from " + tfFile);
  EXPECT_EQ(file.transfer.tf, parseTransferFunction(ramp));  // the file's points, not a preset's

  request.startPose = CameraPose{glm::dvec3(20, 20, 30), glm::dvec3(0, 0, 1), glm::dvec3(0, -1, 0)};
  const OpenedScene posed = openScene(request);
  EXPECT_EQ(posed.start.pose(), *request.startPose);
  EXPECT_EQ(posed.startReason, "camera from the command line");
}

TEST(SceneRule, ABadFileIsAnErrorWithItsName) {
  SceneRequest request;
  request.volumePath = (tempDir() / "missing.mha").string();
  try {
    openScene(request);
    FAIL() << "no error for a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.mha"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace corridor
