// DICOM series: order from positions, spacing from positions, HU, several series, gaps, JPEG-2000,
// and the shared chest CT.
#include "io/dicom_series.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "io/volume_io.h"
#include "tests/io/io_test_support.h"

namespace corridor {
namespace {

using testing::DicomSliceSpec;
using testing::expectRefused;
using testing::TempDir;

// Slices at z = 10, 12.5, 15, ... written in reverse name order, each filled with a distinct HU.
void writeSeries(const TempDir& dir, const std::vector<double>& zs, const std::string& uid = "1.2.3.4",
                 const std::string& prefix = "s") {
  for (size_t i = 0; i < zs.size(); ++i) {
    DicomSliceSpec spec;
    spec.seriesUid = uid;
    spec.position[0] = -5;
    spec.position[1] = 7;
    spec.position[2] = zs[i];
    spec.fillHu = int16_t(-1000 + 100 * int(i));
    testing::writeDicomSlice(dir.file(prefix + std::to_string(zs.size() - i) + ".dcm"), spec);
  }
}

TEST(DicomSeries, SortsByPositionAndTakesSpacingFromPositions) {
  TempDir dir;
  writeSeries(dir, {15, 10, 12.5, 17.5});  // out of order on purpose
  LoadReport report;
  Volume vol = loadVolume(dir.path().string(), &report);
  EXPECT_EQ(report.format, "DICOM series");
  EXPECT_EQ(vol.dims, glm::ivec3(8, 6, 4));
  EXPECT_DOUBLE_EQ(vol.spacing.x, 0.75);
  EXPECT_DOUBLE_EQ(vol.spacing.y, 0.5);
  EXPECT_NEAR(vol.spacing.z, 2.5, 1e-9);
  EXPECT_NEAR(vol.origin.z, 10.0, 1e-9);
  EXPECT_NEAR(vol.origin.x, -5.0, 1e-9);
  // Slice at z = 10 was the second written (fill -900), z = 12.5 the third (-800), 15 the first (-1000).
  EXPECT_EQ(vol.at(0, 0, 0), -900);
  EXPECT_EQ(vol.at(3, 2, 0), -897);  // + column index
  EXPECT_EQ(vol.at(0, 0, 1), -800);
  EXPECT_EQ(vol.at(0, 0, 2), -1000);
  EXPECT_EQ(vol.at(0, 0, 3), -700);
  EXPECT_TRUE(report.notes.empty());
}

TEST(DicomSeries, ReversedRowDirectionIsFlippedIntoTheVolumeFrame) {
  TempDir dir;
  for (int k = 0; k < 3; ++k) {
    DicomSliceSpec spec;
    spec.orientation[0] = -1;  // columns run towards -x
    spec.position[0] = 100;
    spec.position[2] = 2.0 * k;
    testing::writeDicomSlice(dir.file("f" + std::to_string(k)), spec);
  }
  Volume vol = loadVolume(dir.path().string());
  EXPECT_NEAR(vol.origin.x, 100 - 7 * 0.75, 1e-9);
  EXPECT_EQ(vol.at(0, 0, 0), -1000 + 7);  // the last column of the file comes first
  EXPECT_EQ(vol.at(7, 0, 0), -1000);
  // Normal = row x col = (-1,0,0) x (0,1,0) = (0,0,-1): slices are sorted along -z, the volume runs +z.
  EXPECT_NEAR(vol.origin.z, 0.0, 1e-9);
  EXPECT_NEAR(vol.spacing.z, 2.0, 1e-9);
}

TEST(DicomSeries, SeveralSeriesLargestByDefaultOthersByUid) {
  TempDir dir;
  writeSeries(dir, {0, 2, 4, 6}, "1.2.3.4", "a");
  writeSeries(dir, {0, 3, 6}, "1.2.3.5", "b");
  testing::writeBytes(dir.file("README.txt"), "not DICOM\n");
  auto series = listDicomSeries(dir.path().string());
  ASSERT_EQ(series.size(), 2u);
  EXPECT_EQ(series[0].uid, "1.2.3.4");
  EXPECT_EQ(series[0].files.size(), 4u);
  LoadReport report;
  Volume largest = loadVolume(dir.path().string(), &report);
  EXPECT_EQ(largest.dims.z, 4);
  EXPECT_EQ(report.seriesInDirectory, 2);
  ASSERT_FALSE(report.notes.empty());
  EXPECT_NE(report.notes[0].find("--series"), std::string::npos);
  LoadOptions options;
  options.seriesUid = "1.2.3.5";
  Volume other = loadVolume(dir.path().string(), nullptr, options);
  EXPECT_EQ(other.dims.z, 3);
  EXPECT_NEAR(other.spacing.z, 3.0, 1e-9);
  options.seriesUid = "9.9";
  EXPECT_THROW(loadVolume(dir.path().string(), nullptr, options), std::runtime_error);
}

TEST(DicomSeries, MissingSliceIsResampledWithANote) {
  TempDir dir;
  writeSeries(dir, {0, 2, 6, 8});  // the slice at 4 is missing
  LoadReport report;
  Volume vol = loadVolume(dir.path().string(), &report);
  EXPECT_EQ(vol.dims.z, 5);
  EXPECT_NEAR(vol.spacing.z, 2.0, 1e-9);
  ASSERT_EQ(report.notes.size(), 1u);
  EXPECT_NE(report.notes[0].find("resampled"), std::string::npos) << report.notes[0];
  // z = 4 lies half way between the slices at 2 (fill -900) and 6 (-800).
  EXPECT_EQ(vol.at(0, 0, 2), -850);
}

TEST(DicomSeries, LargeGapAndDuplicatePositionAreRefused) {
  {
    TempDir dir;
    writeSeries(dir, {0, 2, 4, 30});  // a 26 mm gap in 2 mm slices
    expectRefused(dir.path().string(), "gap");
  }
  {
    TempDir dir;
    writeSeries(dir, {0, 2, 2, 4});
    expectRefused(dir.path().string(), "same position");
  }
}

// Every byte occurrence of `from` in the file replaced by `to` (the same length).
void patchBytes(const std::string& file, const std::string& from, const std::string& to) {
  ASSERT_EQ(from.size(), to.size());
  std::string bytes = testing::readBytes(file);
  size_t at = bytes.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << file;
  for (; at != std::string::npos; at = bytes.find(from, at + to.size())) bytes.replace(at, from.size(), to);
  testing::writeBytes(file, bytes);
}

// A series whose files say MR Image Storage is still read with its Modality LUT (HU, not stored
// values): the fuzz finding below was such a file, and GDCM's handling of that class is its own.
TEST(DicomSeries, ModalityLutAppliesWhateverTheSopClass) {
  TempDir dir;
  writeSeries(dir, {0, 2, 4});
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    patchBytes(entry.path().string(), std::string("1.2.840.10008.5.1.4.1.1.2\0", 26),
               std::string("1.2.840.10008.5.1.4.1.1.4\0", 26));
  Volume vol = loadVolume(dir.path().string());
  EXPECT_EQ(vol.at(0, 0, 0), -1000);  // stored 24 + intercept -1024
  EXPECT_EQ(vol.at(3, 2, 1), -897);
}

// GDCM asserted (aborted) on an MR Image Storage slice with a RescaleIntercept but no RescaleSlope (a
// fuzz finding); the loader has GDCM read the Modality LUT from the data set for every class, so the
// missing slope is 1.
TEST(DicomSeries, MrClassSliceWithAnInterceptButNoSlopeHasSlopeOne) {
  TempDir dir;
  writeSeries(dir, {0, 2, 4});
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    patchBytes(entry.path().string(), std::string("1.2.840.10008.5.1.4.1.1.2\0", 26),
               std::string("1.2.840.10008.5.1.4.1.1.4\0", 26));
    patchBytes(entry.path().string(), std::string("\x28\x00\x53\x10", 4), std::string("\x29\x00\x53\x10", 4));
  }
  Volume vol = loadVolume(dir.path().string());
  EXPECT_EQ(vol.at(0, 0, 0), -1000);
  EXPECT_EQ(vol.at(3, 2, 1), -897);
}

// GDCM's scanner reports a RescaleIntercept that is not a decimal string as absent, and its image
// reader then asserted (MR Image Storage, a fuzz finding) or took another number for it: the walk
// refuses it first.
TEST(DicomSeries, ModalityLutThatIsNotADecimalStringIsRefused) {
  TempDir dir;
  writeSeries(dir, {0, 2, 4});
  const std::string middle = (dir.path() / "s2.dcm").string();
  ASSERT_TRUE(std::filesystem::exists(middle));
  patchBytes(middle, "-1024", "-\xcf\xcf\xcd\xcb");
  testing::expectRefused(dir.path().string(),
                         "s2.dcm: malformed DICOM file (RescaleIntercept is not a decimal string)");
}

TEST(DicomSeries, SingleFileLoadsItsWholeSeries) {
  TempDir dir;
  writeSeries(dir, {0, 2, 4});
  Volume vol = loadVolume(dir.file("s1.dcm"));
  EXPECT_EQ(vol.dims.z, 3);
}

TEST(DicomSeries, ChestCtFromSharedData) {
  const std::string chest = testing::sharedData("chest-ct-dicom");
  if (chest.empty()) GTEST_SKIP() << "../shared/data/chest-ct-dicom is absent";
  double progressSeen = 0;
  int progressCalls = 0;
  LoadReport report;
  auto t0 = std::chrono::steady_clock::now();
  Volume vol = loadVolume(chest, &report, [&](double f) {
    EXPECT_GE(f, progressSeen);
    progressSeen = f;
    ++progressCalls;
  });
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "chest CT loaded in " << seconds << " s\n";
  EXPECT_EQ(vol.dims, glm::ivec3(512, 512, 141));
  EXPECT_NEAR(vol.spacing.x, 0.9765625, 1e-6);
  EXPECT_NEAR(vol.spacing.y, 0.9765625, 1e-6);
  EXPECT_NEAR(vol.spacing.z, 2.0, 1e-6);
  EXPECT_NEAR(vol.origin.x, -250.0, 1e-3);
  EXPECT_NEAR(vol.origin.y, -164.0, 1e-3);
  EXPECT_NEAR(vol.origin.z, -164.5, 1e-3);
  EXPECT_NEAR(vol.worldMax().z, 115.5, 1e-3);
  auto [lo, hi] = std::minmax_element(vol.hu.begin(), vol.hu.end());
  EXPECT_EQ(*lo, -1024);
  EXPECT_EQ(*hi, 2976);
  // Inside the trachea (DICOM row/column order, slices sorted inferior to superior). It reads
  // -936 HU here, not below -950 as ../shared/README.md says; the trachea test in
  // lumen_centerline_test.cpp grows the airway from it.
  EXPECT_LT(vol.at(258, 220, 120), -900);
  EXPECT_GT(progressCalls, 100);
  EXPECT_DOUBLE_EQ(progressSeen, 1.0);
}

TEST(DicomSeries, Jpeg2000SeriesFromSharedData) {
  const std::string j2k = testing::sharedData("abdomen-dicom-j2k");
  if (j2k.empty()) GTEST_SKIP() << "../shared/data/abdomen-dicom-j2k is absent";
  Volume vol = loadVolume(j2k);
  EXPECT_EQ(vol.dims, glm::ivec3(512, 512, 20));
  EXPECT_NEAR(vol.spacing.z, 2.0, 1e-3);  // from the positions; GDCM's VTK reader says 1.0, SliceThickness 3
  EXPECT_NEAR(vol.spacing.x, 0.9766, 1e-3);
  auto [lo, hi] = std::minmax_element(vol.hu.begin(), vol.hu.end());
  EXPECT_EQ(*lo, -1024);
  EXPECT_EQ(*hi, 1839);
}

}  // namespace
}  // namespace corridor
