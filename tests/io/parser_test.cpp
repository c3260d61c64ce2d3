// The header parsers on their own (no files, no VTK): also the seed inputs' behaviour the fuzz
// targets start from.
#include <gtest/gtest.h>

#include <stdexcept>

#include "io/path_file.h"
#include "io/volume_header.h"
#include "renderer/transfer_function.h"
#include "tests/io/nifti_fixture.h"

namespace corridor {
namespace {

TEST(Parsers, MetaImageHeaderFields) {
  VolumeHeader h = parseMetaImageHeader(
      "ObjectType = Image\nNDims = 3\nDimSize = 512 512 141\nElementType = MET_SHORT\nElementSpacing = 0.7 0.7 2\n"
      "Offset = 1 2 3\nCompressedData = True\nCompressedDataSize = 1000\nElementDataFile = LOCAL\nrest");
  EXPECT_EQ(h.dims[2], 141);
  EXPECT_EQ(h.bytesPerSample, 2);
  EXPECT_TRUE(h.compressed);
  EXPECT_EQ(h.compressedBytes, 1000);
  EXPECT_DOUBLE_EQ(h.axes[2][2], 2.0);
  EXPECT_EQ(h.origin, glm::dvec3(1, 2, 3));
  EXPECT_EQ(h.dataOffset, int64_t(std::string_view("ObjectType = Image\nNDims = 3\nDimSize = 512 512 141\nElementType = "
                                                    "MET_SHORT\nElementSpacing = 0.7 0.7 2\nOffset = 1 2 3\nCompressedData "
                                                    "= True\nCompressedDataSize = 1000\nElementDataFile = LOCAL\n").size()));
}

TEST(Parsers, MalformedHeadersThrowNotCrash) {
  const char* metas[] = {"", "=", "NDims = 3\n", "DimSize = 1 2 3\nElementDataFile = LOCAL\n",
                         "NDims = 3\nDimSize = a b c\nElementType = MET_SHORT\nElementDataFile = LOCAL\n",
                         "NDims = 3\nDimSize = 4 4 4\nElementType = MET_SHORT\nElementSpacing = 1 1\nElementDataFile = LOCAL\n",
                         "NDims = 3\nDimSize = 4 4 4\nElementType = MET_SHORT\nElementDataFile = LIST\n"};
  for (const char* m : metas) EXPECT_THROW(parseMetaImageHeader(m), std::runtime_error) << m;
  const char* nrrds[] = {"", "NRRD", "NRRD0004\n", "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2\n\n",
                         "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nspace directions: (1,0,0 (0,1,0)\n\n",
                         "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: bzip2\n\n"};
  for (const char* n : nrrds) EXPECT_THROW(parseNrrdHeader(n), std::runtime_error) << n;
  EXPECT_THROW(parseNiftiHeader(std::string(348, '\0')), std::runtime_error);
  EXPECT_THROW(parseNiftiHeader("short"), std::runtime_error);
}

TEST(Parsers, NiftiByteSwappedHeaderIsRead) {
  testing::NiftiFixture nii;
  std::string h = nii.header();
  // Swap every field this parser reads to big endian.
  auto swapAt = [&](size_t at, size_t width) { std::reverse(h.begin() + std::ptrdiff_t(at), h.begin() + std::ptrdiff_t(at + width)); };
  swapAt(0, 4);
  for (size_t i = 0; i < 8; ++i) swapAt(40 + 2 * i, 2);
  swapAt(70, 2);
  swapAt(72, 2);
  for (size_t i = 0; i < 8; ++i) swapAt(76 + 4 * i, 4);
  for (size_t at : {108, 112, 116}) swapAt(at, 4);
  VolumeHeader v = parseNiftiHeader(h);
  EXPECT_EQ(v.dims[0], 4);
  EXPECT_EQ(v.dims[2], 2);
  EXPECT_EQ(v.bytesPerSample, 2);
}

TEST(Parsers, PathAndTransferFunctionRejectGarbage) {
  EXPECT_THROW(parsePath(""), std::runtime_error);
  EXPECT_THROW(parsePath("1 2 nan\n"), std::runtime_error);
  EXPECT_THROW(parsePath("1 2 3 4\n"), std::runtime_error);
  EXPECT_EQ(parsePath("# c\n1 2 3 # tail\n\n4 5 6\n").size(), 2u);
  EXPECT_THROW(TransferFunction::parse("-1000 2 0 0 0\n"), std::exception);
  EXPECT_THROW(TransferFunction::parse("x"), std::exception);
}

}  // namespace
}  // namespace corridor
