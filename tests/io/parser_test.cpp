// The header parsers on their own (no files, no VTK): also the seed inputs' behaviour the fuzz
// targets start from.
#include <gtest/gtest.h>

#include <stdexcept>
#include <utility>
#include <vector>

#include "io/memory_budget.h"
#include "io/path_file.h"
#include "io/text_file.h"
#include "io/transfer_function_file.h"
#include "io/volume_header.h"
#include "tests/io/nifti_fixture.h"

namespace corridor {
namespace {

TEST(Parsers, MetaImageHeaderFields) {
  VolumeHeader h = parseMetaImageHeader(
      "ObjectType = Image\nNDims = 3\nDimSize = 512 512 141\nElementType = MET_SHORT\nElementSpacing = 0.7 "
      "0.7 2\n"
      "Offset = 1 2 3\nCompressedData = True\nCompressedDataSize = 1000\nElementDataFile = LOCAL\nrest");
  EXPECT_EQ(h.dims[2], 141);
  EXPECT_EQ(h.bytesPerSample, 2);
  EXPECT_TRUE(h.compressed);
  EXPECT_EQ(h.compressedBytes, 1000);
  EXPECT_DOUBLE_EQ(h.axes[2][2], 2.0);
  EXPECT_EQ(h.origin, glm::dvec3(1, 2, 3));
  EXPECT_EQ(h.dataOffset,
            int64_t(std::string_view("ObjectType = Image\nNDims = 3\nDimSize = 512 512 141\nElementType = "
                                     "MET_SHORT\nElementSpacing = 0.7 0.7 2\nOffset = 1 2 3\nCompressedData "
                                     "= True\nCompressedDataSize = 1000\nElementDataFile = LOCAL\n")
                        .size()));
}

TEST(Parsers, MalformedHeadersThrowNotCrash) {
  const char* metas[] = {
      "",
      "=",
      "NDims = 3\n",
      "DimSize = 1 2 3\nElementDataFile = LOCAL\n",
      "NDims = 3\nDimSize = a b c\nElementType = MET_SHORT\nElementDataFile = LOCAL\n",
      "NDims = 3\nDimSize = 0x200 0x200 4\nElementType = MET_SHORT\nElementDataFile = LOCAL\n",
      "NDims = 3\nDimSize = 4 4 4\nElementType = MET_SHORT\nElementSpacing = 1 inf 1\nElementDataFile = "
      "LOCAL\n",
      "NDims = 3\nDimSize = 4 4 4\nElementType = MET_SHORT\nElementSpacing = 1 1\nElementDataFile = LOCAL\n",
      "NDims = 3\nDimSize = 4 4 4\nElementType = MET_SHORT\nElementDataFile = LIST\n"};
  for (const char* m : metas) EXPECT_THROW(parseMetaImageHeader(m), std::runtime_error) << m;
  const char* nrrds[] = {
      "",
      "NRRD",
      "NRRD0004\n",
      "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2\n\n",
      "NRRD0004\ntype: short\ndimension: 3\nsizes: 0x2 2 2\n\n",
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
  auto swapAt = [&](size_t at, size_t width) {
    std::reverse(h.begin() + std::ptrdiff_t(at), h.begin() + std::ptrdiff_t(at + width));
  };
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
  EXPECT_THROW(parseTransferFunction("-1000 2 0 0 0\n"), std::exception);
  EXPECT_THROW(parseTransferFunction("x"), std::exception);
}

// The one line walker every line-oriented format reads through: comments cut, blank lines skipped,
// every line counted.
TEST(TextFile, ContentLinesSkipCommentsAndCountEveryLine) {
  std::vector<std::pair<int, std::string>> seen;
  forEachContentLine("# head\n a b # tail\n\n \t\r\n#\nc\nd#e", [&](std::istringstream& fields, int lineNo) {
    std::string word, rest;
    fields >> word;
    while (fields >> rest) word += "+" + rest;
    seen.emplace_back(lineNo, word);
  });
  const std::vector<std::pair<int, std::string>> expected = {{2, "a+b"}, {6, "c"}, {7, "d"}};
  EXPECT_EQ(seen, expected);
}

TEST(TransferFunctionFile, ParsesCommentsAndRejectsMalformedLines) {
  TransferFunction tf = parseTransferFunction("# colon\n-1000 0 0 0 0\n\n  -400 0.5 1 0.5 0.4  # wall\n");
  ASSERT_EQ(tf.points().size(), 2u);
  EXPECT_DOUBLE_EQ(tf.opacityAt(-700), 0.25);
  EXPECT_EQ(parseTransferFunction(formatTransferFunction(tf)),
            tf);  // format and parse round-trip every point
  for (const char* bad : {"-1000 0 0 0\n", "-1000 0 0 0 0 7\n", "x 0 0 0 0\n", "0 1.5 0 0 0\n",
                          "0 nan 0 0 0\n", "", "# nothing\n", "1e9 0 0 0 0\n"}) {
    EXPECT_THROW(parseTransferFunction(bad), std::runtime_error) << "input: " << bad;
  }
  try {
    parseTransferFunction("0 0 0 0 0\n0 0 0 0\n");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
}

// Issue 13: numbers in headers are checked finite, whole and in range before use (these were
// float-to-integer overflows under UBSan, or silently wrong geometry).
TEST(Parsers, HeaderByteCountsMustBeWholeAndBounded) {
  const std::string base = "NDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\n";
  for (const char* field : {"CompressedDataSize = 1e300\n", "CompressedDataSize = 2.5\n",
                            "HeaderSize = 1e300\n", "HeaderSize = -7\n", "CompressedDataSize = nan\n"}) {
    try {
      parseMetaImageHeader(base + field + "ElementDataFile = LOCAL\n");
      ADD_FAILURE() << field << " was accepted";
    } catch (const std::runtime_error& e) {
      // "nan" is not even a decimal number; the others are numbers but no byte count.
      const std::string expected =
          std::string(field).find("nan") != std::string::npos ? "not a decimal number" : "byte count";
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
  const std::string nrrd = "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\n";
  EXPECT_THROW(parseNrrdHeader(nrrd + "byte skip: 1e300\n\n"), std::runtime_error);
  EXPECT_THROW(parseNrrdHeader(nrrd + "byte skip: -2\n\n"), std::runtime_error);
  EXPECT_THROW(parseNrrdHeader(nrrd + "encoding: gzip\nbyte skip: -1\n\n"), std::runtime_error);
  const VolumeHeader tail = parseNrrdHeader(nrrd + "byte skip: -1\n\nDATA");
  EXPECT_EQ(tail.dataOffset, -1);
  EXPECT_EQ(tail.headerBytes, int64_t(nrrd.size() + std::string("byte skip: -1\n\n").size()));
}

TEST(Parsers, DirectionCosinesAreUnitAndOrthogonal) {
  const std::string base =
      "NDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\nElementSpacing = 0.5 0.5 2\n";
  EXPECT_THROW(parseMetaImageHeader(base + "TransformMatrix = 2 0 0 0 1 0 0 0 1\nElementDataFile = LOCAL\n"),
               std::runtime_error);
  EXPECT_THROW(
      parseMetaImageHeader(base + "TransformMatrix = 1 0 0 0.6 0.8 0 0 0 1\nElementDataFile = LOCAL\n"),
      std::runtime_error);
  // Rounding in the file is normalised away: the spacing stays what ElementSpacing says.
  const VolumeHeader h =
      parseMetaImageHeader(base + "TransformMatrix = 1.0004 0 0 0 1 0 0 0 -1\nElementDataFile = LOCAL\n");
  EXPECT_DOUBLE_EQ(h.axes[0][0], 0.5);
  EXPECT_DOUBLE_EQ(h.axes[2][2], -2.0);
  EXPECT_THROW(parseNrrdHeader("NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\n"
                               "space directions: (1,0,0) (1,1,0) (0,0,1)\n\n"),
               std::runtime_error);
}

TEST(Parsers, OriginSpacingAndRescaleLimits) {
  const std::string base = "NDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\n";
  EXPECT_THROW(parseMetaImageHeader(base + "Offset = 1e300 0 0\nElementDataFile = LOCAL\n"),
               std::runtime_error);
  EXPECT_THROW(parseMetaImageHeader(base + "ElementSpacing = 1e-5 1 1\nElementDataFile = LOCAL\n"),
               std::runtime_error);
  EXPECT_THROW(parseMetaImageHeader(base + "ElementSpacing = 1 1 1e6\nElementDataFile = LOCAL\n"),
               std::runtime_error);
  testing::NiftiFixture nifti;
  nifti.sclSlope = 1e30f;
  EXPECT_THROW(parseNiftiHeader(nifti.header()), std::runtime_error);
}

TEST(Parsers, OverlongHeadersAreNamedAsSuch) {
  std::string text;
  while (text.size() < kMaxHeaderBytes + 100) text += "Comment = padding padding padding\n";
  text.resize(kMaxHeaderBytes);  // what the loader reads of the file
  try {
    parseMetaImageHeader(text);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("longer than 64 KiB"), std::string::npos) << e.what();
  }
}

TEST(Parsers, MemoryBudgetNamesTheClaim) {
  // A claim beyond this machine's memory is refused with the file and the size, before allocating.
  const int64_t petabyte = int64_t(1) << 50;
  try {
    checkMemoryBudget("huge.mha", petabyte);
    FAIL() << "a petabyte fit the budget";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("huge.mha: too large for memory (1.13e+06 GB claimed", 0), 0u) << what;
  }
  EXPECT_NO_THROW(checkMemoryBudget("small.mha", int64_t(1) << 20));
  EXPECT_GT(physicalMemoryBytes(), int64_t(1) << 20);
}

TEST(Parsers, PathNeedsTwoDistinctWaypoints) {
  for (const char* text : {"1 2 3\n", "1 2 3\n1 2 3\n1 2 3\n"}) {
    try {
      parsePath(text);
      ADD_FAILURE() << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("2 distinct waypoints"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parsePath("1 2 3\n1 2 3\n1 2 4\n").size(), 3u);
}

}  // namespace
}  // namespace corridor
