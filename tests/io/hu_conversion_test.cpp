// The one HU conversion (io/hu_conversion.h) on buffers large enough to be split across oneTBB
// tasks: every sample converted, and the clipped and non-finite counts summed over all tasks.
#include "io/hu_conversion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "io/volume_io.h"

namespace corridor {
namespace {

constexpr size_t kSamples = 3'000'001;  // more than ten tasks' worth, and not a multiple of any

TEST(HuConversion, FloatsAreRoundedClippedAndCountedAcrossTasks) {
  std::vector<float> stored(kSamples);
  size_t low = 0, high = 0, nonFinite = 0;
  for (size_t i = 0; i < kSamples; ++i) {
    if (i % 1000 == 7) {
      stored[i] = std::numeric_limits<float>::quiet_NaN(), ++nonFinite;
    } else if (i % 1000 == 11) {
      stored[i] = 1e6f, ++high;
    } else if (i % 1000 == 13) {
      stored[i] = -1e6f, ++low;
    } else {
      stored[i] = float(int(i % 4001) - 2000) + 0.5f;  // halves round away from zero
    }
  }
  std::vector<int16_t> hu(kSamples);
  const HuConversionCounts counts =
      convertToHu(stored.data(), SampleType::Float32, kSamples, 1.0, 0.0, hu.data());
  EXPECT_EQ(counts.nonFinite, nonFinite);
  EXPECT_EQ(counts.clippedHigh, high);
  EXPECT_EQ(counts.clippedLow, low);
  for (size_t i = 0; i < kSamples; ++i) {
    int16_t expected = 0;
    if (i % 1000 == 7)
      expected = -1024;
    else if (i % 1000 == 11)
      expected = 32767;
    else if (i % 1000 == 13)
      expected = -32768;
    else
      expected = int16_t(std::lround(double(stored[i])));
    ASSERT_EQ(hu[i], expected) << "sample " << i;
  }
}

TEST(HuConversion, Int16RescaleInPlaceAndIdentity) {
  std::vector<int16_t> stored(kSamples);
  for (size_t i = 0; i < kSamples; ++i) stored[i] = int16_t(int(i % 3000));
  std::vector<int16_t> rescaled = stored;
  // In place (the volume's own buffer, as the payload reader does): HU = 2 * stored - 1024.
  const HuConversionCounts counts =
      convertToHu(rescaled.data(), SampleType::Int16, kSamples, 2.0, -1024.0, rescaled.data());
  EXPECT_EQ(counts.clippedLow + counts.clippedHigh + counts.nonFinite, 0u);
  for (size_t i = 0; i < kSamples; ++i) ASSERT_EQ(rescaled[i], 2 * stored[i] - 1024) << "sample " << i;
  std::vector<int16_t> copy(kSamples, 7);
  convertToHu(stored.data(), SampleType::Int16, kSamples, 1.0, 0.0, copy.data());
  EXPECT_EQ(copy, stored);
}

TEST(HuConversion, UnsignedAndWideIntegersClip) {
  const std::vector<uint16_t> u16 = {0, 32767, 32768, 65535};
  std::vector<int16_t> hu(u16.size());
  HuConversionCounts counts = convertToHu(u16.data(), SampleType::UInt16, u16.size(), 1.0, 0.0, hu.data());
  EXPECT_EQ(hu, (std::vector<int16_t>{0, 32767, 32767, 32767}));
  EXPECT_EQ(counts.clippedHigh, 2u);
  const std::vector<int64_t> i64 = {-(int64_t(1) << 40), -5, int64_t(1) << 40};
  hu.assign(i64.size(), 0);
  counts = convertToHu(i64.data(), SampleType::Int64, i64.size(), 1.0, 0.0, hu.data());
  EXPECT_EQ(hu, (std::vector<int16_t>{-32768, -5, 32767}));
  EXPECT_EQ(counts.clippedLow, 1u);
  EXPECT_EQ(counts.clippedHigh, 1u);
  LoadReport report;
  addHuConversionNotes(&report, counts);
  ASSERT_EQ(report.notes.size(), 2u);
  EXPECT_EQ(report.notes[0], "1 voxels below -32768 HU clipped to -32768");
}

TEST(HuConversion, SampleTypesByName) {
  EXPECT_EQ(sampleTypeNamed("float64"), SampleType::Float64);
  EXPECT_EQ(bytesPerSample(sampleTypeNamed("uint16")), 2u);
  EXPECT_THROW(sampleTypeNamed("complex64"), std::runtime_error);
}

}  // namespace
}  // namespace corridor
