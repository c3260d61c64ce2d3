// Bad input: one clear error naming the file and the problem, before anything large is allocated.
#include <gtest/gtest.h>

#include <filesystem>

#include <unistd.h>

#include "io/path_file.h"
#include "io/volume_io.h"
#include "renderer/transfer_function.h"
#include "tests/io/io_test_support.h"
#include "tests/io/nifti_fixture.h"

namespace corridor {
namespace {

using testing::expectRefused;
using testing::TempDir;

std::string mha(const std::string& dims, const std::string& type = "MET_SHORT", const std::string& extra = "") {
  return "ObjectType = Image\nNDims = 3\nDimSize = " + dims + "\nElementType = " + type + "\n" + extra +
         "ElementDataFile = LOCAL\n";
}

TEST(BadInput, MissingEmptyAndUnsupported) {
  TempDir dir;
  expectRefused(dir.file("nothing.mha"), "no such file");
  testing::writeBytes(dir.file("empty.mha"), "");
  expectRefused(dir.file("empty.mha"), "empty file");
  testing::writeBytes(dir.file("x.png"), "PNG?");
  expectRefused(dir.file("x.png"), "unsupported volume format");
}

TEST(BadInput, UnreadableFile) {
  if (geteuid() == 0) GTEST_SKIP() << "running as root: permissions do not stop reading";
  TempDir dir;
  testing::writeBytes(dir.file("locked.mha"), mha("4 3 2") + std::string(48, '\0'));
  std::filesystem::permissions(dir.file("locked.mha"), std::filesystem::perms::none);
  expectRefused(dir.file("locked.mha"), "cannot open");
}

TEST(BadInput, DirectoriesWithoutDicom) {
  TempDir dir;
  std::filesystem::create_directory(dir.file("empty"));
  expectRefused(dir.file("empty"), "empty directory");
  std::filesystem::create_directory(dir.file("text"));
  testing::writeBytes(dir.file("text/a.txt"), "hello");
  testing::writeBytes(dir.file("text/b.dcm"), std::string(200, 'x'));
  expectRefused(dir.file("text"), "no DICOM image files");
}

TEST(BadInput, TruncatedAndMismatchedPayload) {
  TempDir dir;
  testing::writeBytes(dir.file("short.mha"), mha("4 3 2") + std::string(10, '\0'));
  expectRefused(dir.file("short.mha"), "truncated");
  testing::writeBytes(dir.file("big.nrrd"),
                      "NRRD0004\ntype: short\ndimension: 3\nsizes: 400 300 200\nencoding: raw\n\n" + std::string(100, '\0'));
  expectRefused(dir.file("big.nrrd"), "48000000 bytes of voxels");
  testing::NiftiFixture nii;
  testing::writeBytes(dir.file("cut.nii"), nii.header() + std::string(20, '\0'));
  expectRefused(dir.file("cut.nii"), "truncated");
  testing::writeBytes(dir.file("hdr.nii"), nii.header().substr(0, 200));
  expectRefused(dir.file("hdr.nii"), "header is truncated");
  // A gzip stream cut in half: its trailer no longer matches, or the decoder runs out.
  testing::writeGzip(dir.file("whole.nii.gz"), nii.header() + std::string(48, '\1'));
  std::string gz = testing::readBytes(dir.file("whole.nii.gz"));
  testing::writeBytes(dir.file("half.nii.gz"), gz.substr(0, gz.size() / 2));
  EXPECT_THROW(loadVolume(dir.file("half.nii.gz")), std::runtime_error);
  // Data file named by a detached header is missing.
  testing::writeBytes(dir.file("detached.mhd"), "NDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\nElementDataFile = gone.raw\n");
  expectRefused(dir.file("detached.mhd"), "missing");
}

TEST(BadInput, ZeroNegativeAndAbsurdDimensions) {
  TempDir dir;
  testing::writeBytes(dir.file("zero.mha"), mha("0 3 2"));
  expectRefused(dir.file("zero.mha"), "zero, negative");
  testing::writeBytes(dir.file("neg.mha"), mha("4 -3 2"));
  expectRefused(dir.file("neg.mha"), "zero, negative");
  testing::writeBytes(dir.file("huge.mha"), mha("100000 100000 100000"));
  expectRefused(dir.file("huge.mha"), "absurd");
  testing::writeBytes(dir.file("many.mha"), mha("16000 16000 16000"));
  expectRefused(dir.file("many.mha"), "exceeds the limit");
  testing::NiftiFixture nii;
  nii.dim[2] = -5;
  testing::writeBytes(dir.file("neg.nii"), nii.header());
  expectRefused(dir.file("neg.nii"), "zero, negative");
  testing::writeBytes(dir.file("huge.nrrd"), "NRRD0004\ntype: short\ndimension: 3\nsizes: 9e30 3 2\nencoding: raw\n\n");
  expectRefused(dir.file("huge.nrrd"), "absurd");
}

TEST(BadInput, UnsupportedPixelTypes) {
  TempDir dir;
  testing::writeBytes(dir.file("rgb.mha"), mha("4 3 2", "MET_UCHAR", "ElementNumberOfChannels = 3\n") + std::string(72, '\0'));
  expectRefused(dir.file("rgb.mha"), "unsupported pixel type");
  testing::writeBytes(dir.file("flat.mha"), "NDims = 2\nDimSize = 4 3\nElementType = MET_SHORT\nElementDataFile = LOCAL\n" +
                                               std::string(24, '\0'));
  expectRefused(dir.file("flat.mha"), "2-D image");
  testing::writeBytes(dir.file("thin.mha"), mha("4 3 1") + std::string(24, '\0'));
  expectRefused(dir.file("thin.mha"), "2-D image");
  testing::NiftiFixture nii;
  nii.datatype = 128;  // RGB24
  nii.bitpix = 24;
  testing::writeBytes(dir.file("rgb.nii"), nii.header() + std::string(72, '\0'));
  expectRefused(dir.file("rgb.nii"), "unsupported pixel type");
  testing::writeBytes(dir.file("rgb.nrrd"),
                      "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 3 4 3 2\nencoding: raw\n\n" + std::string(72, '\0'));
  expectRefused(dir.file("rgb.nrrd"), "unsupported pixel type");
  testing::writeBytes(dir.file("odd.mha"), mha("4 3 2", "MET_STRING") + std::string(48, '\0'));
  expectRefused(dir.file("odd.mha"), "ElementType");
}

TEST(BadInput, NaNAndZeroSpacing) {
  TempDir dir;
  testing::writeBytes(dir.file("nan.mha"), mha("4 3 2", "MET_SHORT", "ElementSpacing = nan 1 1\n") + std::string(48, '\0'));
  expectRefused(dir.file("nan.mha"), "ElementSpacing");
  testing::writeBytes(dir.file("zero.mha"), mha("4 3 2", "MET_SHORT", "ElementSpacing = 1 0 1\n") + std::string(48, '\0'));
  expectRefused(dir.file("zero.mha"), "ElementSpacing");
  testing::NiftiFixture nii;
  nii.pixdim[3] = 0;
  testing::writeBytes(dir.file("zero.nii"), nii.header() + std::string(48, '\0'));
  expectRefused(dir.file("zero.nii"), "pixdim[3]");
  testing::writeBytes(dir.file("zero.nrrd"), "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n"
                                             "space directions: (1,0,0) (0,0,0) (0,0,1)\n\n" + std::string(48, '\0'));
  expectRefused(dir.file("zero.nrrd"), "spacing along axis 1 is zero");
}

TEST(BadInput, TruncatedDicomSlice) {
  TempDir dir;
  for (int k = 0; k < 3; ++k) {
    testing::DicomSliceSpec spec;
    spec.columns = 64;
    spec.rows = 64;
    spec.position[2] = 2.0 * k;
    // Appended, not "s" + to_string(k): GCC 12 warns a false -Wrestrict on that operator+ (GCC bug 105329).
    std::string name = "s";
    name += std::to_string(k);
    name += ".dcm";
    testing::writeDicomSlice(dir.file(name), spec);
  }
  std::string bytes = testing::readBytes(dir.file("s1.dcm"));
  testing::writeBytes(dir.file("s1.dcm"), bytes.substr(0, bytes.size() - 3000));
  expectRefused(dir.path().string(), "s1.dcm");
}

TEST(BadInput, SingleSliceSeriesIsTwoDimensional) {
  TempDir dir;
  testing::writeDicomSlice(dir.file("only.dcm"), testing::DicomSliceSpec{});
  expectRefused(dir.path().string(), "2-D image");
}

TEST(BadInput, MalformedTransferFunctionAndPathFiles) {
  TempDir dir;
  testing::writeBytes(dir.file("bad.tf"), "-1000 0 0 0 0\n-600 banana 1 1 1\n");
  try {
    TransferFunction::load(dir.file("bad.tf"));
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("bad.tf"), std::string::npos) << e.what();
  }
  testing::writeBytes(dir.file("bad.txt"), "1 2 3\n4 5\n");
  try {
    loadPath(dir.file("bad.txt"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt: line 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadPath(dir.file("absent.txt")), std::runtime_error);
}

}  // namespace
}  // namespace corridor
