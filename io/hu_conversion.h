#pragma once
// Private to io/: the one conversion of stored samples to the renderer's HU int16, shared by every
// reader. HU = stored * slope + intercept in double, rounded to nearest (halves away from zero);
// values outside int16 are clipped and non-finite ones become -1024 (air), each counted for the
// load's notes.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace corridor {

struct LoadReport;

// The stored sample types the readers decode.
enum class SampleType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

// The type named by VolumeHeader::scalarType ("int16", "float32", ...); throws std::runtime_error
// for any other name.
SampleType sampleTypeNamed(const std::string& name);
size_t bytesPerSample(SampleType type);

// Voxels the conversion changed beyond rounding.
struct HuConversionCounts {
  size_t clippedLow = 0, clippedHigh = 0, nonFinite = 0;
};

// Converts `count` samples of `type` at `stored` (host byte order, any alignment) into `out`, in
// parallel (oneTBB). Identity (int16, slope 1, intercept 0) is a plain copy or nothing. `stored` may
// be `out` for 2-byte types (each sample is read before its slot is written); otherwise they must
// not overlap.
HuConversionCounts convertToHu(const void* stored, SampleType type, size_t count, double slope,
                               double intercept, int16_t* out);

// Reverses the bytes of each of `count` samples of `size` bytes in place (big-endian payloads), in parallel.
void swapSampleBytes(void* samples, size_t size, size_t count);

// The notes a load reports for `counts` ("N voxels above 32767 HU clipped to 32767", ...).
void addHuConversionNotes(LoadReport* report, const HuConversionCounts& counts);

}  // namespace corridor
