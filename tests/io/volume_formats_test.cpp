// MetaImage, NRRD, NIfTI and VTI: voxel order (no Y flip), geometry from the header (flips,
// permutations, qform/sform), scalar types to HU int16 with notes, NaN sanitised.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "io/volume_io.h"
#include "tests/io/io_test_support.h"
#include "tests/io/nifti_fixture.h"

namespace corridor {
namespace {

using testing::TempDir;

// 4x3x2 samples, value = i + 10 j + 100 k: every voxel tells where it came from.
template <typename T>
std::vector<T> pattern() {
  std::vector<T> v;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) v.push_back(T(i + 10 * j + 100 * k));
  return v;
}

void expectPattern(const Volume& vol) {
  ASSERT_EQ(vol.dims, glm::ivec3(4, 3, 2));
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i)
        ASSERT_EQ(vol.at(i, j, k), i + 10 * j + 100 * k) << i << "," << j << "," << k;
}

std::string mhaHeader(const std::string& type, const std::string& extra = "") {
  return "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = " + type +
         "\nElementSpacing = 0.5 0.7 2\nOffset = 10 20 30\n" + extra + "ElementDataFile = LOCAL\n";
}

// A NIfTI header whose qform (code 1) turns 90 degrees about z: quaternion b = c = 0, d = sin 45.
testing::NiftiFixture quarterTurnQform() {
  testing::NiftiFixture nii;
  nii.qformCode = 1;
  nii.quatern[2] = float(std::sqrt(0.5));
  return nii;
}

TEST(VolumeFormats, MetaImageKeepsVoxelOrderAndGeometry) {
  TempDir dir;
  testing::writeBytes(dir.file("a.mha"), mhaHeader("MET_SHORT") + testing::rawBytes(pattern<int16_t>()));
  LoadReport report;
  Volume vol = loadVolume(dir.file("a.mha"), &report);
  expectPattern(vol);
  EXPECT_EQ(vol.spacing, glm::dvec3(0.5, 0.7, 2));
  EXPECT_EQ(vol.origin, glm::dvec3(10, 20, 30));
  EXPECT_EQ(report.format, "MetaImage");
  EXPECT_TRUE(report.notes.empty());
}

TEST(VolumeFormats, MetaImageRoundTripThroughSave) {
  TempDir dir;
  Volume v;
  v.dims = {4, 3, 2};
  v.spacing = {0.7, 0.7, 2.0};  // anisotropic spacing survives
  v.origin = {-1, -2, -3};
  for (int x : pattern<int>()) v.hu.push_back(int16_t(x - 1000));
  saveVolumeMha(dir.file("r.mha"), v);
  Volume back = loadVolume(dir.file("r.mha"));
  EXPECT_EQ(back.hu, v.hu);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(back.spacing[a], v.spacing[a], 1e-6);  // VTK writes float precision
  EXPECT_EQ(back.origin, v.origin);
}

TEST(VolumeFormats, MetaImageTransformMatrixFlipsAxes) {
  TempDir dir;
  testing::writeBytes(dir.file("f.mha"), mhaHeader("MET_SHORT", "TransformMatrix = 1 0 0 0 -1 0 0 0 1\n") +
                                             testing::rawBytes(pattern<int16_t>()));
  Volume vol = loadVolume(dir.file("f.mha"));
  EXPECT_EQ(vol.at(0, 0, 0), 20);  // j reversed
  EXPECT_EQ(vol.at(0, 2, 0), 0);
  EXPECT_NEAR(vol.origin.y, 20 - 2 * 0.7, 1e-9);
}

TEST(VolumeFormats, ObliqueOrientationIsRefused) {
  TempDir dir;
  testing::writeBytes(dir.file("o.mha"),
                      mhaHeader("MET_SHORT", "TransformMatrix = 0.866 0.5 0 -0.5 0.866 0 0 0 1\n") +
                          testing::rawBytes(pattern<int16_t>()));
  testing::expectRefused(dir.file("o.mha"), "oblique");
}

TEST(VolumeFormats, FloatIsRoundedClippedAndNaNSanitised) {
  TempDir dir;
  std::vector<float> v = pattern<float>();
  v[1] = 1.4f;
  v[2] = 40000.f;
  v[3] = -50000.f;
  v[4] = std::numeric_limits<float>::quiet_NaN();
  v[5] = std::numeric_limits<float>::infinity();
  testing::writeBytes(dir.file("f.mha"), mhaHeader("MET_FLOAT") + testing::rawBytes(v));
  LoadReport report;
  Volume vol = loadVolume(dir.file("f.mha"), &report);
  EXPECT_EQ(vol.at(1, 0, 0), 1);
  EXPECT_EQ(vol.at(2, 0, 0), 32767);
  EXPECT_EQ(vol.at(3, 0, 0), -32768);
  EXPECT_EQ(vol.at(0, 1, 0), -1024);
  EXPECT_EQ(vol.at(1, 1, 0), -1024);
  std::string all;
  for (auto& n : report.notes) all += n + "\n";
  EXPECT_NE(all.find("1 voxels above 32767"), std::string::npos) << all;
  EXPECT_NE(all.find("1 voxels below -32768"), std::string::npos) << all;
  EXPECT_NE(all.find("2 NaN/infinite"), std::string::npos) << all;
}

TEST(VolumeFormats, UnsignedAndWideTypesConvert) {
  TempDir dir;
  testing::writeBytes(dir.file("u8.mha"), mhaHeader("MET_UCHAR") + testing::rawBytes(pattern<uint8_t>()));
  expectPattern(loadVolume(dir.file("u8.mha")));
  testing::writeBytes(dir.file("i32.mha"), mhaHeader("MET_INT") + testing::rawBytes(pattern<int32_t>()));
  expectPattern(loadVolume(dir.file("i32.mha")));
  testing::writeBytes(dir.file("f64.mha"), mhaHeader("MET_DOUBLE") + testing::rawBytes(pattern<double>()));
  expectPattern(loadVolume(dir.file("f64.mha")));
}

TEST(VolumeFormats, NrrdWithSpaceDirectionsAndOrigin) {
  TempDir dir;
  std::string header =
      "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nencoding: raw\nendian: little\n"
      "space: left-posterior-superior\nspace directions: (0.5,0,0) (0,0.7,0) (0,0,-2)\nspace origin: "
      "(10,20,30)\n\n";
  testing::writeBytes(dir.file("a.nrrd"), header + testing::rawBytes(pattern<int16_t>()));
  Volume vol = loadVolume(dir.file("a.nrrd"));
  EXPECT_EQ(vol.at(0, 0, 0), 100);  // k reversed by the negative z direction
  EXPECT_EQ(vol.at(3, 2, 1), 23);
  EXPECT_NEAR(vol.origin.z, 28.0, 1e-9);
  EXPECT_NEAR(vol.spacing.z, 2.0, 1e-9);
  EXPECT_NEAR(vol.spacing.y, 0.7, 1e-9);
}

TEST(VolumeFormats, NrrdGzip) {
  TempDir dir;
  std::string header =
      "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nencoding: raw\nendian: little\n"
      "spacings: 1 1 1\ndata file: a.raw.gz\n\n";
  header.replace(header.find("encoding: raw"), 13, "encoding: gzip");
  testing::writeBytes(dir.file("a.nhdr"), header);
  testing::writeGzip(dir.file("a.raw.gz"), testing::rawBytes(pattern<int16_t>()));
  expectPattern(loadVolume(dir.file("a.nhdr")));
}

TEST(VolumeFormats, NrrdBigEndianIsSwapped) {
  TempDir dir;
  std::string payload = testing::rawBytes(pattern<float>());
  for (size_t i = 0; i < payload.size(); i += sizeof(float))
    std::reverse(payload.begin() + std::ptrdiff_t(i), payload.begin() + std::ptrdiff_t(i + sizeof(float)));
  testing::writeBytes(
      dir.file("b.nrrd"),
      "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nencoding: raw\nendian: big\n\n" + payload);
  expectPattern(loadVolume(dir.file("b.nrrd")));
}

TEST(VolumeFormats, NiftiSformFlipAndScaling) {
  TempDir dir;
  testing::NiftiFixture nii;
  nii.sformCode = 1;
  nii.srow[0][0] = -3;  // i runs towards -x
  nii.srow[0][3] = 100;
  nii.srow[1][1] = 3;
  nii.srow[2][2] = 3;
  nii.srow[2][3] = 5;
  nii.sclSlope = 2;
  nii.sclInter = -10;
  testing::writeBytes(dir.file("a.nii"), nii.header() + testing::rawBytes(pattern<int16_t>()));
  Volume vol = loadVolume(dir.file("a.nii"));
  EXPECT_EQ(vol.at(0, 0, 0), 3 * 2 - 10);
  EXPECT_EQ(vol.at(3, 1, 1), (10 + 100) * 2 - 10);
  EXPECT_NEAR(vol.origin.x, 100 - 9.0, 1e-6);
  EXPECT_NEAR(vol.origin.z, 5.0, 1e-6);
  EXPECT_EQ(vol.spacing, glm::dvec3(3, 3, 3));
}

TEST(VolumeFormats, NiftiQformWithNegativeQfacGz) {
  TempDir dir;
  testing::NiftiFixture nii;
  nii.qformCode = 1;
  nii.pixdim[0] = -1;  // qfac: k runs towards -z
  nii.pixdim[1] = 0.5f;
  nii.pixdim[2] = 0.7f;
  nii.pixdim[3] = 2;
  nii.qoffset[2] = 30;
  testing::writeGzip(dir.file("q.nii.gz"), nii.header() + testing::rawBytes(pattern<int16_t>()));
  Volume vol = loadVolume(dir.file("q.nii.gz"));
  EXPECT_EQ(vol.at(0, 0, 0), 100);  // the file's last slice is lowest in z
  EXPECT_EQ(vol.at(2, 1, 1), 12);
  EXPECT_NEAR(vol.origin.z, 28.0, 1e-6);
  EXPECT_NEAR(vol.spacing.x, 0.5, 1e-6);
}

// A qform rotating 90 degrees about z (quaternion b = c = 0, d = sin 45): index i runs along +y and
// j along -x, so the renderer's x is j reversed and its y is i (NIfTI-1 standard, qform_code > 0).
TEST(VolumeFormats, NiftiQformRotationPermutesAxes) {
  TempDir dir;
  testing::NiftiFixture nii = quarterTurnQform();
  nii.pixdim[1] = 0.5f;
  nii.pixdim[2] = 0.7f;
  nii.pixdim[3] = 2;
  nii.qoffset[0] = 10;
  nii.qoffset[1] = 20;
  nii.qoffset[2] = 30;
  testing::writeBytes(dir.file("rot.nii"), nii.header() + testing::rawBytes(pattern<int16_t>()));
  Volume vol = loadVolume(dir.file("rot.nii"));
  ASSERT_EQ(vol.dims, glm::ivec3(3, 4, 2));
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 3; ++x)
        ASSERT_EQ(vol.at(x, y, z), y + 10 * (2 - x) + 100 * z) << x << "," << y << "," << z;
  EXPECT_NEAR(vol.spacing.x, 0.7, 1e-6);
  EXPECT_NEAR(vol.spacing.y, 0.5, 1e-6);
  EXPECT_NEAR(vol.origin.x, 10 - 2 * 0.7, 1e-5);  // the file's last j column is lowest in x
  EXPECT_NEAR(vol.origin.y, 20, 1e-5);
  EXPECT_NEAR(vol.origin.z, 30, 1e-5);
}

// An sform that permutes and flips (i -> +y, j -> +z, k -> -x) takes precedence over a qform.
TEST(VolumeFormats, NiftiSformPermutationWinsOverQform) {
  TempDir dir;
  testing::NiftiFixture nii = quarterTurnQform();  // a rotation the sform must override
  nii.sformCode = 2;
  const float srow[3][4] = {{0, 0, -2, 50}, {0.5f, 0, 0, 0}, {0, 0.7f, 0, 5}};
  std::memcpy(nii.srow, srow, sizeof srow);
  testing::writeBytes(dir.file("perm.nii"), nii.header() + testing::rawBytes(pattern<int16_t>()));
  Volume vol = loadVolume(dir.file("perm.nii"));
  ASSERT_EQ(vol.dims, glm::ivec3(2, 4, 3));
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 2; ++x)
        ASSERT_EQ(vol.at(x, y, z), y + 10 * z + 100 * (1 - x)) << x << "," << y << "," << z;
  EXPECT_NEAR(vol.spacing.x, 2.0, 1e-6);
  EXPECT_NEAR(vol.spacing.y, 0.5, 1e-6);
  EXPECT_NEAR(vol.spacing.z, 0.7, 1e-6);
  EXPECT_NEAR(vol.origin.x, 48.0, 1e-5);
  EXPECT_NEAR(vol.origin.y, 0.0, 1e-5);
  EXPECT_NEAR(vol.origin.z, 5.0, 1e-5);
}

TEST(VolumeFormats, MetaImageBigEndianIsSwapped) {
  TempDir dir;
  std::string payload = testing::rawBytes(pattern<int16_t>());
  for (size_t i = 0; i < payload.size(); i += 2) std::swap(payload[i], payload[i + 1]);
  testing::writeBytes(dir.file("msb.mha"),
                      mhaHeader("MET_SHORT", "BinaryDataByteOrderMSB = True\n") + payload);
  expectPattern(loadVolume(dir.file("msb.mha")));
  testing::writeBytes(dir.file("bad.mha"),
                      mhaHeader("MET_SHORT", "BinaryDataByteOrderMSB = maybe\n") + payload);
  testing::expectRefused(dir.file("bad.mha"), "BinaryDataByteOrderMSB");
}

// The same 4x3x2 volume (spacing 0.5 0.7 2, origin 10 20 30) written in every format and encoding
// the loader reads must load to the same samples, dims, spacing and origin.
TEST(VolumeFormats, EveryFormatLoadsTheSameVolume) {
  TempDir dir;
  const std::vector<int16_t> values = pattern<int16_t>();
  const std::string raw = testing::rawBytes(values);
  std::vector<std::string> files;
  auto add = [&](const std::string& name, const std::string& bytes) {
    testing::writeBytes(dir.file(name), bytes);
    files.push_back(dir.file(name));
  };
  add("plain.mha", mhaHeader("MET_SHORT") + raw);
  std::vector<unsigned char> packed(compressBound(uLong(raw.size())));
  uLongf packedSize = uLongf(packed.size());
  ASSERT_EQ(
      compress(packed.data(), &packedSize, reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size())),
      Z_OK);
  add("zlib.mha", mhaHeader("MET_SHORT", "CompressedData = True\nCompressedDataSize = " +
                                             std::to_string(packedSize) + "\n") +
                      std::string(reinterpret_cast<const char*>(packed.data()), packedSize));
  std::string detached = mhaHeader("MET_SHORT");
  detached.replace(detached.find("LOCAL"), 5, "detached.raw");
  testing::writeBytes(dir.file("detached.raw"), raw);
  add("detached.mhd", detached);
  const std::string nrrd =
      "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nencoding: raw\nendian: little\n"
      "space directions: (0.5,0,0) (0,0.7,0) (0,0,2)\nspace origin: (10,20,30)\n";
  add("plain.nrrd", nrrd + "\n" + raw);
  std::string gzipNrrd = nrrd + "data file: payload.raw.gz\n\n";
  gzipNrrd.replace(gzipNrrd.find("encoding: raw"), 13, "encoding: gzip");
  testing::writeGzip(dir.file("payload.raw.gz"), raw);
  add("gzip.nhdr", gzipNrrd);
  testing::NiftiFixture nii;
  nii.sformCode = 1;
  const float srow[3][4] = {{0.5f, 0, 0, 10}, {0, 0.7f, 0, 20}, {0, 0, 2, 30}};
  std::memcpy(nii.srow, srow, sizeof srow);
  add("plain.nii", nii.header() + raw);
  testing::writeGzip(dir.file("gzip.nii.gz"), nii.header() + raw);
  files.push_back(dir.file("gzip.nii.gz"));
  std::string ascii;
  for (int16_t v : values) ascii += std::to_string(v) + " ";
  add("ascii.vti",
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "<ImageData WholeExtent=\"0 3 0 2 0 1\" Origin=\"10 20 30\" Spacing=\"0.5 0.7 2\">\n"
      "<Piece Extent=\"0 3 0 2 0 1\">\n<PointData Scalars=\"s\"><DataArray type=\"Int16\" Name=\"s\" "
      "format=\"ascii\">" +
          ascii + "</DataArray></PointData>\n</Piece>\n</ImageData>\n</VTKFile>\n");
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    LoadReport report;
    const Volume vol = loadVolume(file, &report);
    expectPattern(vol);
    EXPECT_EQ(vol.hu, values);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(vol.spacing[a], glm::dvec3(0.5, 0.7, 2)[a], 1e-6);  // NIfTI stores float
      EXPECT_NEAR(vol.origin[a], glm::dvec3(10, 20, 30)[a], 1e-5);
    }
    EXPECT_TRUE(report.notes.empty());
  }
}

TEST(VolumeFormats, NiftiBigEndianHeaderMeansBigEndianData) {
  TempDir dir;
  testing::NiftiFixture nii;
  nii.bigEndian = true;
  nii.sclSlope = 2;
  nii.sclInter = -10;
  std::string payload = testing::rawBytes(pattern<int16_t>());
  for (size_t i = 0; i < payload.size(); i += 2) std::swap(payload[i], payload[i + 1]);
  testing::writeBytes(dir.file("be.nii"), nii.header() + payload);
  Volume vol = loadVolume(dir.file("be.nii"));
  ASSERT_EQ(vol.dims, glm::ivec3(4, 3, 2));
  EXPECT_EQ(vol.at(3, 2, 1), (3 + 20 + 100) * 2 - 10);
  EXPECT_EQ(vol.at(1, 0, 0), 2 - 10);
}

// Compressed payloads that the one-call decoder cannot take whole go through zlib's streaming
// inflater: gzip members one after another (as `cat a.gz b.gz` makes), and a zlib stream holding
// more than the header claims (its first bytes are the volume, as MetaIO reads it).
TEST(VolumeFormats, CompressedStreamsInSeveralMembersOrLongerThanClaimed) {
  TempDir dir;
  const std::string raw = testing::rawBytes(pattern<int16_t>());
  testing::writeGzip(dir.file("a.gz"), raw.substr(0, 20));
  testing::writeGzip(dir.file("b.gz"), raw.substr(20));
  testing::writeBytes(dir.file("two.raw.gz"),
                      testing::readBytes(dir.file("a.gz")) + testing::readBytes(dir.file("b.gz")));
  testing::writeBytes(
      dir.file("two.nhdr"),
      "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nencoding: gzip\ndata file: two.raw.gz\n\n");
  expectPattern(loadVolume(dir.file("two.nhdr")));
  const std::string longer = raw + std::string(40, '\x7f');
  std::vector<unsigned char> packed(compressBound(uLong(longer.size())));
  uLongf packedSize = uLongf(packed.size());
  ASSERT_EQ(compress(packed.data(), &packedSize, reinterpret_cast<const Bytef*>(longer.data()),
                     uLong(longer.size())),
            Z_OK);
  testing::writeBytes(dir.file("longer.mha"),
                      mhaHeader("MET_SHORT", "CompressedData = True\nCompressedDataSize = " +
                                                 std::to_string(packedSize) + "\n") +
                          std::string(reinterpret_cast<const char*>(packed.data()), packedSize));
  expectPattern(loadVolume(dir.file("longer.mha")));
}

// The dispatch table falls back on the file's first bytes when the extension names no format.
TEST(VolumeFormats, FormatsAreRecognisedByMagicWithoutAKnownExtension) {
  TempDir dir;
  const std::string raw = testing::rawBytes(pattern<int16_t>());
  testing::writeBytes(dir.file("meta.bin"), mhaHeader("MET_SHORT") + raw);
  testing::writeBytes(dir.file("nrrd.dat"),
                      "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n\n" + raw);
  testing::writeBytes(dir.file("nifti"), testing::NiftiFixture{}.header() + raw);
  const std::pair<const char*, const char*> cases[] = {
      {"meta.bin", "MetaImage"}, {"nrrd.dat", "NRRD"}, {"nifti", "NIfTI"}};
  for (const auto& [name, format] : cases) {
    LoadReport report;
    expectPattern(loadVolume(dir.file(name), &report));
    EXPECT_EQ(report.format, format) << name;
  }
  testing::writeBytes(dir.file("text.bin"), "neither a header nor a volume\n");
  testing::expectRefused(dir.file("text.bin"), "unsupported volume format '.bin'");
}

TEST(VolumeFormats, AbdomenNiftiFromSharedData) {
  const std::string path = testing::sharedData("abdomen-ct-3mm/abdomen_ct.nii.gz");
  if (path.empty()) GTEST_SKIP() << "../shared/data/abdomen-ct-3mm is absent";
  LoadReport report;
  Volume vol = loadVolume(path, &report);
  EXPECT_EQ(vol.dims, glm::ivec3(122, 101, 112));
  EXPECT_NEAR(vol.spacing.x, 3.0, 1e-4);
  EXPECT_NEAR(vol.origin.x, -177.96, 0.01);
  EXPECT_NEAR(vol.origin.y, 11.32, 0.01);
  EXPECT_NEAR(vol.origin.z, 94.30, 0.01);
  auto [lo, hi] = std::minmax_element(vol.hu.begin(), vol.hu.end());
  EXPECT_EQ(*lo, -1207);
  EXPECT_EQ(*hi, 3382);
  EXPECT_TRUE(report.notes.empty());
}

}  // namespace
}  // namespace corridor
